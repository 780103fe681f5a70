// The command-line contract (docs/cli.md): JSON keys, and bad input -> one line on stderr,
// nothing on stdout, exit status 2.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "tests/cli_run.h"

namespace {

using obsverify::test_support::CliRun;
using obsverify::test_support::Lines;
using obsverify::test_support::RunCli;

TEST(CliTest, SimulateJsonHasTheContractKeys) {
  const CliRun r =
      RunCli("simulate --scheme sta-bl --kp 1600 --kv 1100 --dt 1e-3 --L 15 --T 5 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* key : {"ise", "itae", "isc", "steps", "status"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["status"], "ok");
  EXPECT_EQ(j["steps"], 5000);
  EXPECT_GT(j["ise"].get<double>(), 0);
}

TEST(CliTest, SimulateTableByDefault) {
  const CliRun r = RunCli("simulate --scheme ii --kp 1600 --kv 1100 --dt 1e-3 --T 1");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("ISE"), std::string::npos);
  EXPECT_TRUE(r.err.empty());
}

TEST(CliTest, DivergedRunSaysSo) {
  const CliRun r =
      RunCli("simulate --scheme ii --kp 1600 --kv 1100 --dt 1e-3 --T 1 --k1 1e4 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["status"], "diverged");
  EXPECT_TRUE(j["ise"].is_null());
  EXPECT_GT(j["diverged_at"].get<double>(), 0);
}

TEST(CliTest, PolesAndGainsJson) {
  CliRun r = RunCli("poles --kp 1600 --kv 1100 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  for (const char* key : {"p1", "p2", "zeta", "spread", "ise_nom", "ise_dominant", "euler_h_max_p1",
                          "euler_h_max_p2", "euler_h_max_friction"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_NEAR(j["p1"].get<double>(), -1.4565, 0.0001);  // paper prints -1.455 (truncated)
  r = RunCli("gains --alpha1 100 --alpha2 1500 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  j = nlohmann::json::parse(r.out);
  for (const char* key : {"implied_L", "required_kp", "ratio", "excess"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_NEAR(j["excess"].get<double>(), 105, 0.5);
}

class BadInputTest : public ::testing::TestWithParam<const char*> {};

TEST_P(BadInputTest, OneLineOnStderrNothingOnStdoutExit2) {
  const CliRun r = RunCli(GetParam());
  EXPECT_EQ(r.status, 2) << GetParam();
  EXPECT_TRUE(r.out.empty()) << GetParam() << " printed: " << r.out;
  EXPECT_EQ(Lines(r.err), 1) << GetParam() << " said: " << r.err;
  EXPECT_EQ(r.err.rfind("obsverify: error: ", 0), 0u) << r.err;
}

INSTANTIATE_TEST_SUITE_P(
    Contract, BadInputTest,
    ::testing::Values(
        "", "frobnicate", "simulate --scheme ii --kp 1600 --kv 1100 --dt 1e-3 --bogus 1",
        "simulate --scheme pid --kp 1600 --kv 1100 --dt 1e-3",
        "simulate --scheme ii --kp abc --kv 1100 --dt 1e-3",
        "simulate --scheme ii --kp 1600 --kv 1100 --dt 1e-3x",
        "simulate --scheme ii --kp nan --kv 1100 --dt 1e-3",
        "simulate --scheme sta-sign --kp 1600 --kv 1100 --dt 1e-3 --L 15 --prior 1,2,3",
        "simulate --scheme sta-sign --kp 1600 --kv 1100 --dt 1e-3 --L 15 --prior 1",
        "simulate --scheme sta-sign --kp 1600 --kv 1100 --dt 1e-3 --L 15 --prior 1,x",
        "simulate --scheme ii --kp 1600 --kv 1100 --dt 1e-3 --thh-0 1,2,3",
        "simulate --scheme ii --kp 1600 --kv 1100 --dt 1e-3 --gamma 1",
        "simulate --scheme ii --kp 1600 --kv 1100 --dt 0",
        "simulate --scheme ii --kp 1600 --kv 1100 --dt -1e-3",
        "simulate --scheme ii --kp 1600 --kv 1100 --dt 7e-3",
        "simulate --scheme ii --kp 1600 --kv 1100", "simulate --scheme ii --kv 1100 --dt 1e-3",
        "simulate --kp 1600 --kv 1100 --dt 1e-3",
        "simulate --scheme sta-sign --kp 1600 --kv 1100 --dt 1e-3",
        "simulate --scheme sta-sign --kp 1600 --kv 1100 --dt 1e-3 --L -4",
        "simulate --scheme sta-bl --kp 1600 --kv 1100 --dt 1e-3 --L 15 --nu 0",
        "simulate --scheme ii --kp 1600 --kv 1100 --dt 1e-3 --T 0",
        "simulate --scheme ii --kp 1600 --kv 1100 --dt 1e-3 --from 70",
        "simulate --scheme ii --kp 1600 --kv 1100 --dt 1e-3 --solver magic", "poles --kp 1600",
        "poles --kp 1600 --kv 0", "poles --kp x --kv 1", "gains --alpha1 0 --alpha2 10",
        "gains --alpha1 10"));

}  // namespace

namespace {

// The libraries name the struct field; the command line says the flag the user typed.
struct Message {
  const char* args;
  const char* line;
};
// The test's name in ctest (otherwise gtest prints the object's bytes, pointers included).
void PrintTo(const Message& m, std::ostream* os) { *os << m.args; }

class FlagWordsTest : public ::testing::TestWithParam<Message> {};

TEST_P(FlagWordsTest, ErrorNamesTheFlag) {
  const CliRun r = RunCli(GetParam().args);
  EXPECT_EQ(r.status, 2);
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_EQ(r.err, std::string("obsverify: error: ") + GetParam().line + "\n");
}

INSTANTIATE_TEST_SUITE_P(
    Contract, FlagWordsTest,
    ::testing::Values(Message{"simulate --scheme ii --kp 1600 --kv 1100 --dt 1e-3 --T -1",
                              "--T = -1: must be > 0"},
                      Message{"simulate --scheme ii --kp 1600 --kv 1100 --dt 7e-3",
                              "--T = 60: must be a whole number of steps --dt = 0.007"},
                      Message{"simulate --scheme ii --kp 1600 --kv 1100 --dt 1e-3 --from 70",
                              "--from = 70: must be >= 0 and < --T = 60"},
                      Message{"simulate --scheme sta-sign --kp 1600 --kv 1100 --dt 1e-3 --L -4",
                              "--L = -4: must be > 0"},
                      Message{"converge --scheme ii --kp 1600 --kv 1100 --dts 1e-3,1e-3",
                              "--dts = 0.001: listed twice"},
                      Message{"rig-synth --experiment tracking --out never.csv --substeps 0",
                              "--substeps = 0: must be in [1, 10000]"},
                      // nan is refused by the number syntax itself (docs/cli.md §1).
                      Message{"rig-synth --experiment tracking --out never.csv --kv nan",
                              "--kv: 'nan' is not a finite number"}));

TEST(CliTest, WriteFailureIsAnIoErrorWithExit1) {
  const CliRun r = RunCli("rig-synth --experiment tracking --T 1 --out /nonexistent/dir/x.csv");
  EXPECT_EQ(r.status, 1);
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_EQ(Lines(r.err), 1) << r.err;
  EXPECT_EQ(r.err.rfind("obsverify: I/O error: cannot write /nonexistent/dir/x.csv", 0), 0u)
      << r.err;
}

}  // namespace
