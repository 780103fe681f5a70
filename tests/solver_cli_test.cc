// The solvers on the command line: option validation (exit 2, one line on stderr, nothing on
// stdout), solver statistics in the JSON, and a solver failure reported as a result (status
// "failed" with its time, exit 1) rather than as bad input.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "tests/cli_run.h"

namespace {

using obsverify::test_support::CliRun;
using obsverify::test_support::RunCli;

class BadSolverOptions : public ::testing::TestWithParam<const char*> {};

TEST_P(BadSolverOptions, ExitTwoWithOneLine) {
  const CliRun r = RunCli(std::string("simulate --scheme ii --kp 1600 --kv 1100 ") + GetParam());
  EXPECT_EQ(r.status, 2) << GetParam();
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_EQ(r.err.rfind("obsverify: error: ", 0), 0u) << r.err;
}

INSTANTIATE_TEST_SUITE_P(
    Contract, BadSolverOptions,
    ::testing::Values("--solver rk45", "--solver dopri5 --rtol 0", "--solver dopri5 --rtol -1e-6",
                      "--solver cvode-bdf --atol 0", "--solver cvode-adams --rtol nan",
                      "--solver rosenbrock4 --rtol x", "--solver rk4", "--solver odeint-euler",
                      "--solver sampled", "--solver sampled --dt 1e-3 --plant-solver magic",
                      "--solver sampled --dt 1e-3 --rtol 0", "--solver dopri5 --max-steps 0",
                      "--solver rk4 --dt 7e-3", "--solver cvode-bdf --dt -1"));

TEST(SolverCli, CvodeJsonCarriesTheStatistics) {
  const CliRun r = RunCli(
      "simulate --scheme sta-sign --kp 6400 --kv 160 --L 40 --xh2-0 2 --prior 0.01,0.01 "
      "--T 2 --solver cvode-bdf --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["status"], "ok");
  EXPECT_EQ(j["solver"], "cvode-bdf");
  for (const char* key : {"steps", "rhs_evals", "rejected_steps", "roots", "sliding_intervals",
                          "jac_evals", "rtol", "atol"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_GT(j["steps"].get<long>(), 0);
  EXPECT_GT(j["roots"].get<long>(), 0);
  EXPECT_EQ(j["sliding_intervals"].get<long>(), 1);
  EXPECT_GT(j["jac_evals"].get<long>(), 0);
}

TEST(SolverCli, SampledJsonNamesThePlantSolver) {
  const CliRun r = RunCli(
      "simulate --scheme ii --kp 1600 --kv 1100 --T 0.5 --dt 1e-3 --solver sampled "
      "--plant-solver dopri5 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["plant_solver"], "dopri5");
  EXPECT_EQ(j["steps"].get<long>(), 500);
}

TEST(SolverCli, SolverFailureIsAResultWithItsTime) {
  const CliRun r = RunCli(
      "simulate --scheme sta-sign --kp 6400 --kv 160 --L 40 --xh2-0 2 --prior 0.01,0.01 "
      "--T 5 --solver dopri5 --max-steps 5000 --json");
  EXPECT_EQ(r.status, 1) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["status"], "failed");
  EXPECT_NE(j["message"].get<std::string>().find("step limit"), std::string::npos);
  EXPECT_GT(j["t_end"].get<double>(), 0);
  EXPECT_LT(j["t_end"].get<double>(), 5);
  EXPECT_TRUE(j["ise"].is_null());
}

}  // namespace
