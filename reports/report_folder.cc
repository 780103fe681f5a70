#include "reports/report_folder.h"

#include <dirent.h>
#include <fcntl.h>
#include <fmt/format.h>
#include <limits.h>
#include <signal.h>
#include <stdio.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <vector>

namespace obsverify::cli {
namespace {

namespace fs = std::filesystem;

constexpr const char* kGenerator = "obsverify reproduce";
constexpr const char* kStageInfix = ".partial-";
// The staging folder inside a report folder that cannot be renamed (a mount point).
constexpr const char* kInnerStagePrefix = ".obsverify-partial-";
// The marker being replaced on a mount point, moved out of the inner staging folder first.
constexpr const char* kUnionMarker = ".obsverify-report-union.json";
// A marker is a short JSON file; anything much larger is not ours.
constexpr off_t kMaxMarkerBytes = 16 << 20;
// Room for the digits of a process id in a staging folder's name.
constexpr std::size_t kPidDigits = 10;

std::string Quoted(const fs::path& p) { return fmt::format("'{}'", p.string()); }
std::string Errno() { return std::strerror(errno); }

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
  void Reset() {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
  }
  int fd_ = -1;
};

// A folder below `at`, never through a symbolic link (fails with ELOOP or ENOTDIR then).
Fd OpenDirAt(int at, const std::string& name) {
  return Fd(::openat(at, name.c_str(), O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC));
}

// The folder `rel` ("a/b", or "" for `at` itself) below `at`, no component a link.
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

// What is at `name` below `at`, links not followed; false (errno set) when it cannot be told.
bool StatAt(int at, const std::string& name, struct stat* st) {
  return ::fstatat(at, name.c_str(), st, AT_SYMLINK_NOFOLLOW) == 0;
}

bool SameFile(const struct stat& a, const struct stat& b) {
  return a.st_dev == b.st_dev && a.st_ino == b.st_ino;
}

// The names in a folder (without "." and ".."); false (errno set) on an error.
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

// A 64-bit FNV-1a hash in hexadecimal: a long name's stand-in.
std::string HashHex(const std::string& s) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char ch : s) h = (h ^ ch) * 1099511628211ull;
  return fmt::format("{:016x}", h);
}

// `lead` + `name` + `suffix`, with room for `reserve` more bytes, within NAME_MAX: a long name
// keeps its first bytes (whole UTF-8 characters) and gains a hash of the whole name.
std::string FitName(const std::string& lead, const std::string& name, const std::string& suffix,
                    std::size_t reserve) {
  const std::size_t fixed = lead.size() + suffix.size() + reserve;
  if (fixed + name.size() <= NAME_MAX) return lead + name + suffix;
  std::size_t keep = NAME_MAX - fixed - 17;
  while (keep > 0 && (static_cast<unsigned char>(name[keep]) & 0xC0) == 0x80) --keep;
  return lead + name.substr(0, keep) + "~" + HashHex(name) + suffix;
}

std::string StagePrefix(const std::string& name) {
  return FitName("", name, kStageInfix, kPidDigits);
}
std::string LockName(const std::string& name) { return FitName(".", name, ".lock", 0); }

// "DIR/", "./DIR", "DIR/." and "DIR" are one folder: absolute, normal, no trailing separator.
fs::path Normalised(const std::string& out) {
  if (out.empty()) throw OutputError("the report folder has an empty name");
  std::error_code ec;
  fs::path p = fs::absolute(fs::path(out), ec);
  if (ec) throw OutputError("cannot resolve " + Quoted(out) + ": " + ec.message());
  p = p.lexically_normal();
  while (!p.has_filename() && p.has_relative_path()) p = p.parent_path();
  return p;
}

// Whether `a` is `b` or one of its parents, component by component.
bool IsSameOrParent(const fs::path& a, const fs::path& b) {
  auto ia = a.begin(), ib = b.begin();
  for (; ia != a.end(); ++ia, ++ib) {
    if (ia->empty()) continue;  // a trailing separator
    if (ib == b.end() || *ia != *ib) return false;
  }
  return true;
}

