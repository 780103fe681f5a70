#include "api/trajectory_file.h"

#include <fmt/format.h>
#include <sys/stat.h>

#include <cmath>
#include <filesystem>
#include <limits>

#include "api/errors.h"

namespace obsverify::api {
namespace fs = std::filesystem;
namespace {

fs::path Directory(const std::string& path) {
  const fs::path dir = fs::path(path).parent_path();
  return dir.empty() ? fs::path(".") : dir;
}

std::string Bytes(double b) {
  if (b >= 1073741824.0) return fmt::format("{:.3g} GiB", b / 1073741824.0);
  if (b >= 1048576.0) return fmt::format("{:.3g} MiB", b / 1048576.0);
  if (b >= 1024.0) return fmt::format("{:.3g} KiB", b / 1024.0);
  return fmt::format("{:.0f} bytes", b);
}

}  // namespace

double TrajectoryRows(const SimulationOptions& options, double every) {
  const double inf = std::numeric_limits<double>::infinity();
  const double thinned = every > 0 ? std::floor(options.T / every * (1 + 1e-12)) + 1 : inf;
  // A grid (fixed-step and sampled solvers): one sample per grid point at most.
  if (!std::isnan(options.dt) && options.dt > 0)
    return std::min(thinned, std::floor(options.T / options.dt * (1 + 1e-12)) + 1);
  // A solver that picks its own steps: unknown in advance without --every (such a run is held
  // to the limit row by row, CheckTrajectoryRows).
  return thinned;
}

void CheckTrajectoryRows(std::size_t rows, const TrajectoryLimit& limit) {
  if (static_cast<double>(rows) * limit.bytes_per_row > limit.bytes)
    throw UsageError(TrajectoryLimitMessage(limit, std::numeric_limits<double>::infinity()));
}

TrajectoryLimit CsvTrajectoryLimit(double max_bytes) {
  return {max_bytes, kCsvBytesPerColumn * kTrajectoryCsvColumns, "--trajectory",
          "raise it with --max-trajectory-bytes, or thin the rows with --every"};
}

TrajectoryLimit ArrayTrajectoryLimit() {
  return {kDefaultTrajectoryBytes, kArrayBytesPerRow, "trajectory=True",
          "thin the rows with every (seconds between rows)"};
}

std::string TrajectoryLimitMessage(const TrajectoryLimit& limit, double estimate_bytes) {
  const std::string size = std::isfinite(estimate_bytes)
                               ? "would take about " + Bytes(estimate_bytes) + ", over"
                               : "grew past";
  return fmt::format("{}: the recording {} the limit of {:.0f} bytes ({}); {}", limit.what, size,
                     limit.bytes, Bytes(limit.bytes), limit.raise);
}

void CheckTrajectorySize(const SimulationOptions& options, double every,
                         const TrajectoryLimit& limit) {
  const double bytes = TrajectoryRows(options, every) * limit.bytes_per_row;
  // An adaptive run without --every is unknown in advance; the writer holds it to the limit.
  if (std::isfinite(bytes) && bytes > limit.bytes)
    throw UsageError(TrajectoryLimitMessage(limit, bytes));
}

void TrajectoryFile::CheckPath(const std::string& path) {
  if (path.empty()) throw UsageError("--trajectory: empty file name");
  struct stat st;
  if (::lstat(path.c_str(), &st) == 0) {
    if (S_ISLNK(st.st_mode))
      throw UsageError("--trajectory: '" + path + "' is a symbolic link; not replaced");
    if (S_ISDIR(st.st_mode)) throw UsageError("--trajectory: '" + path + "' is a directory");
    if (!S_ISREG(st.st_mode))
      throw UsageError("--trajectory: '" + path + "' exists and is not a regular file");
  }
  const fs::path dir = Directory(path);
  struct stat ds;
  if (::stat(dir.c_str(), &ds) != 0 || !S_ISDIR(ds.st_mode))
    throw UsageError("--trajectory: directory '" + dir.string() + "' does not exist");
}

TrajectoryFile::TrajectoryFile(std::string path, Scheme scheme, double max_bytes)
    : path_(std::move(path)), max_bytes_(max_bytes), has_eo_(IsSta(scheme)) {
  Open(has_eo_ ? "t,x1,x2,xh1,xh2,u,u_raw,e1,eo,v\n" : "t,x1,x2,x2I,thI1,thI2,u,u_raw,e1,v\n");
}

TrajectoryFile::TrajectoryFile(std::string path, const Model& model, double max_bytes)
    : path_(std::move(path)), max_bytes_(max_bytes) {
  std::string header = "t";
  for (const StateInfo& st : model.states) header.append(",").append(st.name);
  for (std::string_view o : model.outputs) header.append(",").append(o);
  Open(header + "\n");
}

void TrajectoryFile::Open(const std::string& header) {
  try {
    file_ = std::make_unique<AtomicFile>(path_);
    file_->Write(header);
  } catch (const FileWriteError& e) {
    throw TrajectoryIoError(e.what());
  }
}

TrajectoryFile::~TrajectoryFile() = default;

void TrajectoryFile::Write(const TrajectorySample& s) {
  // Shortest round-trip representation: full precision.
  fmt::memory_buffer row;
  fmt::format_to(std::back_inserter(row), "{}", s.t);
  for (double xi : s.x) fmt::format_to(std::back_inserter(row), ",{}", xi);
  fmt::format_to(std::back_inserter(row), ",{},{},{}", s.out.u, s.out.u_raw, s.out.e1);
  if (has_eo_) fmt::format_to(std::back_inserter(row), ",{}", s.x[2] - s.x[0]);
  fmt::format_to(std::back_inserter(row), ",{}\n", s.out.v);
  WriteRow(row);
}

void TrajectoryFile::Write(const ModelSample& s) {
  fmt::memory_buffer row;
  fmt::format_to(std::back_inserter(row), "{}", s.t);
  for (double x : s.x) fmt::format_to(std::back_inserter(row), ",{}", x);
  for (double y : s.outputs) fmt::format_to(std::back_inserter(row), ",{}", y);
  row.push_back('\n');
  WriteRow(row);
}

void TrajectoryFile::WriteRow(const fmt::memory_buffer& row) {
  if (static_cast<double>(file_->size() + row.size()) > max_bytes_) {
    throw UsageError(TrajectoryLimitMessage(CsvTrajectoryLimit(max_bytes_),
                                            std::numeric_limits<double>::infinity()));
  }
  try {
    file_->Write(std::string_view(row.data(), row.size()));
  } catch (const FileWriteError& e) {
    throw TrajectoryIoError(e.what());
  }
}

void TrajectoryFile::Commit() {
  try {
    file_->Commit();
  } catch (const FileWriteError& e) {
    throw TrajectoryIoError(e.what());
  }
}

}  // namespace obsverify::api
