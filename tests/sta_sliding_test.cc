// The sign STA in the CVODE references: roots on eo = 0, the Zeno approach to the second-order
// sliding set, Filippov sliding, and agreement with the h -> 0 limit of Euler.
#include <gtest/gtest.h>

#include <cmath>
#include <span>
#include <string>

#include "models/closed_loop_jacobian.h"
#include "models/loop_config.h"
#include "solvers/integrators/simulate_system.h"
#include "solvers/loop/simulate.h"
#include "tests/solver_test_configs.h"

namespace obsverify {
namespace {

using testing::PanelBSign;

SimulationResult RunLoop(const LoopConfig& c, const std::string& solver, double T, double dt = NAN,
                         double rtol = 1e-10) {
  SimulationOptions o;
  o.solver = solver;
  o.T = T;
  o.dt = dt;
  o.rtol = rtol;
  o.atol = rtol * 1e-2;
  return Simulate(c, o);
}

// Euler's ISE converges at first order (docs/model.md §2's scheme), and to the CVODE value: the
// errors against CVODE halve with h, and the Richardson extrapolate 2 E(h/2) - E(h) removes
// most of the remaining error. T = 5 s holds the whole transient (the ISE after 5 s is below
// 1e-9 of it).
void ExpectEulerConvergesTo(const LoopConfig& c, double reference, double T) {
  const double h[3] = {1e-4, 5e-5, 2.5e-5};
  double e[3];
  for (int i = 0; i < 3; ++i) {
    const SimulationResult r = RunLoop(c, "euler", T, h[i]);
    ASSERT_TRUE(r.ok()) << r.message;
    e[i] = r.metrics.ise;
  }
  for (int i = 0; i < 2; ++i) {
    const double ratio = (e[i] - reference) / (e[i + 1] - reference);
    EXPECT_GT(ratio, 1.7) << "h = " << h[i];
    EXPECT_LT(ratio, 2.3) << "h = " << h[i];
  }
  const double richardson = 2 * e[2] - e[1];
  EXPECT_LT(std::abs(richardson - reference), 0.2 * std::abs(e[2] - reference));
  EXPECT_LT(std::abs(richardson - reference) / reference, 5e-5)
      << "Richardson " << richardson << " CVODE " << reference;
}

class StaSliding : public ::testing::TestWithParam<const char*> {};

TEST_P(StaSliding, PanelBReportsRootsAndSlidingAndMatchesTheEulerLimit) {
  const double T = 5;
  const SimulationResult r = RunLoop(PanelBSign(), GetParam(), T);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_EQ(r.message, "ok");
  // The wrong start crosses eo = 0 a few times before the crossings become unresolvable;
  // then the observer slides for the rest of the run (|sigma_eq| < 1 throughout).
  EXPECT_GE(r.stats.roots, 3);
  EXPECT_LE(r.stats.roots, 20);
  EXPECT_EQ(r.stats.sliding_intervals, 1);
  EXPECT_GT(r.stats.jac_evals, 0);
  ExpectEulerConvergesTo(PanelBSign(), r.metrics.ise, T);
}

// Panel A: with the exact prior and start the observer is on its sliding set from t = 0
// (eo = 0, e2 = 0, sigma_eq = 0): CVODE slides from the start and never meets eo = 0
// again; the only roots are the saturation corners. Euler lands on the same response.
TEST_P(StaSliding, PanelAExactStartSlidesFromTheStart) {
  LoopConfig c;
  c.scheme = Scheme::kStaSign;
  c.gains = {1600, 1100};
  c.L = 15;
  const double T = 5;
  const SimulationResult r = RunLoop(c, GetParam(), T);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_EQ(r.stats.sliding_intervals, 1);
  EXPECT_LE(r.stats.roots, 2);  // into and out of saturation at most
  ExpectEulerConvergesTo(c, r.metrics.ise, T);
}

INSTANTIATE_TEST_SUITE_P(Cvode, StaSliding, ::testing::Values("cvode-bdf", "cvode-adams"),
                         [](const auto& p) {
                           return std::string(p.param[6] == 'b' ? "bdf" : "adams");
                         });

// The two CVODE methods agree on the sliding reference to their tolerance.
TEST(StaSlidingAgreement, BdfAndAdamsAgree) {
  const SimulationResult b = RunLoop(PanelBSign(), "cvode-bdf", 5);
  const SimulationResult a = RunLoop(PanelBSign(), "cvode-adams", 5);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_NEAR(a.metrics.ise, b.metrics.ise, 1e-7 * b.metrics.ise);
  EXPECT_NEAR(a.metrics.itae, b.metrics.itae, 1e-6 * b.metrics.itae);
  EXPECT_NEAR(a.metrics.isc, b.metrics.isc, 1e-6 * b.metrics.isc);
}

// A reference never grinds silently: the odeint adaptive steppers, which see the jump of
// sign(eo) as an error to resolve, stop at the step limit with status "failed" and the time
// they reached (where the observer reaches its sliding set, ~0.12 s).
TEST(StaSlidingLimits, AdaptiveOdeintStopsAtTheStepLimitWithItsTime) {
  for (const char* solver : {"dopri5", "cash-karp54", "rosenbrock4"}) {
    SimulationOptions o;
    o.solver = solver;
    o.T = 5;
    o.max_steps = 20000;
    const SimulationResult r = Simulate(PanelBSign(), o);
    EXPECT_EQ(r.status, SimulationStatus::kFailed) << solver;
    EXPECT_NE(r.message.find("step limit"), std::string::npos) << r.message;
    EXPECT_GT(r.t_end, 0.05) << solver;
    EXPECT_LT(r.t_end, 0.2) << solver;
    EXPECT_EQ(r.stats.steps + r.stats.rejected_steps, 20000) << solver;
  }
}

// A model that never admits sliding: CVODE then meets the accumulation of roots itself and
// must stop with the time and the reason (unresolved chattering or the step limit), not grind
// or return garbage.
class NeverSlides {
 public:
  using Loop = ClosedLoop<StaObserver>;
  using State = Loop::State;
  using Mode = Loop::Mode;
  static constexpr int kSize = Loop::kSize;
  static constexpr int kNumWitnesses = Loop::kNumWitnesses;
  explicit NeverSlides(const Loop& loop) : loop_(loop) {}
  const State& initial_state() const { return loop_.initial_state(); }
  LoopOutputs Evaluate(double t, const State& x, State* d) const { return loop_.Evaluate(t, x, d); }
  LoopOutputs EvaluateInMode(const Mode& m, double t, const State& x, State* d) const {
    return loop_.EvaluateInMode(m, t, x, d);
  }
  void CalcWitnesses(const Mode& m, double t, const State& x,
                     std::span<double, kNumWitnesses> g) const {
    loop_.CalcWitnesses(m, t, x, g);
  }
  Mode ModeAt(double t, const State& x) const { return loop_.ModeAt(t, x); }
  Mode ModeAfterWitness(const Mode& m, int slot, int dir) const {
    return loop_.ModeAfterWitness(m, slot, dir);
  }
  bool ModeHolds(const Mode& m, double t, const State& x) const { return loop_.ModeHolds(m, t, x); }
  bool HasSwitchingSurface() const { return true; }
  double SlidingResidual(const State& x) const { return loop_.SlidingResidual(x); }
  bool SlidingAdmissible(double, const State&) const { return false; }
  double EquivalentSigma(double t, const State& x) const { return loop_.EquivalentSigma(t, x); }
  double NextExcursion(double t, const State& x) const { return loop_.NextExcursion(t, x); }
  double SurfaceScale(const State& x) const { return loop_.SurfaceScale(x); }
  void ProjectOntoSlidingSet(State* x) const { loop_.ProjectOntoSlidingSet(x); }

 private:
  const Loop& loop_;
};

TEST(StaSlidingLimits, UnresolvableChatteringIsReportedWithItsTime) {
  const auto loop = MakeStaLoop(PanelBSign());
  const NeverSlides system(loop);
  static_assert(SlidingSystem<NeverSlides>);
  SimulationOptions o;
  o.solver = "cvode-bdf";
  o.T = 5;
  o.max_steps = 200000;
  const SimulationResult r = SimulateSystem(system, o);
  ASSERT_EQ(r.status, SimulationStatus::kFailed) << r.message;
  EXPECT_TRUE(r.message.find("chattering") != std::string::npos ||
              r.message.find("step limit") != std::string::npos)
      << r.message;
  // It stops where the real loop starts to slide, not at T.
  EXPECT_GT(r.t_end, 0.1);
  EXPECT_LT(r.t_end, 1.0);
  EXPECT_GT(r.stats.roots, 100);
}

}  // namespace
}  // namespace obsverify
