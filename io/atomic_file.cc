#include "io/atomic_file.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <vector>

namespace obsverify {
namespace {

namespace fs = std::filesystem;

[[noreturn]] void Fail(const std::string& path, const std::string& why) {
  throw FileWriteError("cannot write " + path + ": " + why);
}

std::string Errno() { return std::strerror(errno); }

// The kernel's own limit on a chain of links (MAXSYMLINKS on Linux).
constexpr int kMaxLinks = 40;

}  // namespace

std::string WriteTarget(const std::string& path) {
  if (path.empty()) throw FileWriteError("cannot write a file with an empty name");
  fs::path target = path;
  for (int hops = 0;; ++hops) {
    struct stat st;
    if (::lstat(target.c_str(), &st) != 0) {
      if (errno == ENOENT) return target.string();  // a new file (or a dangling link's target)
      Fail(path, Errno());
    }
    if (S_ISREG(st.st_mode)) return target.string();
    if (!S_ISLNK(st.st_mode)) {
      std::string what = "it";
      if (target.string() != path) what = fmt::format("'{}'", target.string());
      Fail(path, fmt::format("{} {}", what,
                             S_ISDIR(st.st_mode) ? "is a directory" : "is not a regular file"));
    }
    if (hops == kMaxLinks) Fail(path, "too many levels of symbolic links");
    std::error_code ec;
    const fs::path next = fs::read_symlink(target, ec);
    if (ec) Fail(path, ec.message());
    // A relative link is relative to the directory that holds it.
    target = next.is_absolute() ? next : target.parent_path() / next;
  }
}

namespace {

// ".NAME.XXXXXX" in `dir`, NAME cut to fit the directory's limit on a name's length.
std::string TempPattern(const fs::path& dir, const std::string& name) {
  long max = ::pathconf(dir.c_str(), _PC_NAME_MAX);
  if (max <= 0) max = 255;
  constexpr std::size_t kAround = 8;  // the leading '.' and ".XXXXXX"
  std::string stem = name;
  if (stem.size() + kAround > static_cast<std::size_t>(max))
    stem.resize(static_cast<std::size_t>(max) > kAround ? max - kAround : 1);
  return (dir / fmt::format(".{}.XXXXXX", stem)).string();
}

// The mode the replaced file has, or an ordinary new file's (0666 & ~umask).
mode_t TargetMode(const fs::path& target) {
  struct stat st;
  if (::stat(target.c_str(), &st) == 0) return st.st_mode & 07777;
  const mode_t mask = ::umask(0);
  ::umask(mask);
  return 0666 & ~mask;
}

constexpr std::size_t kBufferBytes = 1 << 16;

}  // namespace

AtomicFile::AtomicFile(const std::string& path) : path_(path), target_(WriteTarget(path)) {
  const fs::path target = target_;
  if (!target.has_filename()) obsverify::Fail(path, "it names a directory");
  const fs::path dir = target.parent_path().empty() ? fs::path(".") : target.parent_path();
  // A fresh name beside the target (same file system, so rename() is atomic), created
  // exclusively: whatever else is in the directory is never touched.
  const std::string name = TempPattern(dir, target.filename().string());
  std::vector<char> buf(name.begin(), name.end());
  buf.push_back('\0');
  fd_ = ::mkstemp(buf.data());
  if (fd_ < 0)
    obsverify::Fail(path, "cannot create a temporary file in '" + dir.string() + "': " + Errno());
  temp_ = buf.data();
  on_signal_ = std::make_unique<RemoveOnSignal>(temp_);
  // mkstemp creates 0600; a replaced file keeps its mode, a new one gets the usual default.
  if (::fchmod(fd_, TargetMode(target)) != 0) Fail(Errno());
  buffer_.reserve(kBufferBytes);
}

AtomicFile::~AtomicFile() {
  if (fd_ >= 0) ::close(fd_);
  if (!committed_ && !temp_.empty()) ::unlink(temp_.c_str());
}

void AtomicFile::Fail(const std::string& why) {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  ::unlink(temp_.c_str());
  on_signal_.reset();
  temp_.clear();
  obsverify::Fail(path_, why);
}

void AtomicFile::Flush() {
  if (fd_ < 0) obsverify::Fail(path_, "the file was already closed");
  const char* p = buffer_.data();
  std::size_t left = buffer_.size();
  while (left > 0) {
    const ssize_t n = ::write(fd_, p, left);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) Fail(n < 0 ? Errno() : "short write");
    p += n;
    left -= static_cast<std::size_t>(n);
  }
  buffer_.clear();
}

void AtomicFile::Write(std::string_view bytes) {
  buffer_.append(bytes);
  size_ += bytes.size();
  if (buffer_.size() >= kBufferBytes) Flush();
}

void AtomicFile::Commit() {
  Flush();
  // On disk before the rename: a crash leaves the old file or the whole new one.
  if (::fsync(fd_) != 0) Fail(Errno());
  const int fd = fd_;
  fd_ = -1;
  if (::close(fd) != 0) Fail(Errno());
  if (::rename(temp_.c_str(), target_.c_str()) != 0) Fail(Errno());
  committed_ = true;
  on_signal_.reset();
}

void WriteFileAtomically(const std::string& path, std::string_view contents) {
  AtomicFile file(path);
  file.Write(contents);
  file.Commit();
}

}  // namespace obsverify
