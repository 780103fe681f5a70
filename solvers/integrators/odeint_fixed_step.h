// Boost.Odeint fixed-step steppers behind the FixedStepIntegrator interface, so that they run
// in the same grid loop as the core's Euler (solvers/integrators/fixed_step_simulator.h): the same
// grid t_k = k h, the same trapezoidal integrals, the same divergence check.
//
// Each step hands odeint the derivative at (t_k, x_k) that Step() computed anyway for the
// outputs (odeint's do_step(sys, x, dxdt, t, h) overload), so a step costs `kStages` model
// calls and the metrics none extra.
//   odeint-euler: odeint::euler, x_{k+1} = 1.0 x_k + h f(t_k, x_k) — bit-identical to `euler`.
//   rk4:          odeint::runge_kutta4, the classical fourth-order scheme.
#pragma once

#include "solvers/integrators/fixed_step_integrator.h"
#include "solvers/integrators/odeint_steppers.h"

namespace obsverify {

template <class Stepper, int kStageCount, int kOrderOfAccuracy, class System>
class OdeintFixedStepIntegrator final
    : public FixedStepIntegrator<
          OdeintFixedStepIntegrator<Stepper, kStageCount, kOrderOfAccuracy, System>, System> {
  using Base = FixedStepIntegrator<OdeintFixedStepIntegrator, System>;
  friend Base;

 public:
  using State = typename Base::State;
  using Outputs = typename Base::Outputs;
  using Base::Base;
  static constexpr int kOrder = kOrderOfAccuracy;
  static constexpr int kStages = kStageCount;

 protected:
  Outputs DoStep(double t, double h, State& x) {
    State d;
    const System* sys = &this->dynamics();
    const Outputs out = sys->Evaluate(t, x, &d);
    this->CountRhs(kStages);
    // A pointer-sized functor: odeint takes the system by value.
    auto rhs = [sys](const State& xs, State& ds, double ts) { sys->Evaluate(ts, xs, &ds); };
    stepper_.do_step(rhs, x, d, t, h);
    return out;
  }

 private:
  Stepper stepper_;
};

template <class System>
using OdeintEulerIntegrator =
    OdeintFixedStepIntegrator<boost::numeric::odeint::euler<typename System::State>, 1, 1, System>;

template <class System>
using Rk4Integrator =
    OdeintFixedStepIntegrator<boost::numeric::odeint::runge_kutta4<typename System::State>, 4, 4,
                              System>;

}  // namespace obsverify
