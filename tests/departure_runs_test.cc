// Kicks at a time (models/timed_kick.h, docs/model.md §4): their semantics in every fixed-step
// path (the solvers, the realisations, the lanes), their validation, and runs that share the
// nominal run up to the kick (solvers/realisations/departure_runs.h) against Simulate() of each
// member.
#include "solvers/realisations/departure_runs.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <string>
#include <thread>
#include <vector>

#include "solvers/loop/lane_euler_sta.h"
#include "solvers/loop/simulate.h"
#include "solvers/realisations/arithmetic.h"
#include "solvers/realisations/vector_math.h"

namespace obsverify {
namespace {

bool SameBits(double a, double b) {
  return (std::isnan(a) && std::isnan(b)) ||
         std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

// Every field of the result, bit for bit (NaN equals NaN).
void ExpectSame(const SimulationResult& a, const SimulationResult& b, const std::string& what) {
  EXPECT_EQ(a.status, b.status) << what;
  EXPECT_EQ(a.message, b.message) << what;
  EXPECT_EQ(a.note, b.note) << what;
  EXPECT_TRUE(SameBits(a.t_end, b.t_end)) << what;
  EXPECT_TRUE(SameBits(a.diverged_at, b.diverged_at)) << what;
  EXPECT_TRUE(SameBits(a.metrics.ise, b.metrics.ise))
      << what << ": ise " << a.metrics.ise << " vs " << b.metrics.ise;
  EXPECT_TRUE(SameBits(a.metrics.itae, b.metrics.itae))
      << what << ": itae " << a.metrics.itae << " vs " << b.metrics.itae;
  EXPECT_TRUE(SameBits(a.metrics.isc, b.metrics.isc))
      << what << ": isc " << a.metrics.isc << " vs " << b.metrics.isc;
  EXPECT_TRUE(SameBits(a.path.eo_sup, b.path.eo_sup)) << what;
  EXPECT_TRUE(SameBits(a.path.e2_sup, b.path.e2_sup)) << what;
  EXPECT_TRUE(SameBits(a.path.u_tv, b.path.u_tv)) << what;
  EXPECT_EQ(a.path.on_invariant, b.path.on_invariant) << what;
  EXPECT_EQ(a.stats.steps, b.stats.steps) << what;
  EXPECT_EQ(a.stats.rhs_evals, b.stats.rhs_evals) << what;
  EXPECT_EQ(a.stats.rejected_steps, b.stats.rejected_steps) << what;
  EXPECT_EQ(a.stats.roots, b.stats.roots) << what;
}

std::string Num(double x) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", x);
  return text;
}

bool SameResult(const SimulationResult& a, const SimulationResult& b) {
  return a.status == b.status && SameBits(a.metrics.ise, b.metrics.ise) &&
         SameBits(a.metrics.itae, b.metrics.itae) && SameBits(a.metrics.isc, b.metrics.isc) &&
         SameBits(a.path.eo_sup, b.path.eo_sup) && SameBits(a.path.u_tv, b.path.u_tv);
}

LoopConfig PanelA(Scheme s) {
  LoopConfig c;
  c.scheme = s;
  c.gains = {1600, 1100};
  c.L = 20;
  return c;
}

SimulationOptions Options(const char* solver = "euler", double T = 2, double dt = 1e-3) {
  SimulationOptions o;
  o.solver = solver;
  o.dt = dt;
  o.T = T;
  return o;
}

TimedKick Kick(double t, int state = 3, double size = 0, double sign = 1) {
  return KickAt(t, state, size, sign);
}

LoopConfig WithKick(LoopConfig c, const TimedKick& k) {
  c.kick = k;
  return c;
}

// One fixed-step path: a solver and a realisation.
struct Path {
  const char* solver;
  Arithmetic arithmetic;
  const char* name;
};

std::vector<Path> FixedStepPaths() {
  std::vector<Path> p{{"euler", Arithmetic::kPlain, "euler"},
                      {"odeint-euler", Arithmetic::kPlain, "odeint-euler"},
                      {"rk4", Arithmetic::kPlain, "rk4"},
                      {"sampled", Arithmetic::kPlain, "sampled"},
                      {"euler", Arithmetic::kObserverOrderB, "order-b"},
                      {"euler", Arithmetic::kObserverOrderC, "order-c"}};
  if (CpuHasFma()) p.push_back({"euler", Arithmetic::kFused, "fused"});
  if (vector_abi::Available()) p.push_back({"euler", Arithmetic::kVector, "vector"});
  return p;
}

std::vector<Scheme> AllSchemes() {
  return {Scheme::kStaSign, Scheme::kStaBoundaryLayer, Scheme::kStaImplicit, Scheme::kIi};
}

// A kick of xh2 at t = 0 is the start xh2(0) + delta: the observers take xh2_0 as their state
// as it is (the I&I's x2i = xh2_0 - (k1 / J) x1(0) is xh2_0 exactly for x1(0) = 0, and its
// state 2 is x2i), so both runs start from the same bits.
TEST(TimedKick, KickOfXh2AtZeroIsTheShiftedStartInEveryPath) {
  for (const Path& path : FixedStepPaths()) {
    for (Scheme s : AllSchemes()) {
      if (s == Scheme::kIi && path.arithmetic != Arithmetic::kPlain) continue;
      const int xh2 = s == Scheme::kIi ? 2 : 3;
      for (double size : {0.0, 1e-15, 1e-6}) {
        for (double sign : {1.0, -1.0}) {
          SimulationOptions o = Options(path.solver);
          o.arithmetic = path.arithmetic;
          LoopConfig shifted = PanelA(s);
          shifted.xh2_0 = 0.5;
          const double delta =
              size != 0 ? size : std::numeric_limits<double>::epsilon() * std::max(0.5, 1.0);
          const LoopConfig kicked = WithKick(shifted, Kick(0, xh2, size, sign));
          shifted.xh2_0 += sign * delta;
          const std::string what = std::string(path.name) + " " + std::string(SchemeName(s)) +
                                   " size " + Num(size) + " sign " + Num(sign);
          const SimulationResult a = Simulate(kicked, o);
          ASSERT_TRUE(a.ok()) << what << ": " << a.message;
          ExpectSame(a, Simulate(shifted, o), what);
        }
      }
    }
  }
}

struct Sample {
  double t;
  std::vector<double> x;
};

std::vector<Sample> Record(const LoopConfig& c, const SimulationOptions& o) {
  std::vector<Sample> samples;
  Recording rec;
  rec.sink = [&](const TrajectorySample& s) {
    samples.push_back({s.t, std::vector<double>(s.x.begin(), s.x.end())});
  };
  const SimulationResult r = Simulate(c, o, &rec);
  EXPECT_TRUE(r.ok()) << r.message;
  return samples;
}

// At the kick's grid point the recorded state is the nominal one with x[state] kicked, every
// sample before it is the nominal's, and the first one after it differs.
TEST(TimedKick, RecordedStateIsKickedAtItsGridPoint) {
  for (const Path& path : FixedStepPaths()) {
    for (Scheme s : AllSchemes()) {
      if (s == Scheme::kIi && path.arithmetic != Arithmetic::kPlain) continue;
      for (int state : {0, 1, 2, 3}) {
        SimulationOptions o = Options(path.solver);
        o.arithmetic = path.arithmetic;
        const LoopConfig base = PanelA(s);
        // 0.25 s is not a grid point of its own double: step 250 all the same.
        const TimedKick kick = Kick(0.25, state, state == 1 ? 1e-9 : 0, state == 2 ? -1 : 1);
        const std::vector<Sample> nominal = Record(base, o);
        const std::vector<Sample> kicked = Record(WithKick(base, kick), o);
        const std::string what = std::string(path.name) + " " + std::string(SchemeName(s)) +
                                 " state " + std::to_string(state);
        ASSERT_EQ(nominal.size(), 2001u) << what;
        ASSERT_EQ(kicked.size(), nominal.size()) << what;
        const long k = KickStep(kick.t, o.dt);
        ASSERT_EQ(k, 250);
        for (long i = 0; i < k; ++i)
          ASSERT_EQ(kicked[i].x, nominal[i].x) << what << " sample " << i;
        for (std::size_t j = 0; j < nominal[k].x.size(); ++j) {
          const double expected =
              static_cast<int>(j) == state ? Kicked(kick, nominal[k].x[j]) : nominal[k].x[j];
          EXPECT_TRUE(SameBits(kicked[k].x[j], expected)) << what << " x[" << j << "]";
        }
        EXPECT_NE(kicked[k].x, nominal[k].x) << what;
        EXPECT_NE(kicked[k + 1].x, nominal[k + 1].x) << what;
      }
    }
  }
}

// The sign STA on its invariant leaves it when xh1 is kicked by one unit of round-off.
TEST(TimedKick, KickOfXh1LeavesTheInvariant) {
  const SimulationOptions o = Options("euler", 10);
  const LoopConfig base = PanelA(Scheme::kStaSign);
  const SimulationResult nominal = Simulate(base, o);
  ASSERT_TRUE(nominal.ok());
  EXPECT_TRUE(nominal.path.on_invariant);
  const SimulationResult kicked = Simulate(WithKick(base, Kick(5, 2)), o);
  ASSERT_TRUE(kicked.ok());
  EXPECT_FALSE(kicked.path.on_invariant);
}

TEST(TimedKick, KickStepIsTheFirstGridPointAtOrAfterT) {
  EXPECT_EQ(KickStep(0, 1e-3), 0);
  EXPECT_EQ(KickStep(0.1, 1e-3), 100);
  EXPECT_EQ(KickStep(59.9, 1e-3), 59900);
  EXPECT_EQ(KickStep(0.1 + 1e-7, 1e-3), 101);
  EXPECT_EQ(KickStep(0.1 - 1e-13, 1e-3), 100);  // within 1e-9 h of the grid point
  EXPECT_EQ(KickStep(-1, 1e-3), -1);
  EXPECT_EQ(KickStep(1, 0), -1);
  EXPECT_EQ(KickStep(1e300, 1e-3), -1);
}

TEST(TimedKick, NeedsAFixedStepSolver) {
  for (const char* solver : {"cvode-bdf", "dopri5", "rosenbrock4"}) {
    const SimulationResult r =
        Simulate(WithKick(PanelA(Scheme::kStaSign), Kick(0.5)), Options(solver, 2, 1e-3));
    EXPECT_EQ(r.status, SimulationStatus::kFailed) << solver;
    EXPECT_EQ(r.message,
              std::string("a kick at a time needs a fixed-step solver (euler, odeint-euler, "
                          "rk4, sampled); got '") +
                  solver + "'");
  }
}

TEST(TimedKick, MustComeBeforeTheLastStep) {
  const SimulationOptions o = Options("euler", 2, 1e-3);
  // 1.9995 s is step 2000 = n: there is no step from it.
  for (double t : {2.0, 1.9995, 3.0}) {
    const SimulationResult r = Simulate(WithKick(PanelA(Scheme::kStaSign), Kick(t)), o);
    EXPECT_EQ(r.status, SimulationStatus::kFailed) << t;
    EXPECT_NE(r.message.find("LoopConfig::kick.t"), std::string::npos) << r.message;
    EXPECT_NE(r.message.find("must be before the last step"), std::string::npos) << r.message;
  }
  EXPECT_TRUE(Simulate(WithKick(PanelA(Scheme::kStaSign), Kick(1.999)), o).ok());
}

TEST(TimedKick, IsValidChecksEveryField) {
  struct Bad {
    TimedKick kick;
    const char* field;
  };
  TimedKick inf_t = Kick(std::numeric_limits<double>::infinity());
  TimedKick neg_t = Kick(-1);
  TimedKick state = Kick(1, 4);
  TimedKick neg_state = Kick(1, -1);
  TimedKick big = Kick(1, 3, 2e-3);
  TimedKick nan_size = Kick(1, 3, std::numeric_limits<double>::quiet_NaN());
  TimedKick neg_size = Kick(1, 3, -1e-9);
  TimedKick sign = Kick(1, 3, 0, 0.5);
  TimedKick scale = Kick(1);
  scale.scale = 0;
  for (const Bad& b :
       {Bad{inf_t, "kick.t"}, Bad{neg_t, "kick.t"}, Bad{state, "kick.state"},
        Bad{neg_state, "kick.state"}, Bad{big, "kick.size"}, Bad{nan_size, "kick.size"},
        Bad{neg_size, "kick.size"}, Bad{sign, "kick.sign"}, Bad{scale, "kick.scale"}}) {
    std::string error;
    EXPECT_FALSE(WithKick(PanelA(Scheme::kStaSign), b.kick).IsValid(&error)) << b.field;
    EXPECT_NE(error.find(std::string("LoopConfig::") + b.field), std::string::npos) << error;
  }
  // The I&I loop has five states.
  LoopConfig ii = WithKick(PanelA(Scheme::kIi), Kick(1, 4));
  EXPECT_TRUE(ii.IsValid(nullptr));
  ii.kick.state = 5;
  EXPECT_FALSE(ii.IsValid(nullptr));
  EXPECT_TRUE(PanelA(Scheme::kStaSign).IsValid(nullptr));  // inactive: nothing to check
}

// Lanes of members that differ in their kicks: each is Simulate() of its own configuration.
TEST(TimedKick, LanesApplyEachLanesKick) {
  for (Scheme s : {Scheme::kStaSign, Scheme::kStaBoundaryLayer, Scheme::kStaImplicit}) {
    for (Arithmetic a :
         {Arithmetic::kPlain, Arithmetic::kObserverOrderB, Arithmetic::kObserverOrderC}) {
      SimulationOptions o = Options("euler", 3);
      o.arithmetic = a;
      std::vector<LoopConfig> configs;
      const LoopConfig base = PanelA(s);
      configs.push_back(base);  // no kick
      configs.push_back(WithKick(base, Kick(0, 3)));
      configs.push_back(WithKick(base, Kick(0.5, 2, 0, -1)));
      configs.push_back(WithKick(base, Kick(1, 1, 1e-15)));
      configs.push_back(WithKick(base, Kick(1, 0, 1e-9, -1)));
      configs.push_back(WithKick(base, Kick(2.999, 3, 1e-15)));
      configs.push_back(WithKick(base, Kick(3, 3)));  // after the last step: Simulate() refuses
      const std::vector<SimulationResult> lanes = SimulateLanes<8>(configs, o);
      ASSERT_EQ(lanes.size(), configs.size());
      for (std::size_t i = 0; i < configs.size(); ++i)
        ExpectSame(lanes[i], Simulate(configs[i], o),
                   std::string(SchemeName(s)) + " " + std::string(ArithmeticName(a)) + " lane " +
                       std::to_string(i));
      EXPECT_EQ(lanes.back().status, SimulationStatus::kFailed);
      EXPECT_FALSE(SameResult(lanes[1], lanes[0]));
    }
  }
}

// The kicks of the runner tests, on T = 2 s at 1 ms (n = 2000) with checkpoints every 64 steps:
// at t = 0, at a checkpoint (step 128) and either side of it, one step before T, of size 0 (one
// ulp) and 1e-15, both signs, states 1, 2 and 3; 13 of them, not a multiple of the lane width.
std::vector<TimedKick> RunnerKicks() {
  return {Kick(0, 3),
          Kick(0, 2, 1e-15, -1),
          Kick(0.128, 3, 1e-15),
          Kick(0.127, 1),
          Kick(0.129, 2, 0, -1),
          Kick(1.999, 3),
          Kick(1.999, 1, 0, -1),
          Kick(0.5, 2),
          Kick(1.0, 3, 1e-15, -1),
          Kick(0.75, 1, 1e-15),
          Kick(1.5, 3, 0, -1),
          Kick(0.064, 2, 1e-15),
          Kick(1.2345, 3)};
}

constexpr long kEvery = 64;

void ExpectRunnerIsSimulate(const LoopConfig& base, const SimulationOptions& o,
                            const std::vector<TimedKick>& kicks, int lanes,
                            const std::string& what) {
  const DepartureRunner runner(base, o, kEvery);
  ExpectSame(runner.nominal(), Simulate(base, o), what + " nominal");
  const std::vector<SimulationResult> r = runner.Run(kicks, lanes);
  ASSERT_EQ(r.size(), kicks.size());
  for (std::size_t i = 0; i < kicks.size(); ++i) {
    const SimulationResult alone = Simulate(WithKick(base, kicks[i]), o);
    ExpectSame(r[i], alone, what + " kick " + std::to_string(i));
  }
}

TEST(DepartureRunner, EveryMemberIsSimulateBitForBit) {
  std::vector<Arithmetic> realisations{Arithmetic::kPlain, Arithmetic::kObserverOrderB,
                                       Arithmetic::kObserverOrderC};
  if (CpuHasFma()) realisations.push_back(Arithmetic::kFused);  // member by member
  if (vector_abi::Available()) realisations.push_back(Arithmetic::kVector);
  for (Scheme s : {Scheme::kStaSign, Scheme::kStaBoundaryLayer, Scheme::kStaImplicit}) {
    for (Arithmetic a : realisations) {
      SimulationOptions o = Options("euler", 2);
      o.arithmetic = a;
      ExpectRunnerIsSimulate(PanelA(s), o, RunnerKicks(), 8,
                             std::string(SchemeName(s)) + " " + std::string(ArithmeticName(a)));
    }
  }
}

TEST(DepartureRunner, OtherLoopsAndSolversRunMemberByMember) {
  ExpectRunnerIsSimulate(PanelA(Scheme::kIi), Options("euler", 2), RunnerKicks(), 8, "ii");
  ExpectRunnerIsSimulate(PanelA(Scheme::kStaSign), Options("rk4", 2), RunnerKicks(), 8, "rk4");
  ExpectRunnerIsSimulate(PanelA(Scheme::kStaImplicit), Options("sampled", 2), RunnerKicks(), 8,
                         "sampled");
  // A solver that refuses kicks: every member fails as Simulate() does.
  const DepartureRunner runner(PanelA(Scheme::kStaSign), Options("cvode-bdf", 2));
  const std::vector<TimedKick> one{Kick(0.5)};
  EXPECT_TRUE(runner.nominal().ok());
  EXPECT_EQ(runner.Run(one)[0].message,
            "a kick at a time needs a fixed-step solver (euler, odeint-euler, rk4, sampled); got "
            "'cvode-bdf'");
}

TEST(DepartureRunner, AnyLaneCountAndBatchOrderGiveTheSameMembers) {
  const LoopConfig base = PanelA(Scheme::kStaSign);
  const SimulationOptions o = Options("euler", 2);
  for (int lanes : {1, 3, 8, 16})
    ExpectRunnerIsSimulate(base, o, RunnerKicks(), lanes, "lanes " + std::to_string(lanes));
}

TEST(DepartureRunner, UnkickedAndInvalidMembersAreSimulate) {
  const LoopConfig base = PanelA(Scheme::kStaBoundaryLayer);
  const SimulationOptions o = Options("euler", 2);
  // Inactive, after the last step, a bad state, and a valid one among them.
  const std::vector<TimedKick> kicks{TimedKick{}, Kick(2), Kick(1, 7), Kick(1, 3, 5e-3), Kick(0.3)};
  ExpectRunnerIsSimulate(base, o, kicks, 8, "unkicked and invalid");
  const DepartureRunner runner(base, o, kEvery);
  const std::vector<SimulationResult> r = runner.Run(kicks);
  EXPECT_TRUE(r[0].ok());
  for (int i : {1, 2, 3}) EXPECT_EQ(r[i].status, SimulationStatus::kFailed) << i;
  EXPECT_TRUE(r[4].ok());
}

// The nominal diverges (a bound the transient exceeds): members kicked before that step run
// and diverge as their own Simulate() does; members kicked at or after it are the nominal.
TEST(DepartureRunner, ANominalThatDivergesEndsTheLaterMembers) {
  const LoopConfig base = PanelA(Scheme::kStaSign);
  SimulationOptions o = Options("euler", 2);
  o.divergence_bound = 2;  // the transient peaks at |x2| = 2.07 near t = 0.41 s
  const SimulationResult nominal = Simulate(base, o);
  ASSERT_EQ(nominal.status, SimulationStatus::kDiverged);
  ASSERT_GT(nominal.diverged_at, 0.1);
  ASSERT_LT(nominal.diverged_at, 1.9);
  const double td = nominal.diverged_at;
  const double h = o.dt;
  const std::vector<TimedKick> kicks{Kick(0),     Kick(td - 2 * h, 2), Kick(td - h, 3, 1e-3),
                                     Kick(td, 3), Kick(td + 0.1, 2),   Kick(1.999, 1)};
  ExpectRunnerIsSimulate(base, o, kicks, 8, "diverged nominal");
  const DepartureRunner runner(base, o, kEvery);
  const std::vector<SimulationResult> r = runner.Run(kicks);
  ExpectSame(r[3], nominal, "kick at the divergence");
  ExpectSame(r[5], nominal, "kick after the divergence");
}

TEST(DepartureRunner, RunIsThreadSafe) {
  const LoopConfig base = PanelA(Scheme::kStaSign);
  const SimulationOptions o = Options("euler", 2);
  const DepartureRunner runner(base, o, kEvery);
  const std::vector<TimedKick> kicks = RunnerKicks();
  const std::vector<SimulationResult> serial = runner.Run(kicks);
  std::vector<std::vector<SimulationResult>> parallel(4);
  std::vector<std::thread> threads;
  for (auto& out : parallel) threads.emplace_back([&] { out = runner.Run(kicks); });
  for (std::thread& t : threads) t.join();
  for (const auto& out : parallel)
    for (std::size_t i = 0; i < kicks.size(); ++i) ExpectSame(out[i], serial[i], "parallel");
}

// The runner advances the nominal once and each batch from its checkpoint only: a kick one step
// before T resumes at step 1984 (the checkpoint 31 * 64) and takes 16 steps.
TEST(DepartureRunner, StepsRunCountsTheSharedPrefixOnce) {
  const DepartureRunner runner(PanelA(Scheme::kStaSign), Options("euler", 2), kEvery);
  EXPECT_EQ(runner.StepsRun(), 2000);
  const std::vector<TimedKick> last{Kick(1.999), Kick(1.99, 2)};
  runner.Run(last);
  EXPECT_EQ(runner.StepsRun(), 2000 + 16);
  const std::vector<TimedKick> first{Kick(0.001)};
  runner.Run(first);
  EXPECT_EQ(runner.StepsRun(), 2000 + 16 + 2000);
}

TEST(DepartureRunner, ABaseWithAKickIsRefused) {
  const DepartureRunner runner(WithKick(PanelA(Scheme::kStaSign), Kick(1)), Options());
  EXPECT_EQ(runner.nominal().status, SimulationStatus::kFailed);
  const std::vector<TimedKick> one{Kick(0.5)};
  EXPECT_EQ(runner.Run(one)[0].status, SimulationStatus::kFailed);
}

}  // namespace
}  // namespace obsverify
