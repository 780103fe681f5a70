// `obsverify models` and --model NAME on simulate, converge and workprecision (docs/cli.md,
// "models" and "--model"): what they print, and what they refuse.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "cli_run.h"

namespace obsverify {
namespace {

using test_support::CliRun;
using test_support::RunCli;
using test_support::Slurp;
using test_support::TempPath;

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

// The CSV cell of `column` in data row `row` (row 0 is the first sample).
double Cell(const std::vector<std::string>& lines, std::size_t row, int column) {
  std::istringstream in(lines.at(row + 1));
  std::string cell;
  for (int c = 0; c <= column; ++c) std::getline(in, cell, ',');
  return std::stod(cell);
}

TEST(ModelsCommand, ListsTheRelayWithItsParametersAndUnits) {
  const CliRun r = RunCli("models");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("relay: "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("schemes: sign, bl, implicit"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("states: x (kickable)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("invariant: x = 0"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("--k "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("--d-amp"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("1/s"), std::string::npos) << r.out;
}

TEST(ModelsCommand, JsonHasEveryDeclaration) {
  const CliRun r = RunCli("models --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  const nlohmann::json* relay = nullptr;
  for (const nlohmann::json& m : j.at("models"))
    if (m.at("name") == "relay") relay = &m;
  ASSERT_NE(relay, nullptr);
  EXPECT_EQ(relay->at("schemes"), nlohmann::json({"sign", "bl", "implicit"}));
  EXPECT_EQ(relay->at("states")[0].at("name"), "x");
  EXPECT_EQ(relay->at("outputs"), nlohmann::json({"u", "d"}));
  EXPECT_EQ(relay->at("invariant").at("text"), "x = 0");
  EXPECT_TRUE(relay->at("capabilities").at("sliding"));
  EXPECT_FALSE(relay->at("capabilities").at("sampled"));
  std::vector<std::string> metrics;
  for (const nlohmann::json& m : relay->at("metrics")) metrics.push_back(m.at("name"));
  EXPECT_EQ(metrics, (std::vector<std::string>{"ise", "x_sup", "x_pp", "u_tv", "x_end", "zero_time",
                                               "zero_step"}));
  bool found_k = false;
  for (const nlohmann::json& p : relay->at("parameters")) {
    if (p.at("name") != "k") continue;
    found_k = true;
    EXPECT_EQ(p.at("default"), "1");
    EXPECT_EQ(p.at("unit"), "1/s");
    EXPECT_EQ(p.at("flag"), "--k");
    EXPECT_TRUE(p.at("positive"));
    EXPECT_TRUE(p.at("axis"));
  }
  EXPECT_TRUE(found_k);
}

// docs/parameters.md is exactly what `models --markdown` prints.
TEST(ModelsCommand, MarkdownIsWhatTheDocsHold) {
  const CliRun r = RunCli("models --markdown");
  ASSERT_EQ(r.status, 0) << r.err;
  ASSERT_NE(r.out.find("## Model `relay`"), std::string::npos) << r.out;
  const std::string docs = Slurp(std::string(OBSVERIFY_SOURCE_DIR) + "/docs/parameters.md");
  EXPECT_EQ(docs, r.out)
      << "docs/parameters.md is out of date: regenerate its tables with `obsverify models "
         "--markdown`";
  EXPECT_EQ(RunCli("models --json --markdown").status, 2);
}

// The brief's example: the implicit Euler lands on x = 0 at step ceil(1 / 0.03) = 34.
TEST(SimulateModel, RelayImplicitWritesItsTrajectory) {
  const std::string csv = TempPath("x.csv");
  const CliRun r = RunCli({"simulate", "--model", "relay", "--scheme", "implicit", "--k", "1",
                           "--x0", "1", "--dt", "0.03", "--T", "2", "--trajectory", csv});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("ends at the last grid point"), std::string::npos) << r.err;
  const std::vector<std::string> lines = Lines(Slurp(csv));
  ASSERT_GT(lines.size(), 40u);
  EXPECT_EQ(lines[0], "t,x,u,d");
  EXPECT_GT(Cell(lines, 33, 1), 0.0);
  for (std::size_t i = 34; i + 1 < lines.size(); ++i) EXPECT_EQ(Cell(lines, i, 1), 0.0) << i;
  EXPECT_DOUBLE_EQ(Cell(lines, 0, 2), -1.0);  // u = -k sign(x0)
  EXPECT_NE(r.out.find("zero_step"), std::string::npos);
}

TEST(SimulateModel, JsonHasParametersMetricsInvariantAndStats) {
  const CliRun r =
      RunCli("simulate --model relay --scheme implicit --k 2 --x0 -0.5 --dt 0.01 --T 1 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("model"), "relay");
  EXPECT_EQ(j.at("parameters").at("scheme"), "implicit");
  EXPECT_EQ(j.at("parameters").at("k"), 2.0);
  EXPECT_FALSE(j.at("parameters").contains("nu"));  // bl only
  EXPECT_EQ(j.at("metrics").at("zero_step"), std::ceil(0.5 / (2 * 0.01)));
  EXPECT_EQ(j.at("metrics").at("x_end"), 0.0);
  EXPECT_EQ(j.at("invariant"), "x = 0");
  EXPECT_TRUE(j.at("on_invariant"));
  EXPECT_EQ(j.at("steps"), 100);
}

TEST(SimulateModel, CvodeSlidesWithRoots) {
  const CliRun r = RunCli("simulate --model relay --solver cvode-bdf --d-amp 0.5 --T 5 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_GE(j.at("roots").get<long>(), 1);
  EXPECT_GE(j.at("sliding_intervals").get<long>(), 1);
  EXPECT_EQ(j.at("metrics").at("x_end"), 0.0);
  EXPECT_TRUE(j.at("metrics").at("zero_step").is_null());
}

struct Refusal {
  const char* args;
  const char* message;
};
// The test's name in ctest (otherwise gtest prints the object's bytes, pointers included).
void PrintTo(const Refusal& r, std::ostream* os) { *os << r.args; }

class SimulateModelRefuses : public ::testing::TestWithParam<Refusal> {};

TEST_P(SimulateModelRefuses, WithOneLine) {
  const CliRun r = RunCli(GetParam().args);
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_EQ(r.err, "obsverify: error: " + std::string(GetParam().message) + "\n");
}

INSTANTIATE_TEST_SUITE_P(
    Flags, SimulateModelRefuses,
    ::testing::Values(
        Refusal{"simulate --model relay --kp 3 --dt 0.01 --T 1",
                "--kp is not a parameter of model 'relay' (see `obsverify models`)"},
        Refusal{"simulate --scheme sta-sign --kp 1 --kv 1 --L 1 --k 2 --dt 0.01 --T 1",
                "--k is not a parameter of model 'pendulum' (see `obsverify models`)"},
        Refusal{"simulate --kp 1 --kv 1 --dt 0.01", "--scheme is required"},
        Refusal{"simulate --scheme ii --kv 1 --dt 0.01", "--kp is required"},
        Refusal{"simulate --model foo", "--model: unknown model 'foo' (pendulum, relay)"},
        Refusal{"simulate --model relay --k 0 --dt 0.01", "--k = 0: must be > 0"},
        Refusal{"simulate --model relay --scheme tanh --dt 0.01",
                "--scheme: unknown scheme 'tanh' (sign, bl, implicit)"},
        Refusal{"simulate --model relay --scheme bl --solver cvode-bdf",
                "--dt: the boundary layer needs the step for its width phi = nu h, also under "
                "solver cvode-bdf"},
        Refusal{"simulate --model relay --dt 0.01 --arith fused",
                "model 'relay' has no arithmetic realisations (needed by --arith)"},
        Refusal{"simulate --model relay --solver sampled --dt 0.01",
                "model 'relay' has no plant/controller split (needed by solver sampled)"}));

TEST(ConvergeModel, BoundaryLayerIsFirstOrderInXSup) {
  const CliRun r = RunCli(
      "converge --model relay --scheme bl --d-amp 0.5 --T 10 --from 3 --dts 4e-3,2e-3,1e-3,5e-4 "
      "--json");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("model"), "relay");
  ASSERT_EQ(j.at("rows").size(), 4u);
  EXPECT_NEAR(j.at("metrics").at("x_sup").at("order").get<double>(), 1.0, 0.02);
  EXPECT_TRUE(j.at("reference").at("available"));
  EXPECT_EQ(j.at("reference").at("solver"), "cvode-bdf");
  EXPECT_FALSE(j.at("rows")[3].at("reference_difference").at("ise").is_null());
}

TEST(ConvergeModel, RefusesAnotherModelsFlag) {
  const CliRun r = RunCli("converge --model relay --kp 2 --dts 1e-3,5e-4");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err,
            "obsverify: error: --kp is not a parameter of model 'relay' (see `obsverify "
            "models`)\n");
}

// One relay configuration over two solvers' ladders: euler on dts, cvode-bdf on rtols.
constexpr const char* kRelaySweep =
    "workprecision --model relay --scheme bl --d-amp 0.5 --T 4 --from 2 --solvers euler,cvode-bdf "
    "--dts 4e-3,2e-3,1e-3 --rtols 1e-6,1e-8 --repeats 1";

TEST(WorkPrecisionModel, RelaySweepHasOneRowPerSetup) {
  const CliRun r = RunCli(std::string(kRelaySweep) + " --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("model"), "relay");
  EXPECT_EQ(j.at("status"), "ok");
  EXPECT_EQ(j.at("parameters").at("scheme"), "bl");
  EXPECT_EQ(j.at("reference").at("setup"), "cvode-bdf at rtol = 1e-11, h = 0.001");
  const nlohmann::json& p = j.at("points");
  ASSERT_EQ(p.size(), 5u);
  const char* solvers[] = {"euler", "euler", "euler", "cvode-bdf", "cvode-bdf"};
  for (std::size_t i = 0; i < p.size(); ++i) {
    EXPECT_EQ(p[i].at("solver"), solvers[i]);
    EXPECT_EQ(p[i].at("status"), "ok");
    EXPECT_EQ(p[i].at("timed_runs"), 1);
    EXPECT_GT(p[i].at("rhs_evals").get<long>(), 0);
    EXPECT_EQ(p[i].at("error").size(), 7u);
  }
  EXPECT_EQ(p[0].at("dt"), 4e-3);
  EXPECT_TRUE(p[0].at("rtol").is_null());
  EXPECT_EQ(p[0].at("steps"), 1000);
  EXPECT_EQ(p[4].at("rtol"), 1e-8);
  // Under cvode-bdf the error is the solver's alone (the same right-hand side, phi = nu h).
  EXPECT_LT(p[4].at("error").at("ise").get<double>(), 1e-6);
}

TEST(WorkPrecisionModel, EulerErrorShrinksWithTheStepOnTheBoundaryLayer) {
  const CliRun r = RunCli(std::string(kRelaySweep) + " --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json p = nlohmann::json::parse(r.out).at("points");
  ASSERT_GE(p.size(), 3u);
  for (const char* metric : {"ise", "x_sup"}) {
    const double coarse = p[0].at("error").at(metric).get<double>();
    const double mid = p[1].at("error").at(metric).get<double>();
    const double fine = p[2].at("error").at(metric).get<double>();
    EXPECT_GT(coarse, 0) << metric;
    EXPECT_LT(mid, coarse) << metric;
    EXPECT_LT(fine, mid) << metric;
  }
}

TEST(WorkPrecisionModel, TextTableHasOneRowPerSetup) {
  const CliRun r = RunCli(kRelaySweep);
  ASSERT_EQ(r.status, 0) << r.err;
  const std::vector<std::string> lines = Lines(r.out);
  ASSERT_EQ(lines.size(), 9u) << r.out;
  EXPECT_EQ(lines[0], "work-precision, model relay, scheme bl, window [2, 4] s");
  EXPECT_EQ(lines[3].rfind("solver", 0), 0u);
  EXPECT_EQ(lines[4].rfind("euler", 0), 0u);
  EXPECT_EQ(lines[8].rfind("cvode-bdf", 0), 0u);
}

TEST(WorkPrecisionModel, FinestSetupAsTheReference) {
  const CliRun r = RunCli(
      "workprecision --model relay --scheme implicit --T 2 --solvers euler --dts 0.01,0.005 "
      "--repeats 1 --reference-solver none --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("reference").at("setup"), "the finest setup, euler at h = 0.005");
  ASSERT_EQ(j.at("points").size(), 2u);
  EXPECT_EQ(j.at("points")[1].at("error").at("ise"), 0.0);
  EXPECT_GT(j.at("points")[0].at("error").at("ise").get<double>(), 0.0);
}

TEST(WorkPrecisionModel, DefaultSolversLeaveOutThoseThatCannotRun) {
  const CliRun r =
      RunCli("workprecision --model relay --T 1 --dts 0.01 --rtols 1e-6 --repeats 1 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  for (const nlohmann::json& p : j.at("points")) EXPECT_EQ(p.at("status"), "ok") << p;
  EXPECT_NE(r.err.find("obsverify: note: solvers left out"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("sampled"), std::string::npos) << r.err;
}

INSTANTIATE_TEST_SUITE_P(
    WorkPrecision, SimulateModelRefuses,
    ::testing::Values(
        Refusal{"workprecision --model relay --solvers euler,rk5 --T 1",
                "--solvers: unknown solver 'rk5'"},
        Refusal{"workprecision --model relay --kp 3 --T 1",
                "--kp is not a parameter of model 'relay' (see `obsverify models`)"},
        Refusal{"workprecision --model relay --layer-h 1e-3 --T 1",
                "--layer-h is not a parameter of model 'relay' (see `obsverify models`)"},
        Refusal{"workprecision --k 2 --T 1",
                "--k is not a parameter of model 'pendulum' (see `obsverify models`)"},
        Refusal{"workprecision --reference-solver none --T 1",
                "--reference-solver: the pendulum's reference is cvode-bdf at rtol = 1e-11 (the "
                "option is another model's)"},
        Refusal{"workprecision --model relay --solvers sampled --T 1",
                "setup sampled at h = 0.001: model 'relay' has no plant/controller split "
                "(needed by solver sampled)"},
        Refusal{"workprecision --model relay --solvers euler --dts 0.3 --T 1",
                "setup euler at h = 0.3: --T = 1: must be a whole number of steps --dt = 0.3"},
        Refusal{"workprecision --model relay --repeats 0 --T 1",
                "--repeats = 0: must be in [1, 100]"},
        Refusal{"workprecision --model relay --k 0 --T 1", "--k = 0: must be > 0"}));

}  // namespace
}  // namespace obsverify
