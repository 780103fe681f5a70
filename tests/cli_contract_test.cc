// The command-line contract (docs/cli.md §1, §2) and the results that must not be garbage:
// one regression test per defect found in it, each run on the built binary.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <string>
#include <vector>

#include "solvers/simulation_options.h"
#include "studies/work_precision.h"
#include "tests/cli_run.h"

namespace obsverify {
namespace {

using test_support::CliRun;
using test_support::Lines;
using test_support::RunCli;
using test_support::TempPath;

// Exit 2, one line "obsverify: error: ..." on stderr, nothing on stdout.
void ExpectUsageError(const CliRun& r, const std::string& needle = "") {
  EXPECT_EQ(r.status, 2) << r.out << r.err;
  EXPECT_EQ(Lines(r.err), 1) << r.err;
  EXPECT_EQ(r.err.rfind("obsverify: error: ", 0), 0u) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
  if (!needle.empty()) {
    EXPECT_NE(r.err.find(needle), std::string::npos) << r.err;
  }
}

std::vector<std::string> With(std::vector<std::string> base,
                              const std::vector<std::string>& extra) {
  base.insert(base.end(), extra.begin(), extra.end());
  return base;
}

const std::vector<std::string> kPoles = {"poles", "--kv", "1100"};
const std::vector<std::string> kSimulateIi = {"simulate", "--scheme", "ii",  "--kp", "1600", "--kv",
                                              "1100",     "--T",      "0.1", "--dt", "1e-3"};

// ---- Part 5: the command-line contract -------------------------------------------------------

TEST(CliContract, NoteIsNotPrintedBeforeAnError) {
  // --L is ignored by ii (a note), --dt 0 is refused: the error alone.
  ExpectUsageError(RunCli({"simulate", "--scheme", "ii", "--L", "5", "--dt", "0", "--kp", "1600",
                           "--kv", "1100"}),
                   "--dt = 0");
}

TEST(CliContract, NoteFollowsASuccessfulRun) {
  const CliRun r = RunCli(With(kSimulateIi, {"--L", "5", "--json"}));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.err, "obsverify: note: --L is used by the STA schemes only\n");
  EXPECT_TRUE(nlohmann::json::parse(r.out).is_object());
}

TEST(CliContract, EmptyValueIsRefused) {
  ExpectUsageError(RunCli(With(kPoles, {"--kp", ""})), "--kp");
  ExpectUsageError(
      RunCli({"converge", "--scheme", "ii", "--kp", "1600", "--kv", "1100", "--threads", ""}),
      "--threads");
  ExpectUsageError(RunCli(With(kSimulateIi, {"--xh2-0", ""})), "--xh2-0");
}

TEST(CliContract, OneStrictNumberSyntax) {
  for (const char* bad : {"0x10", " 16", "16 ", "inf", "-inf", "nan", "1e400", "+-16", "16,", "1_6",
                          "--16", "16abc", "."}) {
    SCOPED_TRACE(bad);
    ExpectUsageError(RunCli(With(kPoles, {"--kp", bad})), "--kp");
  }
  for (const char* good : {"16", "+16", "1.6e1", "160e-1", "16.", "16.0"}) {
    SCOPED_TRACE(good);
    const CliRun r = RunCli(With(kPoles, {"--kp", good, "--json"}));
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(nlohmann::json::parse(r.out)["kp"].get<double>(), 16.0);
  }
}

TEST(CliContract, IntegersAreDigitsOnly) {
  const std::vector<std::string> study = {"converge", "--scheme", "ii",  "--kp", "1600",
                                          "--kv",     "1100",     "--T", "0.1"};
  for (const char* bad : {"1e3", "1.0", "0x2", " 1", "2.5", "inf", "99999999999999999999"}) {
    SCOPED_TRACE(bad);
    ExpectUsageError(RunCli(With(study, {"--threads", bad})), "--threads");
  }
  ExpectUsageError(RunCli({"rig-synth", "--experiment", "tracking", "--out", TempPath("seed.csv"),
                           "--seed", "-1"}),
                   "--seed");
}

TEST(CliContract, MissingValueDoesNotSwallowTheNextFlag) {
  ExpectUsageError(RunCli(With(kSimulateIi, {"--thh-0", "--json"})), "missing value");
  ExpectUsageError(RunCli({"converge", "--scheme", "ii", "--kp", "1600", "--kv", "1100",
                           "--reference", "--json"}),
                   "missing value");
  ExpectUsageError(RunCli(With(kPoles, {"--kp", "--json"})), "missing value");
  // A negative number is a value, not a flag.
  const CliRun r = RunCli(With(kSimulateIi, {"--xh2-0", "-0.5", "--json"}));
  EXPECT_EQ(r.status, 0) << r.err;
}

TEST(CliContract, UnknownReferenceSolverIsRefused) {
  ExpectUsageError(RunCli({"converge", "--scheme", "ii", "--kp", "1600", "--kv", "1100", "--T",
                           "0.1", "--dts", "1e-3,5e-4", "--reference-solver", "bogus"}),
                   "cvode-bdf");
}

// ---- Part 4: garbage reported as a result -----------------------------------------------------

TEST(CliResults, ConvergeRefusesAnIncreasingLadder) {
  ExpectUsageError(RunCli({"converge", "--scheme", "ii", "--kp", "1600", "--kv", "1100", "--T",
                           "0.1", "--dts", "1e-3,2e-3,4e-3"}),
                   "decrease strictly");
}

TEST(CliResults, PolesRefusesGainsBeyondTheDoubleRange) {
  ExpectUsageError(RunCli({"poles", "--kp", "1e308", "--kv", "1100"}), "--kp");
  ExpectUsageError(RunCli({"poles", "--kp", "1600", "--kv", "1e-300"}), "--kv");
  const CliRun r = RunCli({"poles", "--kp", "1600", "--kv", "1100", "--json"});
  ASSERT_EQ(r.status, 0) << r.err;
}

TEST(CliResults, HorizonBeyondTheStepCapIsRefused) {
  // 1e23 steps: no long holds the count (GridSteps converted it unchecked).
  EXPECT_EQ(GridSteps(1e20, 1e-3), -1);
  EXPECT_EQ(GridSteps(60, 1e-3), 60000);
  SimulationOptions o;
  o.T = 1e20;
  o.dt = 1e-3;
  std::string error;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("more than 2e9 steps"), std::string::npos) << error;
  ExpectUsageError(RunCli({"simulate", "--scheme", "ii", "--kp", "1600", "--kv", "1100", "--dt",
                           "1e-3", "--T", "1e20"}),
                   "more than 2e9 steps");
}

