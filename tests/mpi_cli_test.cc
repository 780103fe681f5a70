// build/obsverify under mpirun (docs/mpi.md): the distributed commands give the threaded run's
// output byte for byte whatever the rank count, only rank 0 writes, and a failed or silent
// rank is reported by rank number instead of hanging. Built only where MPI was found.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include "tests/cli_run.h"

namespace obsverify {
namespace {

using test_support::CliRun;
using test_support::RunCli;
using test_support::Slurp;
using test_support::TempPath;

// mpirun -n ranks obsverify args, with `env` set in mpirun's environment (which the ranks of
// one machine inherit). CI runs as root: OpenMPI refuses that without --allow-run-as-root.
CliRun RunMpi(int ranks, const std::vector<std::string>& args,
              const std::vector<std::pair<std::string, std::string>>& env = {},
              const std::string& tag = "mpi") {
  std::vector<std::string> argv{OBSVERIFY_MPIEXEC,     "--oversubscribe",
                                "--allow-run-as-root", "-n",
                                std::to_string(ranks), OBSVERIFY_BINARY};
  argv.insert(argv.end(), args.begin(), args.end());
  return test_support::RunProgram(std::move(argv), tag, 0, env);
}

// The lines obsverify itself wrote to stderr (mpirun may add its own notices).
std::vector<std::string> ObsverifyLines(const std::string& err) {
  std::vector<std::string> lines;
  std::istringstream in(err);
  for (std::string line; std::getline(in, line);)
    if (line.starts_with("obsverify:")) lines.push_back(line);
  return lines;
}

// A small study with every kind of job: exact runs, their round-off ensembles, rig runs over
// seeds, and derived rows over them; short horizons keep it at about a second.
std::string SmallStudy() {
  const std::string path = TempPath("small.toml");
  std::ofstream(path) << R"([study]
id = "small"
title = "distributed"

[defaults]
kp = 1600
kv = 1100
dt = 1e-3
L = 20
T = 2

[[run]]
id = "bl"
scheme = "sta-bl"
published = { ise = "0.0005" }

[[run]]
id = "sign"
scheme = "sta-sign"

[[run]]
id = "ii"
scheme = "ii"

[[rig_run]]
id = "rig"
scheme = "ii"
kp = 400
kv = 40
seeds = [1, 2, 3]

[[derived]]
id = "ratio"
expr = "[small/bl.ise] / [small/ii.ise]"
)";
  return path;
}

TEST(MpiCli, StudyIsByteIdenticalForEveryRankCount) {
  const std::string study = SmallStudy();
  const CliRun threaded = RunCli({"study", study, "--json"});
  ASSERT_EQ(threaded.status, 0) << threaded.err;
  ASSERT_GT(threaded.out.size(), 1000u);
  for (int n : {1, 2, 3}) {
    const CliRun r = RunMpi(n, {"study", study, "--json"});
    EXPECT_EQ(r.status, 0) << n << ": " << r.err;
    EXPECT_TRUE(r.out == threaded.out) << n << " ranks: the output differs";
    EXPECT_TRUE(ObsverifyLines(r.err).empty()) << r.err;
  }
  // The readable table too (rank 0 prints it once).
  const CliRun table = RunCli({"study", study, "--threads", "1"});
  EXPECT_EQ(RunMpi(3, {"study", study, "--threads", "1"}).out, table.out);
  std::filesystem::remove(study);
}

TEST(MpiCli, RoundoffIsByteIdenticalForEveryRankCount) {
  const std::vector<std::string> args{"roundoff", "--scheme", "sta-sign", "--kp",  "1600",
                                      "--kv",     "1100",     "--L",      "20",    "--dt",
                                      "1e-3",     "--T",      "3",        "--json"};
  const CliRun threaded = RunCli(args);
  ASSERT_EQ(threaded.status, 0) << threaded.err;
  for (int n : {2, 3}) {
    const CliRun r = RunMpi(n, args);
    EXPECT_EQ(r.status, 0) << r.err;
    EXPECT_TRUE(r.out == threaded.out) << n << " ranks: the output differs";
  }
}

// A 2 x 2 map with every kind of map job: exact runs and members on both sides of a ratio, over
// short horizons.
std::string SmallMap() {
  const std::string path = TempPath("small_map.toml");
  std::ofstream(path) << R"([study]
id = "small_map"
title = "a distributed map"

[defaults]
L = 20
dt = 1e-3
T = 1
scheme = "sta-sign"

[[map]]
id = "m"
x = { key = "kp", values = [400, 1600] }
y = { key = "kv", values = [100, 1100] }
metric = "isc"
over = { scheme = "sta-bl" }
points = "both"
ensemble = { realisations = ["plain", "fused"], targets = ["eo"], magnitudes = [0] }
)";
  return path;
}

