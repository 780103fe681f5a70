// Every registered solver on a system that is not the paper's loop: its outputs are not
// LoopOutputs and what is integrated along the run is supplied by the test
// (solvers/integrators/integrand.h), so the solver layer is shown to take both from outside.
//
// The system, a decaying source feeding an integrator with a time-dependent input:
//   y' = -a y,          y(0) = 1     =>  y(t) = e^{-a t}
//   z' = y + sin t,     z(0) = 0     =>  z(t) = (1 - e^{-a t}) / a + 1 - cos t
// (integrate z' from 0: int_0^t e^{-a s} ds = (1 - e^{-a t}) / a, int_0^t sin s ds = 1 - cos t).
// The integrand g = (y^2, z) over the window [t0, T]:
//   int y^2 = [-e^{-2 a t} / (2a)]_{t0}^{T}
//   int z   = [t / a + e^{-a t} / a^2 + t - sin t]_{t0}^{T}
// (d/dt of the bracket: 1/a - e^{-a t}/a + 1 - cos t = z). It is non-autonomous (df/dt =
// (0, cos t), which rosenbrock4 uses) and the window starts after 0 (the solvers stop there and
// switch the integrand on).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include "models/linearization.h"
#include "solvers/integrators/integrand.h"
#include "solvers/integrators/simulate_system.h"
#include "solvers/solver_registry.h"
#include "tests/solver_test_configs.h"