// The step limit counts attempts; the statistics count accepted steps: the message gives both.
TEST(CliResults, StepLimitMessageAgreesWithTheStatistics) {
  const CliRun r = RunCli({"simulate", "--scheme", "sta-sign", "--L", "15", "--kp", "1600", "--kv",
                           "1100", "--solver", "dopri5", "--max-steps", "3000", "--json"});
  ASSERT_EQ(r.status, 1) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["status"], "failed");
  const long steps = j["steps"].get<long>(), rejected = j["rejected_steps"].get<long>();
  EXPECT_EQ(steps + rejected, 3000);
  const std::string m = j["message"].get<std::string>();
  EXPECT_NE(m.find("step limit of 3000 step attempts (" + std::to_string(steps) + " accepted, " +
                   std::to_string(rejected) + " rejected)"),
            std::string::npos)
      << m;
}

TEST(CliResults, FailedReplayRunHasNullMetrics) {
  const CliRun r =
      RunCli({"replay", std::string(OBSVERIFY_SOURCE_DIR) + "/data/rig/tracking_sta_sign.csv",
              "--observers", "sta-sign", "--solvers", "dopri5,euler", "--json"});
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  for (const auto& run : j["runs"]) {
    if (run["observer"] == "model") continue;  // the rig model runs always
    SCOPED_TRACE(run["solver"].get<std::string>());
    ASSERT_EQ(run["observer"], "sta-sign");
    if (run["solver"] == "dopri5") {
      ASSERT_EQ(run["status"], "failed");
      EXPECT_TRUE(run["velocity_rms_error"].is_null());
      EXPECT_TRUE(run["velocity_max_error"].is_null());
    } else {
      ASSERT_EQ(run["status"], "ok");
      EXPECT_GT(run["velocity_rms_error"].get<double>(), 0);
    }
  }
}

