// Explicit Euler on the closed loop (docs/model.md §2): the STA invariance, one step by hand, the
// trapezoidal metrics, windows, divergence detection and option validation.
#include <gtest/gtest.h>

#include <vector>

#include "solvers/integrators/integrand.h"
#include "solvers/integrators/trapezoid_metrics.h"
#include "solvers/loop/simulate.h"

namespace obsverify {
namespace {

// With the exact prior thb = th and the exact start xh(0) = x(0), eo = 0 is an invariant of
// the discrete loop too: sign(0) = 0 (and tanh(0) = 0) remove the injection, and the observer
// rows are evaluated by the very function of the plant rows, so xh stays equal to x bit for
// bit at every step (paper section 3: "eps = 0 exactly").
TEST(EulerTest, StaObserverErrorStaysExactlyZero) {
  for (Scheme scheme : {Scheme::kStaSign, Scheme::kStaBoundaryLayer}) {
    for (auto [kp, kv, L, h] : std::vector<std::array<double, 4>>{
             {1600, 1100, 15, 1e-3}, {2500, 100, 500, 1e-3}, {6400, 160, 40, 1e-4}}) {
      LoopConfig c;
      c.scheme = scheme;
      c.gains = {kp, kv};
      c.L = L;
      SimulationOptions o;
      o.dt = h;
      o.T = 20;
      long samples = 0, mismatches = 0;
      Recording rec;
      rec.sink = [&](const TrajectorySample& s) {
        ++samples;
        mismatches += (s.x[2] != s.x[0]) + (s.x[3] != s.x[1]);
      };
      const SimulationResult r = Simulate(c, o, &rec);
      ASSERT_TRUE(r.ok()) << r.message;
      EXPECT_EQ(samples, GridSteps(o.T, h) + 1);
      EXPECT_EQ(mismatches, 0) << SchemeName(scheme) << " kp=" << kp << " L=" << L;
    }
  }
}

// ... and so both STA variants land on the same (nominal) response, whatever L.
TEST(EulerTest, StaInvariantMetricsDoNotDependOnL) {
  SimulationOptions o;
  o.dt = 1e-3;
  LoopConfig c;
  c.L = 10;
  const Metrics ref = Simulate(c, o).metrics;
  for (double L : {20.0, 50.0, 100.0, 500.0}) {
    c.L = L;
    for (Scheme s : {Scheme::kStaSign, Scheme::kStaBoundaryLayer}) {
      c.scheme = s;
      const Metrics m = Simulate(c, o).metrics;
      EXPECT_EQ(m.ise, ref.ise);
      EXPECT_EQ(m.isc, ref.isc);
    }
  }
}

TEST(EulerTest, OneStepIsXPlusHF) {
  LoopConfig c;
  c.scheme = Scheme::kIi;
  c.thh_0 = {1.0, 2.0};
  c.xh2_0 = 0.3;
  SimulationOptions o;
  o.dt = 1e-3;
  o.T = 1e-3;
  std::vector<std::vector<double>> states;
  Recording rec;
  rec.sink = [&](const TrajectorySample& s) { states.emplace_back(s.x.begin(), s.x.end()); };
  const SimulationResult r = Simulate(c, o, &rec);
  ASSERT_TRUE(r.ok());
  ASSERT_EQ(states.size(), 2u);
  const auto loop = MakeIiLoop(c);
  ClosedLoop<IiObserver>::State f{};
  loop.Evaluate(0.0, loop.initial_state(), &f);
  for (int i = 0; i < 5; ++i) {
    EXPECT_EQ(states[0][i], loop.initial_state()[i]);
    EXPECT_EQ(states[1][i], loop.initial_state()[i] + 1e-3 * f[i]) << "state " << i;
  }
  EXPECT_EQ(r.stats.steps, 1);
  EXPECT_EQ(r.stats.rhs_evals, 1);
}

// Constant e1 = 1, u = 2 on the grid: the trapezoidal rule is exact for constants and for the
// linear ITAE weight t, so ISE = T - a, ISC = 4 (T - a), ITAE = (T^2 - a^2) / 2.
TEST(TrapezoidMetricsTest, ExactForConstantsAndLinearWeight) {
  const double h = 0.01;
  const long n = 500, k0 = 120;  // T = 5, a = 1.2
  TrapezoidQuadrature<LoopMetricIntegrand::kSize> m(h, k0, n);
  LoopOutputs out;
  out.e1 = -1.0;
  out.u = 2.0;
  for (long k = 0; k <= n; ++k) m.Add(k, LoopMetricIntegrand{}(static_cast<double>(k) * h, out));
  const Metrics r = MetricsFromIntegrals(m.Result());
  EXPECT_NEAR(r.ise, 5.0 - 1.2, 1e-12);
  EXPECT_NEAR(r.isc, 4 * (5.0 - 1.2), 1e-12);
  EXPECT_NEAR(r.itae, (25.0 - 1.44) / 2, 1e-12);
}

TEST(EulerTest, WindowsAddUp) {
  LoopConfig c;
  c.scheme = Scheme::kIi;
  SimulationOptions whole;
  whole.dt = 1e-3;
  whole.T = 10;
  SimulationOptions head = whole, tail = whole;
  head.T = 2;
  tail.t_from = 2;
  const Metrics w = Simulate(c, whole).metrics, a = Simulate(c, head).metrics,
                b = Simulate(c, tail).metrics;
  EXPECT_NEAR(a.ise + b.ise, w.ise, 1e-12 * w.ise);
  EXPECT_NEAR(a.itae + b.itae, w.itae, 1e-12 * w.itae);
  EXPECT_NEAR(a.isc + b.isc, w.isc, 1e-12 * w.isc);
}

TEST(EulerTest, RunsAreBitIdentical) {
  LoopConfig c;
  c.scheme = Scheme::kStaSign;
  c.eo_0 = 1e-12;  // chattering run: the most sensitive to any hidden nondeterminism
  SimulationOptions o;
  o.dt = 1e-3;
  const Metrics a = Simulate(c, o).metrics, b = Simulate(c, o).metrics;
  EXPECT_EQ(a.ise, b.ise);
  EXPECT_EQ(a.itae, b.itae);
  EXPECT_EQ(a.isc, b.isc);
}

// The I&I observer pole -(th1 + k1)/J is -14267 1/s at k1 = 1e4: explicit Euler is unstable
// for h > 2/14267 = 0.14 ms, so at 1 ms the run must end as "diverged" with its time, and at
// 10 us it must not.
TEST(EulerTest, DivergenceIsReportedWithItsTime) {
  LoopConfig c;
  c.scheme = Scheme::kIi;
  c.k1 = 1e4;
  SimulationOptions o;
  o.dt = 1e-3;
  o.T = 1;
  const SimulationResult r = Simulate(c, o);
  EXPECT_EQ(r.status, SimulationStatus::kDiverged);
  EXPECT_GT(r.diverged_at, 0);
  EXPECT_LT(r.diverged_at, 1);
  EXPECT_TRUE(std::isnan(r.metrics.ise));
  o.dt = 1e-5;
  EXPECT_EQ(Simulate(c, o).status, SimulationStatus::kOk);
}

TEST(SimulationOptionsTest, Validation) {
  std::string error;
  SimulationOptions o;
  // Messages name the field (the CLI maps it to its flag, a study file to its key).
  EXPECT_FALSE(o.IsValid(&error));  // euler needs dt
  EXPECT_EQ(error, "SimulationOptions::dt: solver 'euler' is fixed-step and needs a step");
  o.dt = -1e-3;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_EQ(error, "SimulationOptions::dt = -0.001: must be > 0");
  o.dt = 7e-3;  // 60 / 7e-3 is not whole
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_EQ(error,
            "SimulationOptions::T = 60: must be a whole number of steps SimulationOptions::dt = "
            "0.007");
  o.dt = 1e-3;
  EXPECT_TRUE(o.IsValid(&error)) << error;
  o.T = -1;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_EQ(error, "SimulationOptions::T = -1: must be > 0");
  o.T = 60;
  o.t_from = 60;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_EQ(error, "SimulationOptions::t_from = 60: must be >= 0 and < SimulationOptions::T = 60");
  o.t_from = 0.0005;
  EXPECT_FALSE(o.IsValid(&error));
  o.t_from = 2;
  o.solver = "magic";
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_EQ(error.rfind("SimulationOptions::solver = 'magic': unknown solver (known: euler", 0), 0u)
      << error;
  EXPECT_EQ(GridSteps(60, 1e-4), 600000);
  EXPECT_EQ(GridSteps(0.3, 0.1), 3);
  EXPECT_EQ(GridSteps(0.35, 0.1), -1);
}

}  // namespace
}  // namespace obsverify