// A marker of ours in the folder `dirfd`: a JSON object whose generator is obsverify's.
// Returns it, or null.
nlohmann::json ReadMarkerAt(int dirfd) {
  Fd f(::openat(dirfd, kReportMarker, O_RDONLY | O_NOFOLLOW | O_NONBLOCK | O_CLOEXEC));
  struct stat st {};
  if (!f.ok() || ::fstat(f.get(), &st) != 0 || !S_ISREG(st.st_mode) || st.st_size > kMaxMarkerBytes)
    return nullptr;
  std::string text(static_cast<std::size_t>(st.st_size), '\0');
  std::size_t got = 0;
  while (got < text.size()) {
    const ssize_t n = ::read(f.get(), text.data() + got, text.size() - got);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    got += static_cast<std::size_t>(n);
  }
  text.resize(got);
  nlohmann::json j = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (!j.is_object() || !j.contains("generator") || j["generator"] != kGenerator) return nullptr;
  return j;
}

// A manifest entry: a relative path that stays inside the folder ("a/b.csv", not "../x",
// "/etc/x", "a/./b", "" or the marker itself).
bool SafeEntry(const std::string& entry) {
  if (entry.empty() || entry.find('\0') != std::string::npos) return false;
  const fs::path p(entry);
  if (p.is_absolute() || p.has_root_name() || p.has_root_directory()) return false;
  if (p.lexically_normal().generic_string() != entry) return false;
  for (const fs::path& part : p)
    if (part == ".." || part == "." || part.empty()) return false;
  return entry != kReportMarker;
}

struct Manifest {
  std::set<std::string> files, folders;
};

// The marker's manifest, every entry checked; throws OutputError naming the folder.
Manifest ReadManifest(const nlohmann::json& marker, const fs::path& shown) {
  Manifest m;
  for (const char* key : {"files", "folders"}) {
    if (!marker.contains(key) || !marker[key].is_array())
      throw OutputError(fmt::format("refusing to replace {}: its {} has no '{}' list",
                                    Quoted(shown), kReportMarker, key));
    for (const nlohmann::json& e : marker[key]) {
      if (!e.is_string() || !SafeEntry(e.get<std::string>()))
        throw OutputError(fmt::format(
            "refusing to replace {}: its {} lists {}, which is not a path inside the folder",
            Quoted(shown), kReportMarker, e.dump()));
      (std::string(key) == "files" ? m.files : m.folders).insert(e.get<std::string>());
    }
  }
  return m;
}

// Whether `name` is a staging folder's name: `prefix` followed by a process id.
bool StageName(const std::string& name, const std::string& prefix, pid_t* pid) {
  if (name.size() <= prefix.size() || name.compare(0, prefix.size(), prefix) != 0) return false;
  const std::string digits = name.substr(prefix.size());
  if (digits.size() > 9 ||
      !std::all_of(digits.begin(), digits.end(), [](char ch) { return ch >= '0' && ch <= '9'; }))
    return false;
  *pid = static_cast<pid_t>(std::stol(digits));
  return *pid > 0;
}

// What a folder holds beyond its manifest: up to three names, and how many there are.
struct Foreign {
  std::vector<std::string> names;
  std::size_t count = 0;
  void Add(const std::string& rel) {
    ++count;
    if (names.size() < 3) names.push_back(rel);
  }
};

// Walks the folder `dirfd` (at `prefix` in the report), descending only into listed
// subfolders and never through a link; what the manifest does not list goes to `foreign`.
// Staging folders of runs on a mount point, at the top, are skipped. False (errno) on an error.
bool FindForeign(int dirfd, const std::string& prefix, const Manifest& m, Foreign* foreign) {
  std::vector<std::string> names;
  if (!ListAt(dirfd, &names)) return false;
  std::sort(names.begin(), names.end());
  for (const std::string& name : names) {
    const std::string rel = prefix + name;
    pid_t pid = 0;
    struct stat st {};
    if (!StatAt(dirfd, name, &st)) {
      if (errno == ENOENT) continue;  // gone since it was listed
      return false;
    }
    if (prefix.empty() && name == kReportMarker && S_ISREG(st.st_mode)) continue;
    if (prefix.empty() && S_ISDIR(st.st_mode) && StageName(name, kInnerStagePrefix, &pid)) continue;
    if (S_ISREG(st.st_mode) && m.files.count(rel)) continue;
    if (S_ISDIR(st.st_mode) && m.folders.count(rel)) {
      const Fd sub = OpenDirAt(dirfd, name);
      if (sub.ok() && FindForeign(sub.get(), rel + "/", m, foreign)) continue;
      if (sub.ok()) return false;  // an error below it
    }
    foreign->Add(rel);
  }
  return true;
}

enum class TargetState { kAbsent, kEmpty, kReport };