namespace obsverify {
namespace {

struct Readout {  // the system's outputs: not LoopOutputs
  double y, z;
};

struct SourceIntegrator {
  static constexpr int kSize = 2;
  using State = std::array<double, kSize>;
  double a = 2;
  State initial_state() const { return {1.0, 0.0}; }
  Readout Evaluate(double t, const State& x, State* d) const {
    if (d != nullptr) *d = {-a * x[0], x[0] + std::sin(t)};
    return {x[0], x[1]};
  }
  State Exact(double t) const {
    return {std::exp(-a * t), (1 - std::exp(-a * t)) / a + 1 - std::cos(t)};
  }
  std::array<double, 2> ExactIntegrals(double t0, double T) const {
    auto Y = [&](double t) { return -std::exp(-2 * a * t) / (2 * a); };
    auto Z = [&](double t) { return t / a + std::exp(-a * t) / (a * a) + t - std::sin(t); };
    return {Y(T) - Y(t0), Z(T) - Z(t0)};
  }
};
void Linearize(const SourceIntegrator& s, double t, const SourceIntegrator::State&,
               Linearization<2>* lin) {
  *lin = {};
  lin->dfdx = {{{-s.a, 0.0}, {1.0, 0.0}}};
  lin->dfdt = {0.0, std::cos(t)};
}

// g = (y^2, z), with its Jacobian for rosenbrock4.
struct SquareAndLevel {
  static constexpr int kSize = 2;
  std::array<double, kSize> operator()(double /*t*/, const Readout& r) const {
    return {r.y * r.y, r.z};
  }
  void Linearize(double, const SourceIntegrator::State&, const Readout& r, const Linearization<2>&,
                 IntegrandJacobian<2, 2>* jac) const {
    jac->dgdx = {{{2 * r.y, 0.0}, {0.0, 1.0}}};
    jac->dgdt = {0.0, 0.0};
  }
};

constexpr double kT = 2, kT0 = 0.5;

struct RunOutput {
  IntegrationResult<2> result;
  SourceIntegrator::State final_state{};
};

RunOutput RunSolver(const std::string& name, double dt, double rtol) {
  SimulationOptions o;
  o.solver = name;
  o.T = kT;
  o.t_from = kT0;
  o.dt = dt;
  o.rtol = rtol;
  o.atol = rtol * 1e-2;
  RunOutput run;
  BasicRecording<Readout> rec;
  rec.every = kT;  // t = 0 and t = T
  rec.sink = [&](const BasicTrajectorySample<Readout>& s) {
    std::copy(s.x.begin(), s.x.end(), run.final_state.begin());
  };
  run.result = SimulateSystem(SourceIntegrator{}, o, SquareAndLevel{}, &rec);
  return run;
}

struct Errors {
  double state = 0, integral = 0;  // max abs over components
};

Errors ErrorsOf(const RunOutput& run) {
  const SourceIntegrator sys;
  const auto x = sys.Exact(kT);
  const auto q = sys.ExactIntegrals(kT0, kT);
  Errors e;
  for (int i = 0; i < 2; ++i) {
    e.state = std::max(e.state, std::abs(run.final_state[i] - x[i]));
    e.integral = std::max(e.integral, std::abs(run.result.integrals[i] - q[i]));
  }
  return e;
}

class IntegrandSuite : public ::testing::TestWithParam<std::string> {};

TEST_P(IntegrandSuite, ClosedFormStateAndIntegrals) {
  const SolverInfo& info = Info(*ParseSolver(GetParam()));
  switch (info.kind) {
    case SolverKind::kFixedStep: {
      // Global error C h^p for a method of order p (Euler 1, rk4 4); the trapezoid of the
      // integral adds (T - t0) h^2 max|g''| / 12, so the integral converges at min(p, 2).
      // Halving h must divide the errors by 2^p (observed order within +-0.3), which pins
      // the order and the convergence without a magic constant. rk4 at 1e-2: its error at
      // 1e-3 (~1e-14) would be round-off.
      const int p = info.id == SolverId::kRk4 ? 4 : 1;
      const double h = info.id == SolverId::kRk4 ? 1e-2 : 1e-3;
      const RunOutput coarse = RunSolver(GetParam(), h, 1e-8),
                      fine = RunSolver(GetParam(), h / 2, 1e-8);
      ASSERT_TRUE(coarse.result.ok() && fine.result.ok()) << coarse.result.message;
      const Errors ec = ErrorsOf(coarse), ef = ErrorsOf(fine);
      EXPECT_NEAR(std::log2(ec.state / ef.state), p, 0.3) << ec.state << " " << ef.state;
      EXPECT_NEAR(std::log2(ec.integral / ef.integral), std::min(p, 2), 0.3)
          << ec.integral << " " << ef.integral;
      EXPECT_EQ(fine.result.stats.steps, std::lround(kT / (h / 2)));
      break;
    }
    case SolverKind::kAdaptive: {
      // Each accepted step keeps its local error estimate below the tolerance
      // tau = atol + rtol * scale in the solver's norm: odeint's scale is |x| + h |x'| (max
      // norm), CVODE's is |x| (WRMS over the 2 states and 2 quadratures, so one component can
      // reach sqrt(4) = 2 tau). Here |x| <= 2.5 and |q| <= 2.5 (z(t) <= 1/a + 2, its integral
      // <= 1.6), |x'| <= 2 and h <= T, so scale <= 6.5. The flow does not amplify local errors
      // by more than 1 + T (y is contractive, z and q integrate errors over at most T), so
      // global error <= 2 (1 + T) steps tau — a bound from the run's own step count, not a
      // fitted constant.
      for (double rtol : {1e-6, 1e-10}) {
        const RunOutput run = RunSolver(GetParam(), std::nan(""), rtol);
        ASSERT_TRUE(run.result.ok()) << run.result.message;
        const double tau = rtol * 1e-2 + rtol * 6.5;
        const double bound = 2 * (1 + kT) * static_cast<double>(run.result.stats.steps) * tau;
        const Errors e = ErrorsOf(run);
        EXPECT_LT(e.state, bound) << "rtol " << rtol << ", " << run.result.stats.steps << " steps";
        EXPECT_LT(e.integral, bound) << "rtol " << rtol;
        // Tolerance proportionality: a solver ignoring its tolerance misses this by far.
        EXPECT_LT(e.state, 1e3 * rtol) << "rtol " << rtol;
        EXPECT_LT(e.integral, 1e3 * rtol) << "rtol " << rtol;
        if (info.id == SolverId::kRosenbrock4) {
          EXPECT_GT(run.result.stats.jac_evals, 0);
        }
      }
      break;
    }
    case SolverKind::kSampled: {
      // The sampled-data scheme splits a closed loop into plant and controller; a system
      // without that split is refused with the reason, never run as something else.
      const RunOutput run = RunSolver(GetParam(), 1e-3, 1e-8);
      EXPECT_EQ(run.result.status, SimulationStatus::kFailed);
      EXPECT_NE(run.result.message.find("plant/controller split"), std::string::npos);
      EXPECT_TRUE(std::isnan(run.result.integrals[0]));
      break;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Registered, IntegrandSuite,
                         ::testing::ValuesIn(testing::RegisteredSolverNames()),
                         testing::SolverParamName());

}  // namespace
}  // namespace obsverify
