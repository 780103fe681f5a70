// A closed loop whose observer is a discrete-time update rather than an ODE (the implicit STA,
// docs/model.md §1.5): ObserverStep(h, x, u, x1_next, z_next) advances the observer states
// from t_k to t_k + h given the state at t_k, the input held over the step and the measured
// x1 at t_k + h.
//
// DiscreteObserverEulerIntegrator is "Euler at h" (docs/model.md §2) for such a loop: the plant
// takes the explicit Euler step of (M30) exactly as EulerIntegrator does (same outputs, same
// increments), and the observer takes its own discrete step with x1+ = x1 + h x2, the plant's
// new position. The sampled-data simulator (solvers/integrators/sampled_simulator.h) uses the same
// ObserverStep with the accurately integrated x1(t_k + h).
#pragma once

#include <concepts>

#include "solvers/integrators/fixed_step_integrator.h"
#include "solvers/integrators/system_concepts.h"

namespace obsverify {

template <class S>
concept DiscreteObserverLoop = SimulableSystem<S> &&(S::kSize > 2) &&
                               requires(const S& s, double h, const typename S::State& x, double u,
                                        double x1_next, double* z_next) {
  s.ObserverStep(h, x, u, x1_next, z_next);
};

template <DiscreteObserverLoop System>
class DiscreteObserverEulerIntegrator final
    : public FixedStepIntegrator<DiscreteObserverEulerIntegrator<System>, System> {
  using Base = FixedStepIntegrator<DiscreteObserverEulerIntegrator<System>, System>;
  friend Base;

 public:
  using State = typename Base::State;
  using Outputs = typename Base::Outputs;
  using Base::Base;
  static constexpr int kOrder = 1;

 protected:
  Outputs DoStep(double t, double h, State& x) {
    State d;
    const Outputs out = this->dynamics().Evaluate(t, x, &d);
    this->CountRhs();
    const double x1_next = x[0] + h * d[0];
    // The observer step reads the state at t_k, so it goes before the plant update.
    this->dynamics().ObserverStep(h, x, out.u, x1_next, x.data() + 2);
    x[0] = x1_next;
    x[1] += h * d[1];
    return out;
  }
};

}  // namespace obsverify
