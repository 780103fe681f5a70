// The caller's integrand (solvers/integrators/integrand.h) as exact integrals for the adaptive
// solvers: quadrature states appended to the system,
//   q' = w g(t, y),   w = 1 inside the window [t_from, T], 0 before,
// so that q(T) is the integral to the solver's tolerance instead of a trapezoid on a grid
// (docs/model.md §2, (M33), for the paper's metrics). The solver switches w on exactly at
// t_from (it stops there), so q' never jumps inside a step.
#pragma once

#include <array>

#include "models/linearization.h"
#include "solvers/integrators/integrand.h"
#include "solvers/integrators/system_concepts.h"

namespace obsverify {

// The system with the quadratures appended; odeint signature. Holds the system by reference.
template <SimulableSystem System, IntegrandOf<OutputsOf<System>> Integrand>
class QuadratureAugmented {
 public:
  static constexpr int kBase = System::kSize;
  static constexpr int kQuad = Integrand::kSize;
  static constexpr int kSize = kBase + kQuad;
  using State = std::array<double, kSize>;
  using BaseState = typename System::State;
  using Outputs = OutputsOf<System>;

  QuadratureAugmented(const System& system, const Integrand& integrand, long* rhs_counter)
      : system_(&system), integrand_(integrand), rhs_counter_(rhs_counter) {}

  void set_accumulating(bool on) { accumulating_ = on; }

  State Augment(const BaseState& x) const {
    State xa{};
    for (int i = 0; i < kBase; ++i) xa[i] = x[i];
    return xa;
  }
  static BaseState Base(const State& xa) {
    BaseState x;
    for (int i = 0; i < kBase; ++i) x[i] = xa[i];
    return x;
  }
  static std::array<double, kQuad> Quadratures(const State& xa) {
    std::array<double, kQuad> q;
    for (int i = 0; i < kQuad; ++i) q[i] = xa[kBase + i];
    return q;
  }

  Outputs Evaluate(double t, const State& xa, State* dxa) const {
    const BaseState x = Base(xa);
    if (dxa == nullptr) return system_->Evaluate(t, x, nullptr);
    BaseState dx;
    const Outputs out = system_->Evaluate(t, x, &dx);
    if (rhs_counter_ != nullptr) ++*rhs_counter_;
    for (int i = 0; i < kBase; ++i) (*dxa)[i] = dx[i];
    const auto w = integrand_(t, out);
    for (int i = 0; i < kQuad; ++i) (*dxa)[kBase + i] = accumulating_ ? w[i] : 0.0;
    return out;
  }
  void operator()(const State& xa, State& dxa, double t) const { Evaluate(t, xa, &dxa); }

  // Jacobian of the augmented system (rosenbrock4): the base block from Linearize(), the
  // quadrature rows from the integrand's Linearize(), and zero quadrature columns (nothing
  // depends on q).
  template <class Matrix, class Vector>
  void Jacobian(double t, const State& xa, Matrix* jac, Vector* dfdt) const requires
      LinearizableSystem<System> && DifferentiableIntegrand<Integrand, BaseState, Outputs, kBase> {
    const BaseState x = Base(xa);
    Linearization<kBase> lin;
    LinearizeFree(*system_, t, x, &lin);
    const Outputs out = system_->Evaluate(t, x, nullptr);
    for (int i = 0; i < kSize; ++i) {
      for (int j = 0; j < kSize; ++j) (*jac)(i, j) = 0.0;
      (*dfdt)[i] = 0.0;
    }
    for (int i = 0; i < kBase; ++i) {
      for (int j = 0; j < kBase; ++j) (*jac)(i, j) = lin.dfdx[i][j];
      (*dfdt)[i] = lin.dfdt[i];
    }
    if (!accumulating_) return;
    IntegrandJacobian<kQuad, kBase> g;
    integrand_.Linearize(t, x, out, lin, &g);
    for (int i = 0; i < kQuad; ++i) {
      for (int j = 0; j < kBase; ++j) (*jac)(kBase + i, j) = g.dgdx[i][j];
      (*dfdt)[kBase + i] = g.dgdt[i];
    }
  }

  const System& dynamics() const { return *system_; }
  const Integrand& integrand() const { return integrand_; }

 private:
  const System* system_;
  Integrand integrand_;
  long* rhs_counter_;
  bool accumulating_ = false;
};

}  // namespace obsverify
