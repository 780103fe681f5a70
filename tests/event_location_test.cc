// Event location in the CVODE references on a relay whose switching times are known in closed
// form, and the switching surfaces of the real loop (saturation).
//
// Thermostat with hysteresis: x' = -x + 2 (heater on) or -x - 2 (off), x(0) = 0, on; it
// switches off when x rises to 1 and on when x falls to -1. In a phase towards c = +-2 from
// x0, x = c + (x0 - c) e^{-s}, so
//   on from 0 reaches 1 after ln 2, off from 1 reaches -1 after ln 3, on from -1 reaches 1
//   after ln 3:   switching times t_1 = ln 2, t_{k+1} = t_k + ln 3,
// and per phase of length tau, with A = x0 - c,
//   int x^2 = c^2 tau + 2 c A (1 - e^{-tau}) + A^2 (1 - e^{-2 tau}) / 2,   ISC = 4 T (u = +-2).
#include <gtest/gtest.h>

#include <cmath>
#include <span>
#include <vector>

#include "models/loop_config.h"
#include "solvers/integrators/simulate_system.h"
#include "solvers/loop/simulate.h"
#include "tests/solver_test_models.h"

namespace obsverify {
namespace {

struct Thermostat {
  static constexpr int kSize = 1;
  using State = std::array<double, 1>;
  struct Mode {
    int on = 1;
    friend bool operator==(const Mode&, const Mode&) = default;
  };
  static constexpr int kNumWitnesses = 2;

