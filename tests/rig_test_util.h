// Helpers of the rig tests: run the binary, write and read temporary files.
#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include "tests/cli_run.h"

namespace obsverify::testing_rig {

using test_support::CliRun;
using test_support::Lines;
using test_support::RunCli;
using test_support::Slurp;
using test_support::TempPath;

inline void WriteFile(const std::string& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  f << text;
}

}  // namespace obsverify::testing_rig
