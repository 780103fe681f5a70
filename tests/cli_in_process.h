// Runs obsverify's command line inside the test process (cli/cli_main.h MainInProcess) and
// captures its exit status, stdout and stderr as RunCli does for the binary: fds 0, 1 and 2 are
// pointed at /dev/null and two temporary files for the call, then restored. The descriptors
// are the process's, so calls are serialised, and nothing else in the test may write to stdout
// or stderr meanwhile. A test using it compiles cli/cli_main.cc and cli/mpi_session.cc in
// (tests/CMakeLists.txt), without MPI.
#pragma once

#include <fcntl.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <mutex>
#include <string>
#include <vector>

#include "cli/cli_main.h"
#include "tests/cli_run.h"

namespace obsverify::test_support {

namespace in_process_detail {

// Points `fd` at `path` until it goes, then back at what it was.
class Redirect {
 public:
  Redirect(int fd, const std::string& path, int flags) : fd_(fd), saved_(::dup(fd)) {
    const int to = ::open(path.c_str(), flags, 0644);
    ok_ = saved_ >= 0 && to >= 0 && ::dup2(to, fd) == fd;
    if (to >= 0) ::close(to);
  }
  ~Redirect() {
    if (saved_ < 0) return;
    ::dup2(saved_, fd_);
    ::close(saved_);
  }
  Redirect(const Redirect&) = delete;
  Redirect& operator=(const Redirect&) = delete;
  bool ok() const { return ok_; }

 private:
  int fd_, saved_;
  bool ok_ = false;
};

// Everything buffered reaches the descriptor it was written for before that one changes.
inline void FlushAll() {
  std::cout.flush();
  std::cerr.flush();
  std::fflush(stdout);
  std::fflush(stderr);
}

}  // namespace in_process_detail

// The command line `args` (without the program name) through cli::MainInProcess.
inline CliRun RunCliInProcess(const std::vector<std::string>& args,
                              const std::string& tag = "inproc") {
  static std::mutex descriptors;
  const std::lock_guard<std::mutex> lock(descriptors);
  const std::string out = TempPath(tag + ".out"), err = TempPath(tag + ".err");
  std::vector<std::string> storage{OBSVERIFY_BINARY};
  storage.insert(storage.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : storage) argv.push_back(a.data());
  argv.push_back(nullptr);
  CliRun r;
  in_process_detail::FlushAll();
  {
    using in_process_detail::Redirect;
    const Redirect in(0, "/dev/null", O_RDONLY);
    const Redirect o(1, out, O_WRONLY | O_CREAT | O_TRUNC);
    const Redirect e(2, err, O_WRONLY | O_CREAT | O_TRUNC);
    if (in.ok() && o.ok() && e.ok())
      r.status = cli::MainInProcess(static_cast<int>(argv.size()) - 1, argv.data());
    in_process_detail::FlushAll();
  }
  r.out = Slurp(out);
  r.err = Slurp(err);
  std::filesystem::remove(out);
  std::filesystem::remove(err);
  return r;
}

}  // namespace obsverify::test_support
