// simulate --trajectory FILE [--every S] (docs/cli.md §7): the CSV it writes (header, rows
// decimated by --every, full precision), and its refusals of bad paths: exit 2 with one line,
// nothing on stdout, no file written, nothing replaced, and no temporary file left behind.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "tests/cli_run.h"

namespace obsverify {
namespace {

namespace fs = std::filesystem;
using test_support::RunCli;
using test_support::Slurp;
using test_support::TempPath;

const std::string kPanelB =
    "simulate --scheme sta-implicit --kp 6400 --kv 160 --L 40 --xh2-0 2 --prior 0.01,0.01 "
    "--dt 1e-3 --T 1";

fs::path FreshDir() {
  const fs::path dir = TempPath("dir");
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::vector<std::vector<double>> Rows(const std::string& csv, std::string* header) {
  std::istringstream in(csv);
  std::getline(in, *header);
  std::vector<std::vector<double>> rows;
  for (std::string line; std::getline(in, line);) {
    std::vector<double> row;
    std::istringstream cells(line);
    for (std::string cell; std::getline(cells, cell, ',');) row.push_back(std::stod(cell));
    rows.push_back(row);
  }
  return rows;
}

// Only the file asked for: no temporary sibling survives.
void ExpectOnly(const fs::path& dir, const std::vector<std::string>& names) {
  std::vector<std::string> found;
  for (const auto& e : fs::directory_iterator(dir)) found.push_back(e.path().filename().string());
  std::sort(found.begin(), found.end());
  std::vector<std::string> want = names;
  std::sort(want.begin(), want.end());
  EXPECT_EQ(found, want);
}

TEST(TrajectoryCli, WritesDecimatedRowsWithHeader) {
  const fs::path dir = FreshDir();
  const fs::path file = dir / "run.csv";
  const auto r = RunCli(kPanelB + " --trajectory " + file.string() + " --every 0.1 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  std::string header;
  const auto rows = Rows(Slurp(file), &header);
  EXPECT_EQ(header, "t,x1,x2,xh1,xh2,u,u_raw,e1,eo,v");
  // t = 0, 0.1, ..., 1 on the 1 ms grid: 11 rows of 10 cells.
  ASSERT_EQ(rows.size(), 11u);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    ASSERT_EQ(rows[i].size(), 10u);
    EXPECT_NEAR(rows[i][0], 0.1 * static_cast<double>(i), 1e-12);
    // The values round-trip (shortest exact representation), so eo = xh1 - x1 recomputes to
    // the bit from the printed columns, and v = xh2 for the STA.
    EXPECT_EQ(rows[i][8], rows[i][3] - rows[i][1]);
    EXPECT_EQ(rows[i][9], rows[i][4]);
  }
  EXPECT_EQ(rows[0][4], 2.0);  // xh2(0) = --xh2-0
  ExpectOnly(dir, {"run.csv"});
}

TEST(TrajectoryCli, EveryGridPointWithoutEvery) {
  const fs::path dir = FreshDir();
  const fs::path file = dir / "ii.csv";
  const auto r = RunCli(
      "simulate --scheme ii --kp 1600 --kv 1100 --dt 1e-3 --T 0.01 --trajectory " + file.string());
  ASSERT_EQ(r.status, 0) << r.err;
  std::string header;
  const auto rows = Rows(Slurp(file), &header);
  EXPECT_EQ(header, "t,x1,x2,x2I,thI1,thI2,u,u_raw,e1,v");  // the I&I has no eo
  EXPECT_EQ(rows.size(), 11u);                              // k = 0..10
}

TEST(TrajectoryCli, BadPathsAreRefusedAndNothingIsReplaced) {
  const fs::path dir = FreshDir();
  const fs::path target = dir / "target.csv";
  { std::ofstream(target) << "keep\n"; }
  fs::create_symlink(target, dir / "link.csv");
  fs::create_directory(dir / "sub");
  for (const std::string& path : {(dir / "missing" / "x.csv").string(), (dir / "sub").string(),
                                  (dir / "link.csv").string()}) {
    const auto r = RunCli(kPanelB + " --json --trajectory " + path);
    EXPECT_EQ(r.status, 2) << path;
    EXPECT_TRUE(r.out.empty()) << path;
    EXPECT_EQ(test_support::Lines(r.err), 1) << r.err;
    EXPECT_EQ(r.err.rfind("obsverify: error: --trajectory", 0), 0u) << r.err;
  }
  const auto bad_every =
      RunCli(kPanelB + " --trajectory " + (dir / "e.csv").string() + " --every -1");
  EXPECT_EQ(bad_every.status, 2);
  EXPECT_EQ(Slurp(target), "keep\n");  // the symlink's target is untouched
  EXPECT_TRUE(fs::is_symlink(dir / "link.csv"));
  ExpectOnly(dir, {"target.csv", "link.csv", "sub"});
}

}  // namespace
}  // namespace obsverify
