// simulate --trajectory FILE.csv (docs/cli.md §6.5): a run's samples streamed to CSV, one row
// per sample as the solver produces it (nothing is buffered), through a temporary file in
// FILE's directory that is renamed over FILE only when the run and every write succeeded. A
// half-written file is never left behind, and the tool never removes a file it did not write.
#pragma once

#include <cstdio>
#include <stdexcept>
#include <string>

#include "models/loop_config.h"
#include "solvers/trajectory.h"

namespace obsverify::cli {

// A write, flush or rename that failed: exit 1 with this message (docs/cli.md §6.2).
class TrajectoryIoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class TrajectoryFile {
 public:
  // Bad input (UsageError, exit 2) before anything runs: an empty path, a path that is a
  // directory or a symbolic link (neither is replaced), or a directory that does not exist.
  static void CheckPath(const std::string& path);

  // Creates the temporary file and writes the header; throws TrajectoryIoError.
  TrajectoryFile(std::string path, Scheme scheme);
  TrajectoryFile(const TrajectoryFile&) = delete;
  TrajectoryFile& operator=(const TrajectoryFile&) = delete;
  // Removes the temporary file unless Commit() renamed it.
  ~TrajectoryFile();

  // One row: t, x1, x2, the observer states, u, u_raw, e1, [eo,] v. A failed write is
  // remembered and reported by Commit().
  void Write(const TrajectorySample& s);
  // Flushes, closes and renames the temporary file over the path; throws TrajectoryIoError.
  void Commit();

 private:
  void Fail();  // remembers the first failure and its reason

  std::string path_, temp_, error_;
  std::FILE* file_ = nullptr;
  bool has_eo_;
  bool failed_ = false;
  bool committed_ = false;
};

}  // namespace obsverify::cli
