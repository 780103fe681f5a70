// Cross-solver agreement on the smooth I&I loop (kp = 1600, kv = 1100, thh(0) = (0, 0)): every
// adaptive solver and both CVODE methods agree with each other to their tolerances; the
// fixed-step solvers and the sampled-data mode converge to them at their orders as h shrinks.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "models/loop_config.h"
#include "solvers/loop/simulate.h"
#include "tests/solver_test_configs.h"

namespace obsverify {
namespace {

constexpr double kT = 20;  // the I&I transient and its slow adaptation, well past settling

LoopConfig Ii() {
  LoopConfig c;
  c.scheme = Scheme::kIi;
  c.gains = {1600, 1100};
  return c;
}

Metrics RunLoop(const std::string& solver, double rtol, double dt = NAN) {
  SimulationOptions o;
  o.solver = solver;
  o.T = kT;
  o.dt = dt;
  o.rtol = rtol;
  o.atol = rtol * 1e-2;
  const SimulationResult r = Simulate(Ii(), o);
  EXPECT_TRUE(r.ok()) << solver << ": " << r.message;
  return r.metrics;
}

double MaxRelDiff(const Metrics& a, const Metrics& b) {
  auto d = [](double x, double y) { return std::abs(x - y) / std::abs(y); };
  return std::max({d(a.ise, b.ise), d(a.itae, b.itae), d(a.isc, b.isc)});
}

const std::vector<std::string> kAdaptive{"dopri5", "cash-karp54", "rosenbrock4", "cvode-bdf",
                                         "cvode-adams"};

// Pairwise agreement within 1000 rtol (global error amplification of the loop over 20 s;
// measured: at rtol 1e-8 CVODE-BDF's ISC differs from dopri5's by 7.5e-7 over 60 s).
TEST(CrossSolver, AdaptiveSolversAgreeToTheirTolerances) {
  for (double rtol : {1e-8, 1e-10}) {
    std::vector<Metrics> m;
    for (const auto& s : kAdaptive) m.push_back(RunLoop(s, rtol));
    for (std::size_t i = 0; i < m.size(); ++i) {
      for (std::size_t j = i + 1; j < m.size(); ++j) {
        EXPECT_LT(MaxRelDiff(m[i], m[j]), 1e3 * rtol)
            << kAdaptive[i] << " vs " << kAdaptive[j] << " at rtol " << rtol;
      }
    }
  }
}

// Fixed-step solvers converge to the tight reference. Euler at its order 1: the error halves
// with h, and Richardson from its last two steps lands on the reference. rk4 only
// pre-asymptotically: the friction tanh(vt x2), vt = 330, turns over in ~2e-5 s each time x2
// crosses 0, which its steps do not resolve until h ~ 1e-5 (measured ISE errors at h = 4e-4 ...
// 2.5e-5: 6.5e-4, 2.8e-4, 1.0e-4, 1.6e-5, 1.3e-6; the paper's remark on higher-order schemes
// and this right-hand side), so for rk4 the errors must fall and end small.
TEST(CrossSolver, FixedStepSolversConvergeToTheReference) {
  const Metrics ref = RunLoop("cvode-bdf", 1e-11);
  double prev = 0;
  Metrics euler[3];
  for (int i = 0; i < 3; ++i) {
    const double h = 2e-4 / (1 << i);
    euler[i] = RunLoop("euler", 1e-8, h);
    const double err = std::abs(euler[i].ise - ref.ise);
    if (i > 0) {
      EXPECT_NEAR(std::log2(prev / err), 1.0, 0.2) << "euler h = " << h;
    }
    prev = err;
  }
  EXPECT_LT(std::abs(2 * euler[2].ise - euler[1].ise - ref.ise) / ref.ise, 1e-4);
  EXPECT_LT(std::abs(2 * euler[2].isc - euler[1].isc - ref.isc) / ref.isc, 1e-4);
  double prev_ise = 1e9, prev_isc = 1e9;
  for (double h : {1e-4, 5e-5, 2.5e-5}) {
    const Metrics m = RunLoop("rk4", 1e-8, h);
    const double ise = std::abs(m.ise - ref.ise) / ref.ise;
    const double isc = std::abs(m.isc - ref.isc) / ref.isc;
    EXPECT_LT(ise, prev_ise) << "rk4 h = " << h;
    EXPECT_LT(isc, prev_isc) << "rk4 h = " << h;
    prev_ise = ise;
    prev_isc = isc;
  }
  EXPECT_LT(prev_ise, 1e-5);
  EXPECT_LT(prev_isc, 1e-5);
}

// odeint's euler stepper is the core's Euler, bit for bit (x_{k+1} = 1.0 x_k + h f).
TEST(CrossSolver, OdeintEulerReproducesEuler) {
  for (const LoopConfig& c : {Ii(), testing::PanelBSign()}) {
    SimulationOptions o;
    o.dt = 1e-4;
    o.T = 5;
    const SimulationResult a = Simulate(c, o);
    o.solver = "odeint-euler";
    const SimulationResult b = Simulate(c, o);
    ASSERT_TRUE(a.ok() && b.ok());
    EXPECT_EQ(a.metrics.ise, b.metrics.ise);
    EXPECT_EQ(a.metrics.itae, b.metrics.itae);
    EXPECT_EQ(a.metrics.isc, b.metrics.isc);
    EXPECT_EQ(a.stats.rhs_evals, b.stats.rhs_evals);
  }
}

// Sampled-data: only the controller is discretised, so the error against the continuous
// reference is that of the controller's Euler step and the zero-order hold, first order in
// the sampling period (shown on ISC; the ISE error is ~1e-6 relative and pre-asymptotic), and
// far below Euler's at the same h, whose error is dominated by the plant (the I&I figures'
// step sensitivity, paper section "not step-converged").
TEST(CrossSolver, SampledConvergesAtFirstOrderAndSeparatesThePlantError) {
  const Metrics ref = RunLoop("cvode-bdf", 1e-11);
  auto sampled = [](double h) {
    SimulationOptions o;
    o.solver = "sampled";
    o.plant_solver = "dopri5";
    o.dt = h;
    o.T = kT;
    const SimulationResult r = Simulate(Ii(), o);
    EXPECT_TRUE(r.ok()) << r.message;
    return r.metrics;
  };
  const Metrics at_1ms = sampled(1e-3), euler_1ms = RunLoop("euler", 1e-8, 1e-3);
  EXPECT_LT(std::abs(at_1ms.ise - ref.ise), 1e-3 * std::abs(euler_1ms.ise - ref.ise));
  double prev = 0;
  for (int i = 0; i < 3; ++i) {
    const double h = 2.5e-4 / (1 << i);
    const double err = std::abs(sampled(h).isc - ref.isc);
    if (i > 0) {
      EXPECT_NEAR(std::log2(prev / err), 1.0, 0.2) << "h = " << h;
    }
    prev = err;
  }
}

}  // namespace
}  // namespace obsverify