// What is at `name` in the folder `parent` now, and whether it may be replaced: nothing, an
// empty folder, or a report folder of ours holding only what its manifest lists (returned,
// with the folder opened in `dir`: what was checked is what is later removed). Anything else
// throws OutputError; nothing is changed.
TargetState Inspect(int parent, const std::string& name, const fs::path& shown, Manifest* manifest,
                    Fd* dir) {
  struct stat st {};
  if (!StatAt(parent, name, &st)) {
    if (errno == ENOENT) return TargetState::kAbsent;
    throw OutputError("cannot inspect " + Quoted(shown) + ": " + Errno());
  }
  if (S_ISLNK(st.st_mode))
    throw OutputError("refusing to replace " + Quoted(shown) + ": it is a dangling symbolic link");
  if (!S_ISDIR(st.st_mode)) throw OutputError(Quoted(shown) + " exists and is not a folder");
  *dir = OpenDirAt(parent, name);
  if (!dir->ok()) throw OutputError("cannot inspect " + Quoted(shown) + ": " + Errno());
  const nlohmann::json marker = ReadMarkerAt(dir->get());
  Foreign foreign;
  if (!FindForeign(dir->get(), "", Manifest{}, &foreign))
    throw OutputError("cannot inspect " + Quoted(shown) + ": " + Errno());
  struct stat m {};
  const bool marker_named = StatAt(dir->get(), kReportMarker, &m) || errno != ENOENT;
  if (foreign.count == 0 && !marker_named) return TargetState::kEmpty;
  if (marker.is_null())
    throw OutputError(fmt::format(
        "refusing to replace {}: it is not an obsverify report folder (it has no {} marker; "
        "choose a new or empty --out)",
        Quoted(shown), kReportMarker));
  *manifest = ReadManifest(marker, shown);
  foreign = Foreign{};
  if (!FindForeign(dir->get(), "", *manifest, &foreign))
    throw OutputError("cannot inspect " + Quoted(shown) + ": " + Errno());
  if (foreign.count > 0) {
    std::string names;
    for (const std::string& f : foreign.names) names += (names.empty() ? "" : ", ") + f;
    if (foreign.count > foreign.names.size())
      names += fmt::format(" and {} more", foreign.count - foreign.names.size());
    throw OutputError(fmt::format(
        "refusing to replace {}: it holds what obsverify did not write ({}); nothing was removed",
        Quoted(shown), names));
  }
  return TargetState::kReport;
}

// Splits "a/b/c" into "a/b" and "c".
std::pair<std::string, std::string> SplitLast(const std::string& rel) {
  const std::size_t slash = rel.rfind('/');
  if (slash == std::string::npos) return {"", rel};
  return {rel.substr(0, slash), rel.substr(slash + 1)};
}

// Removes `rel` below `dirfd` when it is what a report holds there (a regular file, or with
// `folder` an empty folder), never through a link. Returns why it could not ("" when done or
// already gone); what is not the tool's is left alone.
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

// Removes what the manifest lists from the folder `dirfd`: the files, then the listed folders
// deepest first (each only when empty), then with `marker` the marker. Stops at the first entry
// that is not the tool's and returns why ("" when everything went).
std::string RemoveListed(int dirfd, const Manifest& m, bool marker) {
  for (const std::string& f : m.files)
    if (std::string why = RemoveEntry(dirfd, f, false); !why.empty()) return why;
  std::vector<std::string> folders(m.folders.begin(), m.folders.end());
  std::sort(folders.begin(), folders.end(), [](const std::string& a, const std::string& b) {
    return std::count(a.begin(), a.end(), '/') > std::count(b.begin(), b.end(), '/');
  });
  for (const std::string& f : folders)
    if (std::string why = RemoveEntry(dirfd, f, true); !why.empty()) return why;
  return marker ? RemoveEntry(dirfd, kReportMarker, false) : "";
}

// Removes everything in the folder `dirfd` (links are removed, never followed), to a bounded
// depth. Best effort: false when something stayed.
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

