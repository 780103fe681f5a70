// The metrics of docs/model.md §2 as exact integrals for the adaptive solvers: three quadrature
// states appended to the system,
//   q' = w (e1^2, t |e1|, u^2),   w = 1 inside the window [t_from, T], 0 before,
// so that q(T) = (ISE, ITAE, ISC) to the solver's tolerance instead of a trapezoid on a grid.
// The solver switches w on exactly at t_from (it stops there), so q' never jumps inside a step.
#pragma once

#include <array>
#include <cmath>

#include "models/linearization.h"
#include "solvers/simulation_result.h"
#include "solvers/system_concepts.h"

namespace obsverify {

inline constexpr int kNumMetrics = 3;

// Quadrature integrand at one instant: (e1^2, t |e1|, u^2).
inline std::array<double, kNumMetrics> MetricIntegrand(double t, const LoopOutputs& out) {
  return {out.e1 * out.e1, t * std::abs(out.e1), out.u * out.u};
}

inline Metrics MetricsFromQuadratures(const double* q) { return {q[0], q[1], q[2]}; }

// The system with the quadratures appended; odeint signature. Holds the system by reference.
template <SimulableSystem System>
class MetricAugmented {
 public:
  static constexpr int kBase = System::kSize;
  static constexpr int kSize = kBase + kNumMetrics;
  using State = std::array<double, kSize>;
  using BaseState = typename System::State;

  MetricAugmented(const System& system, long* rhs_counter)
      : system_(&system), rhs_counter_(rhs_counter) {}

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

  LoopOutputs Evaluate(double t, const State& xa, State* dxa) const {
    const BaseState x = Base(xa);
    if (dxa == nullptr) return system_->Evaluate(t, x, nullptr);
    BaseState dx;
    const LoopOutputs out = system_->Evaluate(t, x, &dx);
    if (rhs_counter_ != nullptr) ++*rhs_counter_;
    for (int i = 0; i < kBase; ++i) (*dxa)[i] = dx[i];
    const auto w = MetricIntegrand(t, out);
    for (int i = 0; i < kNumMetrics; ++i) (*dxa)[kBase + i] = accumulating_ ? w[i] : 0.0;
    return out;
  }
  void operator()(const State& xa, State& dxa, double t) const { Evaluate(t, xa, &dxa); }

  // Jacobian of the augmented system (rosenbrock4): the base block from Linearize(), the
  // quadrature rows d(e1^2) = 2 e1 de1, d(t|e1|) = t sign(e1) de1 (+ |e1| dt), d(u^2) = 2 u du,
  // and zero quadrature columns (nothing depends on q).
  template <class Matrix, class Vector>
  void Jacobian(double t, const State& xa, Matrix* jac,
                Vector* dfdt) const requires LinearizableSystem<System> {
    const BaseState x = Base(xa);
    Linearization<kBase> lin;
    LinearizeFree(*system_, t, x, &lin);
    const LoopOutputs out = system_->Evaluate(t, x, nullptr);
    for (int i = 0; i < kSize; ++i) {
      for (int j = 0; j < kSize; ++j) (*jac)(i, j) = 0.0;
      (*dfdt)[i] = 0.0;
    }
    for (int i = 0; i < kBase; ++i) {
      for (int j = 0; j < kBase; ++j) (*jac)(i, j) = lin.dfdx[i][j];
      (*dfdt)[i] = lin.dfdt[i];
    }
    if (!accumulating_) return;
    const double e1 = out.e1, u = out.u;
    const double sgn = (e1 > 0) - (e1 < 0);
    for (int j = 0; j < kBase; ++j) {
      (*jac)(kBase, j) = 2.0 * e1 * lin.de1dx[j];
      (*jac)(kBase + 1, j) = t * sgn * lin.de1dx[j];
      (*jac)(kBase + 2, j) = 2.0 * u * lin.dudx[j];
    }
    (*dfdt)[kBase] = 2.0 * e1 * lin.de1dt;
    (*dfdt)[kBase + 1] = std::abs(e1) + t * sgn * lin.de1dt;
    (*dfdt)[kBase + 2] = 2.0 * u * lin.dudt;
  }

  const System& system() const { return *system_; }

 private:
  const System* system_;
  long* rhs_counter_;
  bool accumulating_ = false;
};

}  // namespace obsverify