TEST(MpiCli, MapIsByteIdenticalForEveryRankCount) {
  const std::string map = SmallMap();
  const std::string csv_threaded = TempPath("map_threaded.csv"), csv_mpi = TempPath("map_mpi.csv");
  const CliRun threaded = RunCli({"map", map, "--json", "--csv", csv_threaded});
  ASSERT_EQ(threaded.status, 0) << threaded.err;
  ASSERT_GT(threaded.out.size(), 1000u);
  const std::string csv = Slurp(csv_threaded);
  ASSERT_FALSE(csv.empty());
  for (int n : {2, 3}) {
    std::filesystem::remove(csv_mpi);
    const CliRun r = RunMpi(n, {"map", map, "--json", "--csv", csv_mpi});
    EXPECT_EQ(r.status, 0) << n << ": " << r.err;
    EXPECT_TRUE(r.out == threaded.out) << n << " ranks: the output differs";
    EXPECT_TRUE(Slurp(csv_mpi) == csv) << n << " ranks: the CSV differs";
    EXPECT_TRUE(ObsverifyLines(r.err).empty()) << r.err;
  }
  // The jobs did go over the ranks (run on rank 0 alone, the map would not hear of rank 1).
  const CliRun failed =
      RunMpi(3, {"map", map, "--json"}, {{"OBSVERIFY_MPI_TEST_FAIL_RANK", "1"}}, "map_fail");
  EXPECT_EQ(failed.status, 1);
  EXPECT_EQ(failed.out, "");
  const auto lines = ObsverifyLines(failed.err);
  ASSERT_EQ(lines.size(), 1u) << failed.err;
  EXPECT_EQ(lines[0],
            "obsverify: error: rank 1: failed on purpose (test hook OBSVERIFY_MPI_TEST_FAIL_RANK)");
  std::filesystem::remove(csv_threaded);
  std::filesystem::remove(csv_mpi);
  std::filesystem::remove(map);
}

TEST(MpiCli, AnotherCommandRunsOnRankZeroAlone) {
  const std::vector<std::string> args{"simulate", "--scheme", "ii",   "--kp", "1600", "--kv",
                                      "1100",     "--dt",     "1e-3", "--T",  "1",    "--json"};
  const CliRun plain = RunCli(args);
  const CliRun r = RunMpi(3, args);
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.out, plain.out);
}

TEST(MpiCli, BadInputIsOneLineFromRankZero) {
  const CliRun r = RunMpi(3, {"study", "no_such_study.toml"});
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.out, "");
  const auto lines = ObsverifyLines(r.err);
  ASSERT_EQ(lines.size(), 1u) << r.err;
  EXPECT_TRUE(lines[0].starts_with("obsverify: error: ")) << lines[0];
  // The command line's number syntax: no words, no hex, no spaces, no inf.
  for (const std::string bad : {"soon", "0x10", " 5", "5 ", "inf", "1e3s"}) {
    const CliRun t = RunMpi(2, {"study", "x.toml"}, {{"OBSVERIFY_MPI_TIMEOUT", bad}});
    EXPECT_EQ(t.status, 2) << bad;
    ASSERT_EQ(ObsverifyLines(t.err).size(), 1u) << t.err;
    EXPECT_EQ(ObsverifyLines(t.err)[0], "obsverify: error: OBSVERIFY_MPI_TIMEOUT = '" + bad +
                                            "': must be a number of seconds > 0");
  }
}

TEST(MpiCli, AFailedRankIsNamedByRankZero) {
  const std::string study = SmallStudy();
  const CliRun r =
      RunMpi(3, {"study", study, "--json"}, {{"OBSVERIFY_MPI_TEST_FAIL_RANK", "1"}}, "fail");
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(r.out, "");
  const auto lines = ObsverifyLines(r.err);
  ASSERT_EQ(lines.size(), 1u) << r.err;
  EXPECT_EQ(lines[0],
            "obsverify: error: rank 1: failed on purpose (test hook OBSVERIFY_MPI_TEST_FAIL_RANK)");
  std::filesystem::remove(study);
}

TEST(MpiCli, ASilentRankIsReportedAfterTheTimeout) {
  const std::string study = SmallStudy();
  const auto start = std::chrono::steady_clock::now();
  const CliRun r =
      RunMpi(3, {"study", study, "--json"},
             {{"OBSVERIFY_MPI_TEST_HANG_RANK", "2"}, {"OBSVERIFY_MPI_TIMEOUT", "2"}}, "hang");
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_NE(r.status, 0);
  EXPECT_EQ(r.out, "");
  const auto lines = ObsverifyLines(r.err);
  ASSERT_EQ(lines.size(), 1u) << r.err;
  EXPECT_EQ(lines[0],
            "obsverify: error: rank 2: sent no results within 2 s (OBSVERIFY_MPI_TIMEOUT); "
            "stopping every rank");
  EXPECT_LT(seconds, 120);  // reported, not hung on
  std::filesystem::remove(study);
}

TEST(MpiCli, ASilentRankZeroIsReportedOnce) {
  const std::string study = SmallStudy();
  const CliRun r =
      RunMpi(3, {"study", study, "--json"},
             {{"OBSVERIFY_MPI_TEST_HANG_RANK", "0"}, {"OBSVERIFY_MPI_TIMEOUT", "2"}}, "hang0");
  EXPECT_NE(r.status, 0);
  EXPECT_EQ(r.out, "");
  const auto lines = ObsverifyLines(r.err);
  ASSERT_EQ(lines.size(), 1u) << r.err;
  EXPECT_EQ(lines[0],
            "obsverify: error: rank 1: no answer from rank 0 within 4 s (OBSVERIFY_MPI_TIMEOUT); "
            "stopping every rank");
  std::filesystem::remove(study);
}

TEST(MpiCli, WithoutALauncherMpiIsNotStarted) {
  // The test hooks act only on a rank; started directly, the program is its threaded self.
  const std::string study = SmallStudy();
  ::setenv("OBSVERIFY_MPI_TEST_FAIL_RANK", "0", 1);
  const CliRun r = RunCli({"study", study, "--json"});
  ::unsetenv("OBSVERIFY_MPI_TEST_FAIL_RANK");
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.err, "");
  EXPECT_EQ(r.out, RunCli({"study", study, "--json"}).out);
  std::filesystem::remove(study);
}

}  // namespace
}  // namespace obsverify
