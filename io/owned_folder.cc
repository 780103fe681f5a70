#include "io/owned_folder.h"

#include <dirent.h>
#include <fcntl.h>
#include <fmt/format.h>
#include <limits.h>
#include <signal.h>
#include <stdio.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <filesystem>

namespace obsverify::io {
namespace {

namespace fs = std::filesystem;

// A 64-bit FNV-1a hash in hexadecimal: a long name's stand-in.
std::string HashHex(const std::string& s) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char ch : s) h = (h ^ ch) * 1099511628211ull;
  return fmt::format("{:016x}", h);
}

// Splits "a/b/c" into "a/b" and "c".
std::pair<std::string, std::string> SplitLast(const std::string& rel) {
  const std::size_t slash = rel.rfind('/');
  if (slash == std::string::npos) return {"", rel};
  return {rel.substr(0, slash), rel.substr(slash + 1)};
}

}  // namespace

void Fd::Reset() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

std::string Errno() { return std::strerror(errno); }

Fd OpenDirAt(int at, const std::string& name) {
  return Fd(::openat(at, name.c_str(), O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC));
}

Fd OpenPathAt(int at, const std::string& rel) {
  Fd cur(::fcntl(at, F_DUPFD_CLOEXEC, 0));
  std::size_t pos = 0;
  while (cur.ok() && pos < rel.size()) {
    const std::size_t slash = std::min(rel.find('/', pos), rel.size());
    cur = OpenDirAt(cur.get(), rel.substr(pos, slash - pos));
    pos = slash + 1;
  }
  return cur;
}

bool StatAt(int at, const std::string& name, struct stat* st) {
  return ::fstatat(at, name.c_str(), st, AT_SYMLINK_NOFOLLOW) == 0;
}

bool SameFile(const struct stat& a, const struct stat& b) {
  return a.st_dev == b.st_dev && a.st_ino == b.st_ino;
}

bool ListAt(int dirfd, std::vector<std::string>* names) {
  const int dup = ::fcntl(dirfd, F_DUPFD_CLOEXEC, 0);
  if (dup < 0) return false;
  DIR* d = ::fdopendir(dup);
  if (d == nullptr) {
    ::close(dup);
    return false;
  }
  ::rewinddir(d);
  errno = 0;
  while (const dirent* e = ::readdir(d)) {
    const std::string name = e->d_name;
    if (name != "." && name != "..") names->push_back(name);
    errno = 0;
  }
  const int err = errno;
  ::closedir(d);
  errno = err;
  return err == 0;
}

std::string FitName(const std::string& lead, const std::string& name, const std::string& suffix,
                    std::size_t reserve) {
  const std::size_t fixed = lead.size() + suffix.size() + reserve;
  if (fixed + name.size() <= NAME_MAX) return lead + name + suffix;
  std::size_t keep = NAME_MAX - fixed - 17;
  while (keep > 0 && (static_cast<unsigned char>(name[keep]) & 0xC0) == 0x80) --keep;
  return lead + name.substr(0, keep) + "~" + HashHex(name) + suffix;
}

bool SafeEntry(const std::string& entry, const std::string& marker) {
  if (entry.empty() || entry.find('\0') != std::string::npos) return false;
  const fs::path p(entry);
  if (p.is_absolute() || p.has_root_name() || p.has_root_directory()) return false;
  if (p.lexically_normal().generic_string() != entry) return false;
  for (const fs::path& part : p)
    if (part == ".." || part == "." || part.empty()) return false;
  return entry != marker;
}

void Foreign::Add(const std::string& rel) {
  ++count;
  if (names.size() < 3) names.push_back(rel);
}

bool FindForeign(int dirfd, const std::string& prefix, const Manifest& m, const TopLevelSkip& skip,
                 Foreign* foreign) {
  std::vector<std::string> names;
  if (!ListAt(dirfd, &names)) return false;
  std::sort(names.begin(), names.end());
  for (const std::string& name : names) {
    const std::string rel = prefix + name;
    struct stat st {};
    if (!StatAt(dirfd, name, &st)) {
      if (errno == ENOENT) continue;  // gone since it was listed
      return false;
    }
    if (prefix.empty() && skip && skip(name, st)) continue;
    if (S_ISREG(st.st_mode) && m.files.count(rel)) continue;
    if (S_ISDIR(st.st_mode) && m.folders.count(rel)) {
      const Fd sub = OpenDirAt(dirfd, name);
      if (sub.ok() && FindForeign(sub.get(), rel + "/", m, skip, foreign)) continue;
      if (sub.ok()) return false;  // an error below it
    }
    foreign->Add(rel);
  }
  return true;
}

