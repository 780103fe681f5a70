// The file safety of a folder the tool owns (a report folder, reports/report_folder.h): what may
// be removed is only what the tool wrote, and every check and removal goes through opened folder
// descriptors, never through a symbolic link, so that what is checked is what is removed.
//   - A manifest lists the files and subfolders the tool wrote; FindForeign finds anything else,
//     RemoveListed removes exactly what is listed (a folder only when empty).
//   - A FolderLock is an advisory lock on a file beside the folder, so that writers replace it
//     one at a time.
//   - FitName keeps a derived name (a staging folder, a lock file) within NAME_MAX.
#pragma once

#include <sys/stat.h>
#include <sys/types.h>

#include <cstddef>
#include <functional>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace obsverify::io {

// A folder could not be locked; what() is one line naming the folder and the reason.
class FolderError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// An open file descriptor, closed when it goes.
class Fd {
 public:
  Fd() = default;
  explicit Fd(int fd) : fd_(fd) {}
  Fd(Fd&& o) noexcept : fd_(std::exchange(o.fd_, -1)) {}
  Fd& operator=(Fd&& o) noexcept {
    if (this != &o) {
      Reset();
      fd_ = std::exchange(o.fd_, -1);
    }
    return *this;
  }
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  ~Fd() { Reset(); }
  int get() const { return fd_; }
  bool ok() const { return fd_ >= 0; }

 private:
  void Reset();
  int fd_ = -1;
};

// strerror(errno).
std::string Errno();

// A folder below `at`, never through a symbolic link (fails with ELOOP or ENOTDIR then).
Fd OpenDirAt(int at, const std::string& name);
// The folder `rel` ("a/b", or "" for `at` itself) below `at`, no component a link.
Fd OpenPathAt(int at, const std::string& rel);
// What is at `name` below `at`, links not followed; false (errno set) when it cannot be told.
bool StatAt(int at, const std::string& name, struct stat* st);
bool SameFile(const struct stat& a, const struct stat& b);
// The names in a folder (without "." and ".."); false (errno set) on an error.
bool ListAt(int dirfd, std::vector<std::string>* names);

// `lead` + `name` + `suffix`, with room for `reserve` more bytes, within NAME_MAX: a long name
// keeps its first bytes (whole UTF-8 characters) and gains a hash of the whole name.
std::string FitName(const std::string& lead, const std::string& name, const std::string& suffix,
                    std::size_t reserve);

// What the tool wrote into a folder, as paths relative to it.
struct Manifest {
  std::set<std::string> files, folders;
};

// Whether a manifest entry is a relative path that stays inside the folder ("a/b.csv", not
// "../x", "/etc/x", "a/./b", "" or `marker`, the name of the file holding the manifest).
bool SafeEntry(const std::string& entry, const std::string& marker);

// What a folder holds beyond its manifest: up to three names, and how many there are.
struct Foreign {
  std::vector<std::string> names;
  std::size_t count = 0;
  void Add(const std::string& rel);
};

// Top-level entries the owner accounts for itself (its marker, its staging folders).
using TopLevelSkip = std::function<bool(const std::string& name, const struct stat& st)>;

// Walks the folder `dirfd` (at `prefix` in the owned folder), descending only into listed
// subfolders and never through a link; what the manifest does not list and `skip` does not
// accept (at the top) goes to `foreign`. False (errno) on an error.
bool FindForeign(int dirfd, const std::string& prefix, const Manifest& m, const TopLevelSkip& skip,
                 Foreign* foreign);

// Removes `rel` below `dirfd` when it is what the tool wrote there (a regular file, or with
// `folder` an empty folder), never through a link. Returns why it could not ("" when done or
// already gone); what is not the tool's is left alone.
std::string RemoveEntry(int dirfd, const std::string& rel, bool folder);

// Removes what the manifest lists from the folder `dirfd`: the files, then the listed folders
// deepest first (each only when empty), then `marker` unless it is empty. Stops at the first
// entry that is not the tool's and returns why ("" when everything went).
std::string RemoveListed(int dirfd, const Manifest& m, const std::string& marker);

// Removes everything in the folder `dirfd` (links are removed, never followed), to a bounded
// depth. Best effort: false when something stayed. Only for a folder the tool created itself.
bool RemoveContents(int dirfd, int depth);

// Whether the process `pid` may still be alive.
bool ProcessAlive(pid_t pid);

// Whether the folder `name` below `parent` is where a file system is mounted (it cannot be
// renamed or removed then).
bool IsMountPoint(int parent, const std::string& name);

// renameat2 with flags, or -1 with EINVAL where the file system or kernel has no such rename.
int Rename2(int from_dir, const std::string& from, int to_dir, const std::string& to,
            unsigned flags);

// An advisory lock on the file `lock` in the folder `parent`, held while it lives: writers of
// one folder take it in turn (a waiting one waits). The lock file stays (removing it would let a
// waiting writer and a new one lock two different files).
class FolderLock {
 public:
  // `shown` is the locked folder as the user named it, for the error; throws FolderError.
  FolderLock(int parent, const std::string& lock, const std::string& shown,
             const std::string& shown_lock);

 private:
  Fd fd_;  // closing it releases the lock
};

}  // namespace obsverify::io
