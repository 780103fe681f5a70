// What a run integrates besides the state, supplied by the caller: q' = g(t, y), y the
// system's outputs at (t, x) (whatever its Evaluate() returns), q(t_from) = 0, reported as
// q(T). This is odeint's observer and CVODES's quadrature right-hand side: the solvers
// evaluate g where they evaluate the system (a fixed-step grid point, a Runge–Kutta stage, a
// CVODES quadrature call) and know nothing of what it means.
//
// The paper's metrics (docs/model.md §2, (M31)-(M33)) are one such integrand,
// LoopMetricIntegrand; another system supplies its own (tests/solver_suite_test.cc).
#pragma once

#include <array>
#include <cmath>
#include <concepts>
#include <span>

#include "models/linearization.h"
#include "models/loop_outputs.h"
#include "solvers/simulation_result.h"

namespace obsverify {

template <class G, class Outputs>
concept IntegrandOf = requires(const G& g, double t, const Outputs& y) {
  { G::kSize } -> std::convertible_to<int>;
  { g(t, y) } -> std::same_as<std::array<double, G::kSize>>;
};

// dg/dx and dg/dt at (t, x), for the linearly implicit rosenbrock4 (its quadrature rows).
template <int kRows, int kCols>
struct IntegrandJacobian {
  std::array<std::array<double, kCols>, kRows> dgdx{};
  std::array<double, kRows> dgdt{};
};

// An integrand with a Jacobian: g.Linearize(t, x, y, lin, &jac), lin the system's own
// Linearization at (t, x).
template <class G, class State, class Outputs, int kN>
concept DifferentiableIntegrand = requires(const G& g, double t, const State& x, const Outputs& y,
                                           const Linearization<kN>& lin,
                                           IntegrandJacobian<G::kSize, kN>* jac) {
  g.Linearize(t, x, y, lin, jac);
};

// The paper's metrics: (e1^2, t |e1|, u^2), so q(T) = (ISE, ITAE, ISC) over the window.
struct LoopMetricIntegrand {
  static constexpr int kSize = 3;

  std::array<double, kSize> operator()(double t, const LoopOutputs& out) const {
    return {out.e1 * out.e1, t * std::abs(out.e1), out.u * out.u};
  }

  // d(e1^2) = 2 e1 de1, d(t|e1|) = t sign(e1) de1 (+ |e1| dt), d(u^2) = 2 u du, with de1 and du
  // from the loop's Linearize() (models/closed_loop_jacobian.h).
  template <class State, int kN>
  void Linearize(double t, const State& /*x*/, const LoopOutputs& out, const Linearization<kN>& lin,
                 IntegrandJacobian<kSize, kN>* jac) const {
    const double e1 = out.e1, u = out.u;
    const double sgn = (e1 > 0) - (e1 < 0);
    for (int j = 0; j < kN; ++j) {
      jac->dgdx[0][j] = 2.0 * e1 * lin.de1dx[j];
      jac->dgdx[1][j] = t * sgn * lin.de1dx[j];
      jac->dgdx[2][j] = 2.0 * u * lin.dudx[j];
    }
    jac->dgdt[0] = 2.0 * e1 * lin.de1dt;
    jac->dgdt[1] = std::abs(e1) + t * sgn * lin.de1dt;
    jac->dgdt[2] = 2.0 * u * lin.dudt;
  }
};

inline Metrics MetricsFromIntegrals(std::span<const double, LoopMetricIntegrand::kSize> q) {
  return {q[0], q[1], q[2]};
}

}  // namespace obsverify
