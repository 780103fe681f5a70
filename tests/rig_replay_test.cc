// Replay of rig logs through every observer and solver, and the rig model under the recorded
// input.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <set>

#include "replay/replay.h"
#include "replay/rig_metrics.h"
#include "replay/rig_synth.h"
#include "tests/rig_test_util.h"

namespace obsverify {
namespace {

RigSynthOptions Tracking(Scheme scheme, std::uint64_t seed) {
  RigSynthOptions o;
  o.scheme = scheme;
  o.seed = seed;
  o.T = 3;
  return o;
}

const ReplayRun* Find(const ReplayResult& r, const std::string& observer,
                      const std::string& solver) {
  for (const ReplayRun& run : r.runs)
    if (run.observer == observer && run.solver == solver) return &run;
  return nullptr;
}

// The observer a log was made with, replayed as the rig runs it (Euler at the log rate),
// recomputes the logged duty exactly: same observer, same law, same inputs, same step.
TEST(ReplayTest, TheLoggedObserverRecomputesTheLoggedDuty) {
  for (Scheme scheme : {Scheme::kStaSign, Scheme::kStaBoundaryLayer, Scheme::kIi}) {
    const RigLog log = ParseRigLog(FormatRigLog(SynthesiseRigLog(Tracking(scheme, 2))), "tracking");
    ReplayOptions o;
    o.observers = {std::string(SchemeName(scheme))};
    const ReplayResult r = Replay(log, o);
    const ReplayRun* euler = Find(r, std::string(SchemeName(scheme)), "euler");
    ASSERT_NE(euler, nullptr);
    ASSERT_EQ(euler->status, SimulationStatus::kOk) << euler->message;
    ASSERT_TRUE(euler->control_rms_vs_log.has_value());
    EXPECT_EQ(*euler->control_rms_vs_log, 0.0) << SchemeName(scheme);
    // An accurate integration of the same observer is a different controller.
    const ReplayRun* rk4 = Find(r, std::string(SchemeName(scheme)), "rk4");
    ASSERT_NE(rk4, nullptr);
    EXPECT_GT(*rk4->control_rms_vs_log, 0.0);
  }
}

TEST(ReplayTest, EveryObserverOverEverySolver) {
  const RigLog log = SynthesiseRigLog(Tracking(Scheme::kStaSign, 3));
  const ReplayResult r = Replay(log, {});
  const std::vector<std::string> solvers = DefaultReplaySolvers();
  ASSERT_GE(solvers.size(), 3u);
  for (const char* observer : {"sta-sign", "sta-bl", "ii"})
    for (const std::string& solver : solvers) {
      const ReplayRun* run = Find(r, observer, solver);
      ASSERT_NE(run, nullptr) << observer << " " << solver;
      EXPECT_GT(run->stats.steps, 0);
      if (std::string(observer) == "sta-sign" && solver != "euler" && solver != "rk4") {
        // Held measurement: the sign STA starts on its sliding set (eo = 0, xh2 = 0 with
        // |u/J| < kis), where a smooth solver stalls. Reported, never ground through.
        EXPECT_EQ(run->status, SimulationStatus::kFailed) << solver;
        EXPECT_NE(run->message.find("sliding set"), std::string::npos) << run->message;
        continue;
      }
      EXPECT_EQ(run->status, SimulationStatus::kOk)
          << observer << " " << solver << ": " << run->message;
      ASSERT_TRUE(run->bands.has_value());
      EXPECT_EQ(run->bands->bands.size(), 3u);
    }
  // Where both succeed, an accurate solver of the held-input observer agrees with rk4 at the
  // log rate far better than either does with the rig's Euler step.
  for (const char* observer : {"sta-bl", "ii"}) {
    const double euler = Find(r, observer, "euler")->velocity_rms_error;
    const double rk4 = Find(r, observer, "rk4")->velocity_rms_error;
    const double cvode = Find(r, observer, "cvode-bdf")->velocity_rms_error;
    const double dopri5 = Find(r, observer, "dopri5")->velocity_rms_error;
    EXPECT_NEAR(cvode, dopri5, 1e-3 * dopri5) << observer;
    EXPECT_LT(std::abs(rk4 - dopri5), std::abs(euler - dopri5)) << observer;
  }
  for (const std::string& solver : solvers) {
    const ReplayRun* run = Find(r, "model", solver);
    ASSERT_NE(run, nullptr) << solver;
    EXPECT_TRUE(run->position_rms_error.has_value());
  }
  EXPECT_NE(Find(r, "fd", "none"), nullptr);
  // The implicit STA is a discrete map (docs/model.md §1.5): one run, no solver.
  const ReplayRun* implicit = Find(r, "sta-implicit", "none");
  ASSERT_NE(implicit, nullptr);
  EXPECT_EQ(implicit->status, SimulationStatus::kOk) << implicit->message;
  EXPECT_EQ(r.runs.size(), 3 * solvers.size() + 2 + solvers.size());
  // The log's own metrics, as the synthesiser computed them.
  const auto m = LogTrackingMetrics(log);
  ASSERT_TRUE(r.log_metrics.has_value());
  EXPECT_EQ(r.log_metrics->ise, m->ise);
}

// The implicit STA is accepted by name and replayed beside the sign STA: its velocity estimate
// tracks the log as closely as the sign STA's at the rig's Euler step (within a factor of two),
// and its replayed control differs from the logged one (the log was made with the sign STA).
TEST(ReplayTest, ImplicitStaIsReplayedBesideTheOthers) {
  const RigLog log = SynthesiseRigLog(Tracking(Scheme::kStaSign, 4));
  ReplayOptions o;
  o.observers = {"sta-implicit", "sta-sign"};
  o.solvers = {"euler"};
  std::string error;
  ASSERT_TRUE(o.IsValid(&error)) << error;
  const ReplayResult r = Replay(log, o);
  const ReplayRun* implicit = Find(r, "sta-implicit", "none");
  const ReplayRun* sign = Find(r, "sta-sign", "euler");
  ASSERT_NE(implicit, nullptr);
  ASSERT_NE(sign, nullptr);
  ASSERT_EQ(implicit->status, SimulationStatus::kOk) << implicit->message;
  EXPECT_EQ(implicit->stats.steps, static_cast<long>(log.size()));
  EXPECT_TRUE(std::isfinite(implicit->velocity_rms_error));
  EXPECT_LT(implicit->velocity_rms_error, 2 * sign->velocity_rms_error);
  ASSERT_TRUE(implicit->control_rms_vs_log.has_value());
  EXPECT_GT(*implicit->control_rms_vs_log, 0.0);
  o.observers = {"sta-implicitx"};
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("sta-implicit"), std::string::npos) << error;
}

// On a log of the ideal plant with an almost exact encoder and no disturbance, the model IS
// the plant: an accurate solver reproduces the logged position closely, and Euler at the log
// rate (first order) less closely.
TEST(ReplayTest, ModelOfTheIdealPlantFollowsTheLog) {
  RigSynthOptions o = Tracking(Scheme::kStaBoundaryLayer, 4);
  o.plant = RigPlantParams::Ideal(o.plant.J, o.plant.b, o.plant.c, o.vt);
  o.disturbance_std = 0;
  o.counts_per_rev = 1e12;
  const RigLog log = SynthesiseRigLog(o);
  ReplayOptions at_rest;
  at_rest.initial_velocity = 0;  // the synthesised rig starts at rest
  const ReplayResult r = Replay(log, at_rest);
  const ReplayRun* rk4 = Find(r, "model", "rk4");
  const ReplayRun* euler = Find(r, "model", "euler");
  ASSERT_NE(rk4, nullptr);
  ASSERT_NE(euler, nullptr);
  // RK4 at 2 ms against the synthesiser's RK4 at 0.1 ms: far below one encoder quantum of the
  // paper's rig (7.5e-4 rad) over 3 s.
  EXPECT_LT(*rk4->position_max_error, 1e-5);
  EXPECT_GT(*euler->position_rms_error, 10 * *rk4->position_rms_error);
  // With the exact plant model and no quantisation, the STA (b.l.) velocity estimate agrees
  // with the smoothed derivative far better than the quantum of a plain difference on the
  // paper's encoder (0.375 rad/s).
  EXPECT_LT(Find(r, "sta-bl", "euler")->velocity_rms_error, 0.05);
}

TEST(ReplayTest, IdentificationLogHasNoReference) {
  RigSynthOptions o;
  o.experiment = RigExperiment::kIdentification;
  o.levels = 2;
  o.hold = 0.6;
  o.phase_b_duration = 0.5;
  const ReplayResult r = Replay(SynthesiseRigLog(o), {});
  EXPECT_FALSE(r.log_metrics.has_value());
  const ReplayRun* run = Find(r, "ii", "euler");
  ASSERT_NE(run, nullptr);
  EXPECT_FALSE(run->control_rms_vs_log.has_value());
  EXPECT_FALSE(run->bands.has_value());
  EXPECT_TRUE(Find(r, "model", "euler")->bands.has_value());
}

// A figure is a result only if it is a number the doubles hold: a gain at the overflow scale
// (L = 1e308) drives the explicit STA's errors to ~1e305, whose squares overflow, and each such
// run fails naming the figure, with no figures of its own. The implicit STA stays bounded under
// any gain (docs/model.md §1.5); ii, fd and the model do not use L.
TEST(ReplayTest, OverflowedRunFailsNamingTheFigure) {
  const RigLog log = SynthesiseRigLog(Tracking(Scheme::kStaSign, 7));
  ReplayOptions o;
  o.L = 1e308;
  o.observers = {"sta-sign", "sta-bl", "sta-implicit", "ii", "fd"};
  o.solvers = {"euler", "rk4"};
  const ReplayResult r = Replay(log, o);
  int failed = 0;
  for (const ReplayRun& run : r.runs) {
    SCOPED_TRACE(run.observer + " " + run.solver + ": " + run.message);
    if (run.status == SimulationStatus::kOk) {
      EXPECT_TRUE(run.observer == "sta-implicit" || run.observer == "ii" || run.observer == "fd" ||
                  run.observer == "model");
      for (double x : {run.velocity_rms_error, run.velocity_max_error}) {
        EXPECT_TRUE(std::isfinite(x));
        EXPECT_LT(std::abs(x), 1e100);
      }
      continue;
    }
    ++failed;
    EXPECT_EQ(run.status, SimulationStatus::kFailed);
    EXPECT_TRUE(run.message.find("not finite") != std::string::npos ||
                run.message.find("non-finite") != std::string::npos);
    EXPECT_TRUE(std::isnan(run.velocity_rms_error));
    EXPECT_TRUE(std::isnan(run.velocity_max_error));
    EXPECT_FALSE(run.control_rms_vs_log.has_value());
    EXPECT_FALSE(run.isc_replayed.has_value());
    EXPECT_FALSE(run.bands.has_value());
  }
  // Every explicit STA run: sta-sign and sta-bl with two solvers each.
  EXPECT_EQ(failed, 4);
}

// The same through the command line: the run's status and reason, null figures, exit 0.
TEST(ReplayTest, CommandLineReportsTheOverflowedRun) {
  const std::string path = testing_rig::TempPath("overflow.csv");
  WriteRigLog(SynthesiseRigLog(Tracking(Scheme::kStaSign, 7)), path);
  const testing_rig::CliRun r = testing_rig::RunCli(
      "replay " + path + " --L 1e308 --observers sta-sign --solvers euler --json", "overflow");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  bool seen = false;
  for (const auto& run : j["runs"]) {
    if (run["observer"] != "sta-sign") continue;
    seen = true;
    EXPECT_EQ(run["status"], "failed") << run.dump();
    EXPECT_NE(run["message"].get<std::string>().find("velocity_rms_error"), std::string::npos)
        << run.dump();
    EXPECT_TRUE(run["velocity_max_error"].is_null()) << run.dump();
    EXPECT_TRUE(run["control_rms_vs_log"].is_null()) << run.dump();
  }
  EXPECT_TRUE(seen);
}

TEST(ReplayTest, CommandLineJsonHasRuns) {
  const std::string path = testing_rig::TempPath("run.csv");
  WriteRigLog(SynthesiseRigLog(Tracking(Scheme::kIi, 5)), path);
  const testing_rig::CliRun r = testing_rig::RunCli("replay " + path + " --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_TRUE(j.contains("runs"));
  std::set<std::string> observers;
  for (const auto& run : j["runs"]) {
    for (const char* key : {"observer", "solver", "ise", "itae", "isc", "velocity_rms_error",
                            "position_rms_error", "spectrum", "status"})
      EXPECT_TRUE(run.contains(key)) << key;
    observers.insert(run["observer"].get<std::string>());
    EXPECT_GT(run["ise"].get<double>(), 0);
  }
  EXPECT_EQ(observers,
            (std::set<std::string>{"sta-sign", "sta-bl", "sta-implicit", "ii", "fd", "model"}));

  const testing_rig::CliRun table = testing_rig::RunCli("replay " + path, "table");
  ASSERT_EQ(table.status, 0) << table.err;
  EXPECT_NE(table.out.find("sta-sign"), std::string::npos);

  for (const std::string args : {" --solvers warp", " --observers pid", " --J -1"}) {
    const testing_rig::CliRun bad = testing_rig::RunCli("replay " + path + args, "bad");
    EXPECT_EQ(bad.status, 2) << args;
    EXPECT_TRUE(bad.out.empty()) << args;
  }
}

}  // namespace
}  // namespace obsverify
