#include "replay/atomic_file.h"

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

void WriteFileAtomically(const std::string& path, std::string_view contents) {
  const fs::path target = WriteTarget(path);
  if (!target.has_filename()) Fail(path, "it names a directory");
  const fs::path dir = target.parent_path().empty() ? fs::path(".") : target.parent_path();
  // A fresh name beside the target (same file system, so rename() is atomic), created
  // exclusively: whatever else is in the directory is never touched.
  std::string name = (dir / fmt::format(".{}.XXXXXX", target.filename().string())).string();
  std::vector<char> buf(name.begin(), name.end());
  buf.push_back('\0');
  const int fd = ::mkstemp(buf.data());
  if (fd < 0) Fail(path, "cannot create a temporary file in '" + dir.string() + "': " + Errno());
  const std::string temp = buf.data();
  auto fail = [&](const std::string& why) {
    ::close(fd);
    ::unlink(temp.c_str());
    Fail(path, why);
  };
  // mkstemp creates 0600; a replaced file keeps its mode, a new one gets the usual default.
  struct stat st;
  mode_t mode;
  if (::stat(target.c_str(), &st) == 0) {
    mode = st.st_mode & 07777;
  } else {
    const mode_t mask = ::umask(0);
    ::umask(mask);
    mode = 0666 & ~mask;
  }
  if (::fchmod(fd, mode) != 0) fail(Errno());
  const char* p = contents.data();
  std::size_t left = contents.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) fail(n < 0 ? Errno() : "short write");
    p += n;
    left -= static_cast<std::size_t>(n);
  }
  // On disk before the rename: a crash leaves the old file or the whole new one.
  if (::fsync(fd) != 0) fail(Errno());
  if (::close(fd) != 0) {
    const std::string why = Errno();
    ::unlink(temp.c_str());
    Fail(path, why);
  }
  if (::rename(temp.c_str(), target.c_str()) != 0) {
    const std::string why = Errno();
    ::unlink(temp.c_str());
    Fail(path, why);
  }
}

}  // namespace obsverify