TEST(CliResults, RigSynthRefusesAPlantItsStepCannotResolve) {
  const std::string out = TempPath("stiff.csv");
  ExpectUsageError(
      RunCli({"rig-synth", "--experiment", "tracking", "--T", "1", "--b", "246388", "--out", out}),
      "--substeps");
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST(CliResults, RigSynthCapsTheIdentificationLength) {
  const std::string out = TempPath("long.csv");
  ExpectUsageError(RunCli({"rig-synth", "--experiment", "identification", "--levels", "3", "--hold",
                           "107231", "--out", out}),
                   "samples");
  EXPECT_FALSE(std::filesystem::exists(out));
}

std::string WriteLog(const std::string& name, const std::string& meta, double period, int rows) {
  const std::string path = TempPath(name);
  std::ofstream f(path);
  f << meta << "t,counts,duty\n";
  f.precision(17);
  for (int k = 0; k < rows; ++k) f << k * period << ',' << k << ",0.1\n";
  return path;
}

TEST(CliResults, RigLogSamplePeriodAndLatencyAreBounded) {
  const std::string tiny =
      WriteLog("tiny.csv", "# sample_period: 5e-324\n# counts_per_rev: 8384\n", 5e-324, 30);
  ExpectUsageError(RunCli({"replay", tiny, "--json"}), "sample_period");
  const std::string late = WriteLog(
      "late.csv", "# sample_period: 0.002\n# counts_per_rev: 8384\n# latency: 1e300\n", 0.002, 30);
  ExpectUsageError(RunCli({"replay", late, "--json"}), "latency");
  std::filesystem::remove(tiny);
  std::filesystem::remove(late);
}

// A diverged exact run has no metrics: no ensemble, no class, exit 1 with the reason.
TEST(CliResults, RoundoffWithADivergedBaseIsFailed) {
  const std::vector<std::string> args = {
      "roundoff", "--scheme",       "ii",    "--kp",         "1600", "--kv",
      "1100",     "--dt",           "0.002", "--k1",         "1e6",  "--T",
      "1",        "--realisations", "plain", "--magnitudes", "ulp"};
  const CliRun text = RunCli(args);
  EXPECT_EQ(text.status, 1) << text.err;
  EXPECT_EQ(text.out.find("nan"), std::string::npos) << text.out;
  EXPECT_EQ(text.out.find("sensitive"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("failed: the unperturbed run diverged"), std::string::npos) << text.out;
  const CliRun json = RunCli(With(args, {"--json"}));
  EXPECT_EQ(json.status, 1) << json.err;
  const auto j = nlohmann::json::parse(json.out);
  EXPECT_EQ(j["status"], "failed");
  EXPECT_EQ(j["base_status"], "diverged");
  EXPECT_FALSE(j.contains("sensitive"));
}

// A reference that diverges (Euler at h = 2 ms with an I&I gain k1 = 1e6, cheap where a CVODE
// step limit takes a minute) leaves nothing to compare with: no point is reported as an ok row
// with NaN errors; the result says the reference failed.
TEST(CliResults, WorkPrecisionWithAFailedReferenceIsFailed) {
  WorkPrecisionOptions o;
  o.config.scheme = Scheme::kIi;
  o.config.k1 = 1e6;
  o.config.layer_h = 2e-3;
  o.T = 0.2;
  o.solvers = {"euler"};
  o.dts = {1e-3};
  o.rtols.clear();
  o.repeats = 1;
  o.reference_solver = "euler";
  std::string error;
  ASSERT_TRUE(o.IsValid(&error)) << error;
  const WorkPrecisionResult r = RunWorkPrecision(o);
  EXPECT_NE(r.reference_status, SimulationStatus::kOk);
  EXPECT_FALSE(r.reference_message.empty());
  for (const WorkPrecisionPoint& p : r.points)
    EXPECT_FALSE(p.status == SimulationStatus::kOk && std::isnan(p.ise_error)) << p.solver;
  EXPECT_TRUE(r.points.empty());
}

}  // namespace
}  // namespace obsverify