// Removes a folder of ours at `name` below `parent`: a staging folder still marked partial goes
// as a whole (the run created it exclusively); one with a manifest loses exactly what it lists.
// Anything else, or anything not the tool's inside, stays. Best effort.
void RemoveOurs(int parent, const std::string& name) {
  const Fd dir = OpenDirAt(parent, name);
  if (!dir.ok()) return;
  const nlohmann::json marker = ReadMarkerAt(dir.get());
  if (marker.is_null()) return;
  if (marker.contains("partial")) {
    if (RemoveContents(dir.get(), 0)) ::unlinkat(parent, name.c_str(), AT_REMOVEDIR);
    return;
  }
  try {
    const Manifest m = ReadManifest(marker, name);
    Foreign foreign;
    if (!FindForeign(dir.get(), "", m, &foreign) || foreign.count > 0) return;
    if (RemoveListed(dir.get(), m, true).empty()) ::unlinkat(parent, name.c_str(), AT_REMOVEDIR);
  } catch (const OutputError&) {
    // not a manifest we can trust: left alone
  }
}

bool ProcessAlive(pid_t pid) { return ::kill(pid, 0) == 0 || errno != ESRCH; }

// Staging folders `prefix`PID in `dirfd` of runs no longer alive that carry our marker: a
// killed run's leftovers.
void RemoveStaleStages(int dirfd, const std::string& prefix) {
  std::vector<std::string> names;
  if (!ListAt(dirfd, &names)) return;
  for (const std::string& name : names) {
    pid_t pid = 0;
    if (StageName(name, prefix, &pid) && pid != ::getpid() && !ProcessAlive(pid))
      RemoveOurs(dirfd, name);
  }
}

// Whether the folder `name` below `parent` is where a file system is mounted (it cannot be
// renamed or removed then).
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

// renameat2 with flags, or -1 with EINVAL where the file system or kernel has no such rename.
int Rename2(int from_dir, const std::string& from, int to_dir, const std::string& to,
            unsigned flags) {
  const int rc = ::renameat2(from_dir, from.c_str(), to_dir, to.c_str(), flags);
  if (rc != 0 && errno == ENOSYS) errno = EINVAL;
  return rc;
}

nlohmann::json MarkerHead() {
  return {{"generator", kGenerator},
          {"version", OBSVERIFY_VERSION},
          {"note",
           "written by obsverify reproduce; a new run replaces only the files and folders "
           "listed here (docs/cli.md)"}};
}

void WriteJson(const fs::path& file, const nlohmann::json& j) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out << j.dump(1) << '\n';
  out.close();
  if (!out) throw OutputError("cannot write " + Quoted(file));
}

std::function<void(const fs::path&)>& ReplaceHook() {
  static std::function<void(const fs::path&)> hook;
  return hook;
}

// The advisory lock on `.DIR.lock` beside the folder, held while a run replaces it: runs into
// one --out replace it one at a time. The lock file stays (removing it would let a waiting run
// and a new one lock two different files).
class ReplaceLock {
 public:
  ReplaceLock(int parent, const std::string& name, const fs::path& shown) {
    const std::string lock = LockName(name);
    fd_ = Fd(::openat(parent, lock.c_str(), O_RDWR | O_CREAT | O_NOFOLLOW | O_CLOEXEC, 0644));
    if (!fd_.ok() && errno == EACCES)
      fd_ = Fd(::openat(parent, lock.c_str(), O_RDONLY | O_NOFOLLOW | O_CLOEXEC));
    struct stat st {};
    if (!fd_.ok() || ::fstat(fd_.get(), &st) != 0 || !S_ISREG(st.st_mode))
      throw OutputError(fmt::format("cannot lock {}: {}: {}", Quoted(shown),
                                    Quoted(shown.parent_path() / lock),
                                    fd_.ok() ? "not a regular file" : Errno()));
    int rc = 0;
    while ((rc = ::flock(fd_.get(), LOCK_EX)) != 0 && errno == EINTR) {
    }
    if (rc != 0) throw OutputError("cannot lock " + Quoted(shown) + ": " + Errno());
  }

 private:
  Fd fd_;  // closing it releases the lock
};

Fd OpenFolder(const fs::path& dir) {
  Fd fd(::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC));
  if (!fd.ok()) throw OutputError("cannot open " + Quoted(dir) + ": " + Errno());
  return fd;
}

