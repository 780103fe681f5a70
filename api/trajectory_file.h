// simulate --trajectory FILE.csv (docs/cli.md §7): a run's samples streamed to CSV, one row
// per sample as the solver produces it (never all held in memory), through the atomic writer
// (io/atomic_file.h): a temporary file in FILE's directory that is renamed over FILE only
// when the run and every write succeeded. A half-written file is never left behind, a replaced
// FILE keeps its mode, and the tool never removes a file it did not write. The size of a
// recording is bounded (TrajectoryLimit), for the file and for Python's arrays alike.
#pragma once

#include <fmt/format.h>

#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>

#include "io/atomic_file.h"
#include "models/loop_config.h"
#include "solvers/integrators/trajectory.h"
#include "solvers/loop/simulate.h"
#include "solvers/systems/model_registry.h"

namespace obsverify::api {

// A write, flush or rename that failed: exit 1 with this message (docs/cli.md §2).
class TrajectoryIoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The largest recording a front end accepts: `bytes` in total at `bytes_per_row`; `what` names
// the recording in the error ("--trajectory", "trajectory=True") and `raise` how to allow more.
struct TrajectoryLimit {
  double bytes = 0;
  double bytes_per_row = 0;
  std::string what, raise;
};

// The default limits: 2 GiB of CSV for --trajectory, 2 GiB of arrays for Python.
inline constexpr double kDefaultTrajectoryBytes = 2147483648.0;
// A CSV row: every number in at most 24 characters ("-1.2345678901234567e-300") and a separator.
inline constexpr double kCsvBytesPerColumn = 25;
inline constexpr int kTrajectoryCsvColumns = 10;
// Python's arrays: t, x1, x2, xh, u, e1, eo as doubles.
inline constexpr double kArrayBytesPerRow = 7 * 8;

// --trajectory's limit (`max_bytes` of CSV, --max-trajectory-bytes) and Python's (2 GiB of
// arrays; thinning with `every` is the way to fewer rows).
TrajectoryLimit CsvTrajectoryLimit(double max_bytes);
TrajectoryLimit ArrayTrajectoryLimit();

// The most rows a recording of this run can hold, counting the sample at t = 0: one per grid
// point, or per `every` seconds when that is fewer. Infinity for a solver that picks its own
// steps without `every`: unknown until it runs.
double TrajectoryRows(const SimulationOptions& options, double every);
// Throws UsageError, before the run, when TrajectoryRows() rows exceed the limit.
void CheckTrajectorySize(const SimulationOptions& options, double every,
                         const TrajectoryLimit& limit);
// Throws UsageError during the run once `rows` rows exceed the limit.
void CheckTrajectoryRows(std::size_t rows, const TrajectoryLimit& limit);
// The one-line refusal: the recording, the estimate (or "more than" the limit), the limit and
// how to raise it.
std::string TrajectoryLimitMessage(const TrajectoryLimit& limit, double estimate_bytes);

class TrajectoryFile {
 public:
  // Bad input (UsageError, exit 2) before anything runs: an empty path, a path that is a
  // directory or a symbolic link (neither is replaced), or a directory that does not exist.
  static void CheckPath(const std::string& path);

  // Creates the temporary file and writes the header; throws TrajectoryIoError. At most
  // `max_bytes` are written: one more row throws UsageError.
  TrajectoryFile(std::string path, Scheme scheme, double max_bytes = kDefaultTrajectoryBytes);
  // The same for a run of any registered model: the columns are t, its states and its outputs
  // by their names (Model::states, Model::outputs).
  TrajectoryFile(std::string path, const Model& model, double max_bytes = kDefaultTrajectoryBytes);
  TrajectoryFile(const TrajectoryFile&) = delete;
  TrajectoryFile& operator=(const TrajectoryFile&) = delete;
  // Removes the temporary file unless Commit() renamed it.
  ~TrajectoryFile();

  // One row: t, x1, x2, the observer states, u, u_raw, e1, [eo,] v. Throws TrajectoryIoError
  // at the first failed write, which ends the run.
  void Write(const TrajectorySample& s);
  // One row of a model's run: t, the states, the outputs.
  void Write(const ModelSample& s);
  // Flushes, closes and renames the temporary file over the path; throws TrajectoryIoError.
  void Commit();

 private:
  std::string path_;
  std::unique_ptr<AtomicFile> file_;
  double max_bytes_;
  bool has_eo_ = false;

  void Open(const std::string& header);
  void WriteRow(const fmt::memory_buffer& row);
};

}  // namespace obsverify::api