std::string RemoveEntry(int dirfd, const std::string& rel, bool folder) {
  const auto [up, leaf] = SplitLast(rel);
  const Fd at = OpenPathAt(dirfd, up);
  if (!at.ok()) return errno == ENOENT ? "" : fmt::format("'{}' is not a folder ({})", up, Errno());
  struct stat st {};
  if (!StatAt(at.get(), leaf, &st)) return errno == ENOENT ? "" : rel + ": " + Errno();
  if (folder ? !S_ISDIR(st.st_mode) : !S_ISREG(st.st_mode))
    return fmt::format("'{}' is not the {} obsverify wrote", rel, folder ? "folder" : "file");
  if (::unlinkat(at.get(), leaf.c_str(), folder ? AT_REMOVEDIR : 0) == 0 || errno == ENOENT)
    return "";
  if (errno == ENOTEMPTY || errno == EEXIST)
    return "'" + rel + "' holds what obsverify did not write";
  return rel + ": " + Errno();
}

std::string RemoveListed(int dirfd, const Manifest& m, const std::string& marker) {
  for (const std::string& f : m.files)
    if (std::string why = RemoveEntry(dirfd, f, false); !why.empty()) return why;
  std::vector<std::string> folders(m.folders.begin(), m.folders.end());
  std::sort(folders.begin(), folders.end(), [](const std::string& a, const std::string& b) {
    return std::count(a.begin(), a.end(), '/') > std::count(b.begin(), b.end(), '/');
  });
  for (const std::string& f : folders)
    if (std::string why = RemoveEntry(dirfd, f, true); !why.empty()) return why;
  return marker.empty() ? "" : RemoveEntry(dirfd, marker, false);
}

bool RemoveContents(int dirfd, int depth) {
  std::vector<std::string> names;
  if (depth > 64 || !ListAt(dirfd, &names)) return false;
  bool ok = true;
  for (const std::string& name : names) {
    struct stat st {};
    if (!StatAt(dirfd, name, &st)) continue;
    if (S_ISDIR(st.st_mode)) {
      const Fd sub = OpenDirAt(dirfd, name);
      ok = sub.ok() && RemoveContents(sub.get(), depth + 1) && ok;
      ok = ::unlinkat(dirfd, name.c_str(), AT_REMOVEDIR) == 0 && ok;
    } else {
      ok = ::unlinkat(dirfd, name.c_str(), 0) == 0 && ok;
    }
  }
  return ok;
}

bool ProcessAlive(pid_t pid) { return ::kill(pid, 0) == 0 || errno != ESRCH; }

bool IsMountPoint(int parent, const std::string& name) {
#ifdef STATX_ATTR_MOUNT_ROOT
  struct statx sx {};
  if (::statx(parent, name.c_str(), AT_SYMLINK_NOFOLLOW, STATX_BASIC_STATS, &sx) == 0 &&
      (sx.stx_attributes_mask & STATX_ATTR_MOUNT_ROOT) != 0)
    return (sx.stx_attributes & STATX_ATTR_MOUNT_ROOT) != 0;
#endif
  struct stat d {
  }, p{};
  return StatAt(parent, name, &d) && S_ISDIR(d.st_mode) && ::fstat(parent, &p) == 0 &&
         d.st_dev != p.st_dev;
}

int Rename2(int from_dir, const std::string& from, int to_dir, const std::string& to,
            unsigned flags) {
  const int rc = ::renameat2(from_dir, from.c_str(), to_dir, to.c_str(), flags);
  if (rc != 0 && errno == ENOSYS) errno = EINVAL;
  return rc;
}

FolderLock::FolderLock(int parent, const std::string& lock, const std::string& shown,
                       const std::string& shown_lock) {
  fd_ = Fd(::openat(parent, lock.c_str(), O_RDWR | O_CREAT | O_NOFOLLOW | O_CLOEXEC, 0644));
  if (!fd_.ok() && errno == EACCES)
    fd_ = Fd(::openat(parent, lock.c_str(), O_RDONLY | O_NOFOLLOW | O_CLOEXEC));
  struct stat st {};
  if (!fd_.ok() || ::fstat(fd_.get(), &st) != 0 || !S_ISREG(st.st_mode))
    throw FolderError(fmt::format("cannot lock '{}': '{}': {}", shown, shown_lock,
                                  fd_.ok() ? "not a regular file" : Errno()));
  int rc = 0;
  while ((rc = ::flock(fd_.get(), LOCK_EX)) != 0 && errno == EINTR) {
  }
  if (rc != 0) throw FolderError(fmt::format("cannot lock '{}': {}", shown, Errno()));
}

}  // namespace obsverify::io