// The manifest of the stage: everything the run wrote into it (the marker aside).
nlohmann::json StageMarker(const fs::path& stage) {
  std::error_code ec;
  std::vector<std::string> f, d;
  for (fs::recursive_directory_iterator it(stage, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string rel = it->path().lexically_relative(stage).generic_string();
    const fs::file_status s = it->symlink_status(ec);
    if (ec || rel == kReportMarker || rel == kUnionMarker) continue;
    if (fs::is_directory(s)) d.push_back(rel);
    if (fs::is_regular_file(s)) f.push_back(rel);
  }
  if (ec) throw OutputError("cannot list " + Quoted(stage) + ": " + ec.message());
  std::sort(f.begin(), f.end());
  std::sort(d.begin(), d.end());
  nlohmann::json marker = MarkerHead();
  marker["files"] = f;
  marker["folders"] = d;
  return marker;
}

// The old report and the stage trade places in one step, so the folder always holds a complete
// report; then the old one, now at the stage's name, loses what its manifest lists.
void ExchangeAndRemove(int parent, int dir, const std::string& staged, const std::string& name_,
                       const fs::path& path_, const fs::path& aside_path, const Manifest& old) {
  struct stat inspected {
  }, aside{};
  if (::fstat(dir, &inspected) != 0)
    throw OutputError("cannot inspect " + Quoted(path_) + ": " + Errno());
  if (Rename2(parent, staged, parent, name_, RENAME_EXCHANGE) == 0) {
    if (!StatAt(parent, staged, &aside) || !SameFile(aside, inspected))
      throw OutputError(fmt::format(
          "the report is in {}, but what it replaced changed before the replacement; it is "
          "now {} and was left there",
          Quoted(path_), Quoted(aside_path)));
    std::string why = RemoveListed(dir, old, true);
    if (why.empty() && ::unlinkat(parent, staged.c_str(), AT_REMOVEDIR) != 0)
      why =
          errno == ENOTEMPTY || errno == EEXIST ? "it holds what obsverify did not write" : Errno();
    if (!why.empty())
      throw OutputError(fmt::format(
          "the report is in {}, but the old report, moved aside to {}, changed during the "
          "replacement ({}); what remains was left there",
          Quoted(path_), Quoted(aside_path), why));
    return;
  }
  if (errno != EINVAL)
    throw OutputError("cannot move the report into " + Quoted(path_) + ": " + Errno());
  // No atomic exchange on this file system: the old report goes first, by the same rules.
  if (const std::string why = RemoveListed(dir, old, true); !why.empty())
    throw OutputError(fmt::format("cannot replace {}: {}", Quoted(path_), why));
  if (::unlinkat(parent, name_.c_str(), AT_REMOVEDIR) != 0 ||
      ::renameat(parent, staged.c_str(), parent, name_.c_str()) != 0)
    throw OutputError("cannot move the report into " + Quoted(path_) + ": " + Errno());
}

// Where the folder cannot be renamed: first a marker listing both the old and the new report
// (whatever a stop leaves behind is the tool's), then the old report's entries go, the new
// ones move in from the inner stage, the new marker replaces the union, the stage goes.
void ReplaceInPlace(int dir, const fs::path& stage, const fs::path& path_, const Manifest& old,
                    const nlohmann::json& marker) {
  const std::string staged = stage.filename().string();
  const auto fail = [&](const std::string& why) {
    throw OutputError(fmt::format("cannot replace {}: {}", Quoted(path_), why));
  };
  nlohmann::json both = marker;
  for (const std::string& f : old.files) both["files"].push_back(f);
  for (const std::string& f : old.folders) both["folders"].push_back(f);
  WriteJson(stage / kUnionMarker, both);
  const Fd inner = OpenDirAt(dir, staged);
  if (!inner.ok()) fail(Quoted(stage) + ": " + Errno());
  if (::renameat(inner.get(), kUnionMarker, dir, kReportMarker) != 0) fail(Errno());
  if (const std::string why = RemoveListed(dir, old, false); !why.empty()) fail(why);
  std::vector<std::string> names;
  if (!ListAt(inner.get(), &names)) fail(Errno());
  for (const std::string& name : names) {
    if (name == kReportMarker) continue;
    // Never over anything: the old entries are gone, so what is there now is not the tool's.
    int rc = Rename2(inner.get(), name, dir, name, RENAME_NOREPLACE);
    if (rc != 0 && errno == EINVAL)
      rc = ::faccessat(dir, name.c_str(), F_OK, AT_SYMLINK_NOFOLLOW) == 0
               ? (errno = EEXIST, -1)
               : ::renameat(inner.get(), name.c_str(), dir, name.c_str());
    if (rc != 0) fail(fmt::format("'{}': {}", name, Errno()));
  }
  if (::renameat(inner.get(), kReportMarker, dir, kReportMarker) != 0 ||
      ::unlinkat(dir, staged.c_str(), AT_REMOVEDIR) != 0)
    fail(Errno());
}

}  // namespace