  State initial_state() const { return {0.0}; }
  LoopOutputs EvaluateInMode(const Mode& m, double, const State& x, State* d) const {
    const double c = m.on ? 2.0 : -2.0;
    if (d != nullptr) (*d)[0] = -x[0] + c;
    return {x[0], c, c, 0};
  }
  // A relay with hysteresis has memory; the free evaluation takes the mode a fresh start at x
  // would have. Only the event-aware solvers are run on this model.
  LoopOutputs Evaluate(double t, const State& x, State* d) const {
    return EvaluateInMode(ModeAt(t, x), t, x, d);
  }
  void CalcWitnesses(const Mode& m, double, const State& x, std::span<double, 2> g) const {
    g[0] = m.on ? 1.0 - x[0] : 1.0;  // falls through 0 when x rises to 1
    g[1] = m.on ? 1.0 : x[0] + 1.0;  // falls through 0 when x falls to -1
  }
  Mode ModeAt(double, const State& x) const { return {x[0] < 1.0 ? 1 : 0}; }
  Mode ModeAfterWitness(Mode m, int slot, int direction) const {
    if (direction < 0) m.on = slot == 0 ? 0 : 1;
    return m;
  }
  bool ModeHolds(const Mode& m, double, const State& x) const {
    return m.on ? x[0] <= 1.0 + 1e-9 : x[0] >= -1.0 - 1e-9;
  }
};
static_assert(HybridSystem<Thermostat>);

struct Phase {
  double t0, tau, x0, c;
};

std::vector<Phase> ExactPhases(double T) {
  std::vector<Phase> phases;
  double t = 0, x0 = 0, c = 2;
  while (t < T) {
    const double tau = std::min(std::log((c - x0) / (c - (c > 0 ? 1.0 : -1.0))), T - t);
    phases.push_back({t, tau, x0, c});
    t += tau;
    x0 = c > 0 ? 1.0 : -1.0;
    c = -c;
  }
  return phases;
}

double ExactX(const std::vector<Phase>& phases, double t) {
  for (const Phase& p : phases) {
    if (t <= p.t0 + p.tau) return p.c + (p.x0 - p.c) * std::exp(-(t - p.t0));
  }
  return std::nan("");
}

class EventLocation : public ::testing::TestWithParam<const char*> {};

TEST_P(EventLocation, RelaySwitchingTimesAndMetricsMatchTheClosedForm) {
  const double T = 10;
  const auto phases = ExactPhases(T);
  ASSERT_EQ(phases.size(), 10u);  // t_k = ln 2 + (k - 1) ln 3 < 10 for k = 1..9
  EXPECT_NEAR(phases[1].t0, std::log(2.0), 1e-15);
  EXPECT_NEAR(phases[2].t0, std::log(2.0) + std::log(3.0), 1e-15);
  double ise = 0;
  for (const Phase& p : phases) {
    const double A = p.x0 - p.c, e = std::exp(-p.tau);
    ise += p.c * p.c * p.tau + 2 * p.c * A * (1 - e) + A * A * (1 - e * e) / 2;
  }
  double itae = 0;
  for (const Phase& p : phases) {
    // x changes sign once per phase at most (monotone in a phase): split there.
    auto x = [&](double t) { return p.c + (p.x0 - p.c) * std::exp(-(t - p.t0)); };
    const double root = p.t0 + std::log((p.c - p.x0) / p.c);  // x(root) = 0
    auto piece = [&](double a, double b) {
      return testing::Integrate([&](double t) { return t * std::abs(x(t)); }, a, b, 16);
    };
    if (root > p.t0 && root < p.t0 + p.tau) {
      itae += piece(p.t0, root) + piece(root, p.t0 + p.tau);
    } else {
      itae += piece(p.t0, p.t0 + p.tau);
    }
  }

  SimulationOptions o;
  o.solver = GetParam();
  o.T = T;
  o.rtol = 1e-10;
  o.atol = 1e-12;
  double max_error = 0;
  int samples = 0;
  Recording rec;
  rec.every = 0.05;
  rec.sink = [&](const TrajectorySample& s) {
    ++samples;
    max_error = std::max(max_error, std::abs(s.x[0] - ExactX(phases, s.t)));
  };
  const SimulationResult r = SimulateSystem(Thermostat{}, o, &rec);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_EQ(r.message, "ok");  // every switching found as a root, none at a step end
  EXPECT_EQ(r.stats.roots, 9);
  EXPECT_EQ(r.stats.sliding_intervals, 0);
  EXPECT_EQ(samples, 201);
  // A switching located late by d leaves an error of ~3 d in x: this bounds d by ~1e-9.
  EXPECT_LT(max_error, 3e-9);
  EXPECT_NEAR(r.metrics.ise, ise, 1e-8 * ise);
  EXPECT_NEAR(r.metrics.itae, itae, 1e-8 * itae);
  EXPECT_NEAR(r.metrics.isc, 4 * T, 1e-10 * 4 * T);
}

INSTANTIATE_TEST_SUITE_P(Cvode, EventLocation, ::testing::Values("cvode-bdf", "cvode-adams"),
                         [](const auto& p) {
                           return std::string(p.param[6] == 'b' ? "bdf" : "adams");
                         });

// The real loop: at the paper's start u_raw = J (kp 0.3 - kv 2.1) = -1283 is beyond -200, so
// the loop begins saturated and CVODE locates the exit from saturation as a root: at the root
// |u_raw| = 200 to the root-finding tolerance, at the time where Euler's u_raw crosses the
// bound as h -> 0.
TEST(EventLocationLoop, SaturationExitIsARoot) {
  LoopConfig c;
  c.scheme = Scheme::kIi;
  c.gains = {1600, 1100};
  SimulationOptions o;
  o.solver = "cvode-bdf";
  o.T = 0.05;
  o.rtol = 1e-10;
  o.atol = 1e-12;
  double t_exit_cvode = -1, u_raw_at_exit = 0;
  Recording rec;
  rec.every = 0;  // every step: a root is a step end
  rec.sink = [&](const TrajectorySample& s) {
    if (t_exit_cvode < 0 && std::abs(s.out.u_raw) <= 200 * (1 + 1e-9)) {
      t_exit_cvode = s.t;
      u_raw_at_exit = s.out.u_raw;
    }
  };
  const SimulationResult r = Simulate(c, o, &rec);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_GE(r.stats.roots, 1);
  ASSERT_GT(t_exit_cvode, 0);
  EXPECT_NEAR(u_raw_at_exit, -200, 1e-6);
  // Euler's crossing of the bound, by linear interpolation of u_raw between grid points.
  o.solver = "euler";
  o.dt = 1e-6;
  double prev_t = 0, prev_u = -1e9, t_exit_euler = -1;
  rec.sink = [&](const TrajectorySample& s) {
    if (t_exit_euler < 0 && prev_u < -200 && s.out.u_raw >= -200) {
      t_exit_euler = prev_t + (-200 - prev_u) / (s.out.u_raw - prev_u) * (s.t - prev_t);
    }
    prev_t = s.t;
    prev_u = s.out.u_raw;
  };
  ASSERT_TRUE(Simulate(c, o, &rec).ok());
  ASSERT_GT(t_exit_euler, 0);
  // Euler's first-order error in the crossing time is O(h) = O(1e-6).
  EXPECT_NEAR(t_exit_cvode, t_exit_euler, 2e-5) << "cvode " << t_exit_cvode;
}

}  // namespace
}  // namespace obsverify
