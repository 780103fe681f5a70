#include "cli/trajectory_file.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <vector>

#include "cli/cli_util.h"

namespace obsverify::cli {
namespace fs = std::filesystem;
namespace {

std::string Errno() { return std::strerror(errno); }

fs::path Directory(const std::string& path) {
  const fs::path dir = fs::path(path).parent_path();
  return dir.empty() ? fs::path(".") : dir;
}

}  // namespace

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

TrajectoryFile::TrajectoryFile(std::string path, Scheme scheme)
    : path_(std::move(path)), has_eo_(IsSta(scheme)) {
  // A fresh name in the same directory (so that rename() is atomic), created exclusively.
  std::string name =
      (Directory(path_) / ("." + fs::path(path_).filename().string() + ".XXXXXX")).string();
  std::vector<char> buf(name.begin(), name.end());
  buf.push_back('\0');
  const int fd = ::mkstemp(buf.data());
  if (fd < 0) throw TrajectoryIoError("cannot create a file next to '" + path_ + "': " + Errno());
  temp_ = buf.data();
  // mkstemp creates the file 0600; give it the mode an ordinary new file would have.
  const mode_t mask = ::umask(0);
  ::umask(mask);
  ::fchmod(fd, 0666 & ~mask);
  file_ = ::fdopen(fd, "w");
  if (file_ == nullptr) {
    const std::string why = Errno();
    ::close(fd);
    ::unlink(temp_.c_str());
    throw TrajectoryIoError("cannot write '" + temp_ + "': " + why);
  }
  const char* header =
      has_eo_ ? "t,x1,x2,xh1,xh2,u,u_raw,e1,eo,v\n" : "t,x1,x2,x2I,thI1,thI2,u,u_raw,e1,v\n";
  if (std::fputs(header, file_) < 0) Fail();
}

void TrajectoryFile::Fail() {
  if (!failed_) error_ = Errno();
  failed_ = true;
}

TrajectoryFile::~TrajectoryFile() {
  if (file_ != nullptr) std::fclose(file_);
  if (!committed_ && !temp_.empty()) ::unlink(temp_.c_str());
}

void TrajectoryFile::Write(const TrajectorySample& s) {
  if (failed_) return;
  // Shortest round-trip representation: full precision.
  fmt::memory_buffer row;
  fmt::format_to(std::back_inserter(row), "{}", s.t);
  for (double xi : s.x) fmt::format_to(std::back_inserter(row), ",{}", xi);
  fmt::format_to(std::back_inserter(row), ",{},{},{}", s.out.u, s.out.u_raw, s.out.e1);
  if (has_eo_) fmt::format_to(std::back_inserter(row), ",{}", s.x[2] - s.x[0]);
  fmt::format_to(std::back_inserter(row), ",{}\n", s.out.v);
  if (std::fwrite(row.data(), 1, row.size(), file_) != row.size()) Fail();
}

void TrajectoryFile::Commit() {
  if (!failed_ && (std::fflush(file_) != 0 || std::ferror(file_) != 0)) Fail();
  const int close_status = std::fclose(file_);
  file_ = nullptr;
  if (!failed_ && close_status != 0) Fail();
  if (failed_) throw TrajectoryIoError("cannot write '" + path_ + "': " + error_);
  if (::rename(temp_.c_str(), path_.c_str()) != 0)
    throw TrajectoryIoError("cannot replace '" + path_ + "': " + Errno());
  committed_ = true;
}

}  // namespace obsverify::cli
