// Runs build/obsverify from a test and captures exit status, stdout and stderr (stdin is
// /dev/null). The binary is started directly (fork and exec, no shell), so arguments need no
// quoting. Temporary names derive from the running test and the process, so tests run in
// parallel by ctest, and the test runs of other build trees, never share them.
#pragma once

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace obsverify::test_support {

struct CliRun {
  int status = -1;  // the exit status; -1 when killed by a signal
  bool timed_out = false;
  std::string out, err;
};

inline std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// A file name unique to the running test (and to this test process).
inline std::string TempPath(const std::string& suffix) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string name = info == nullptr ? std::string("global")
                                     : std::string(info->test_suite_name()) + "_" + info->name();
  for (char& ch : name)
    if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
  return ::testing::TempDir() + "obsverify_" + name + "_" + std::to_string(::getpid()) + "_" +
         suffix;
}

// A fresh, empty folder unique to the running test.
inline std::filesystem::path TempDir(const std::string& suffix) {
  const std::filesystem::path dir = TempPath(suffix);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

// Runs the program argv[0] with argv (no shell), with `env` set in the child; the captured
// streams go through files named after `tag`. With timeout_seconds > 0 the child is killed by
// SIGALRM after that long (status -1, timed_out).
inline CliRun RunProgram(std::vector<std::string> argv_storage, const std::string& tag,
                         unsigned timeout_seconds = 0,
                         const std::vector<std::pair<std::string, std::string>>& env = {}) {
  const std::string out = TempPath(tag + ".out"), err = TempPath(tag + ".err");
  std::vector<char*> argv;
  for (std::string& a : argv_storage) argv.push_back(a.data());
  argv.push_back(nullptr);
  CliRun r;
  const pid_t pid = ::fork();
  if (pid == 0) {
    for (const auto& [k, v] : env) ::setenv(k.c_str(), v.c_str(), 1);
    const int in = ::open("/dev/null", O_RDONLY);
    const int o = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int e = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (in < 0 || o < 0 || e < 0) ::_exit(127);
    ::dup2(in, 0);
    ::dup2(o, 1);
    ::dup2(e, 2);
    if (timeout_seconds > 0) ::alarm(timeout_seconds);  // survives execv; default: terminate
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  int raw = 0;
  if (pid < 0 || ::waitpid(pid, &raw, 0) != pid) return r;
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  r.timed_out = WIFSIGNALED(raw) && WTERMSIG(raw) == SIGALRM;
  r.out = Slurp(out);
  r.err = Slurp(err);
  std::filesystem::remove(out);
  std::filesystem::remove(err);
  return r;
}

// Runs the binary with `args` (RunProgram).
inline CliRun RunCli(const std::vector<std::string>& args, const std::string& tag = "cli",
                     unsigned timeout_seconds = 0,
                     const std::vector<std::pair<std::string, std::string>>& env = {}) {
  std::vector<std::string> argv{OBSVERIFY_BINARY};
  argv.insert(argv.end(), args.begin(), args.end());
  return RunProgram(std::move(argv), tag, timeout_seconds, env);
}

// RunCli({"verify", "--json"}): a braced list prefers this overload to the string one.
inline CliRun RunCli(std::initializer_list<std::string> args, const std::string& tag = "cli") {
  return RunCli(std::vector<std::string>(args), tag);
}

// The same with a space-separated argument string ("simulate --scheme ii ..."); no quoting.
inline CliRun RunCli(const std::string& args, const std::string& tag = "cli") {
  std::vector<std::string> split;
  std::istringstream in(args);
  for (std::string word; in >> word;) split.push_back(word);
  return RunCli(split, tag);
}

inline long Lines(const std::string& s) { return std::count(s.begin(), s.end(), '\n'); }

// A data folder of one study and one claim under root: a report in milliseconds.
inline std::filesystem::path TinyData(const std::filesystem::path& root) {
  namespace fs = std::filesystem;
  const fs::path dir = root / "data";
  fs::create_directories(dir / "studies");
  fs::copy_file(fs::path(OBSVERIFY_SOURCE_DIR) / "data/studies/section3_poles.toml",
                dir / "studies/section3_poles.toml");
  std::ofstream(dir / "claims.toml") << "[[claim]]\nid = \"p1\"\nwhere = \"Section 3\"\n"
                                        "quantity = \"slow pole\"\npublished = \"-1.455\"\n"
                                        "ref = \"poles/p1\"\n";
  return dir;
}

}  // namespace obsverify::test_support
