// Runs build/obsverify from a test with a shell argument string and captures exit status,
// stdout and stderr (stdin is /dev/null). File names derive from the running test, so tests
// run in parallel by ctest never share them.
#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

namespace obsverify::test_support {

struct CliRun {
  int status = -1;
  std::string out, err;
};

inline std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// A file name unique to the running test.
inline std::string TempPath(const std::string& suffix) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string name = std::string(info->test_suite_name()) + "_" + info->name();
  for (char& ch : name)
    if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
  return ::testing::TempDir() + "obsverify_" + name + "_" + suffix;
}

inline CliRun RunCli(const std::string& args, const std::string& tag = "cli") {
  const std::string base = TempPath(tag);
  const std::string cmd = std::string(OBSVERIFY_BINARY) + " " + args + " >" + base + ".out 2>" +
                          base + ".err </dev/null";
  const int raw = std::system(cmd.c_str());
  CliRun r;
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  r.out = Slurp(base + ".out");
  r.err = Slurp(base + ".err");
  return r;
}

inline long Lines(const std::string& s) { return std::count(s.begin(), s.end(), '\n'); }

}  // namespace obsverify::test_support