void SetReplaceHookForTesting(std::function<void(const fs::path&)> hook) {
  ReplaceHook() = std::move(hook);
}

ReportFolder::ReportFolder(const std::string& out) : path_(Normalised(out)) {
  std::error_code ec;
  target_ = fs::weakly_canonical(path_, ec);
  if (ec) throw OutputError("cannot resolve " + Quoted(path_) + ": " + ec.message());
  const fs::path cwd = fs::weakly_canonical(fs::current_path(ec), ec);
  if (ec) throw OutputError("cannot resolve the current folder: " + ec.message());
  if (!target_.has_relative_path() || IsSameOrParent(target_, cwd))
    throw OutputError("refusing to replace " + Quoted(path_) +
                      ": it is the current folder or one of its parents");
  name_ = target_.filename().string();
  // The parent may not exist yet: the stage creates it.
  if (!fs::is_directory(target_.parent_path(), ec)) return;
  const Fd parent = OpenFolder(target_.parent_path());
  Manifest unused;
  Fd dir;
  Inspect(parent.get(), name_, path_, &unused, &dir);
  RemoveStaleStages(parent.get(), StagePrefix(name_));
  if (dir.ok()) RemoveStaleStages(dir.get(), kInnerStagePrefix);
}

fs::path ReportFolder::CreateStage() {
  std::error_code ec;
  fs::create_directories(target_.parent_path(), ec);
  if (ec) throw OutputError("cannot create " + Quoted(target_.parent_path()) + ": " + ec.message());
  const Fd parent = OpenFolder(target_.parent_path());
  // A folder that is a mount point cannot be renamed: its report is staged inside it, on its
  // own file system, and replaced entry by entry.
  in_place_ = IsMountPoint(parent.get(), name_);
  const std::string pid = std::to_string(::getpid());
  const fs::path stage = in_place_ ? target_ / (kInnerStagePrefix + pid)
                                   : target_.parent_path() / (StagePrefix(name_) + pid);
  if (!fs::create_directory(stage, ec)) {
    // A folder of our process id: a dead run's of ours (a reused id) goes, anything else stays.
    if (!ec) {
      const Fd at = OpenFolder(stage.parent_path());
      RemoveOurs(at.get(), stage.filename().string());
    }
    if (ec || !fs::create_directory(stage, ec))
      throw OutputError("cannot create " + Quoted(stage) + ": " +
                        (ec ? ec.message() : "it exists and is not an obsverify staging folder"));
  }
  nlohmann::json marker = MarkerHead();
  marker["partial"] = true;
  WriteJson(stage / kReportMarker, marker);
  return stage;
}

void ReportFolder::Commit(const fs::path& stage) {
  const nlohmann::json marker = StageMarker(stage);
  WriteJson(stage / kReportMarker, marker);
  const Fd parent = OpenFolder(target_.parent_path());
  const ReplaceLock lock(parent.get(), name_, path_);
  // Checked again, under the lock: the folder may have changed while the report was computed.
  Manifest old;
  Fd dir;
  const TargetState state = Inspect(parent.get(), name_, path_, &old, &dir);
  if (ReplaceHook()) ReplaceHook()(target_);
  if (in_place_) {
    if (state == TargetState::kAbsent)
      throw OutputError("cannot move the report into " + Quoted(path_) + ": it is gone");
    ReplaceInPlace(dir.get(), stage, path_, old, marker);
    return;
  }
  const std::string staged = stage.filename().string();
  if (state == TargetState::kAbsent || state == TargetState::kEmpty) {
    // An empty folder is replaced by the rename itself; one that filled since fails it.
    const unsigned flags = state == TargetState::kAbsent ? RENAME_NOREPLACE : 0;
    int rc = Rename2(parent.get(), staged, parent.get(), name_, flags);
    if (rc != 0 && errno == EINVAL && flags != 0)
      rc = ::renameat(parent.get(), staged.c_str(), parent.get(), name_.c_str());
    if (rc != 0) throw OutputError("cannot move the report into " + Quoted(path_) + ": " + Errno());
    return;
  }
  ExchangeAndRemove(parent.get(), dir.get(), staged, name_, path_, target_.parent_path() / staged,
                    old);
}

void ReportFolder::Discard(const fs::path& stage) noexcept {
  try {
    const Fd at(::open(stage.parent_path().c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC));
    if (at.ok()) RemoveOurs(at.get(), stage.filename().string());
  } catch (...) {
    // best effort: a failed run's stage
  }
}

}  // namespace obsverify::cli
