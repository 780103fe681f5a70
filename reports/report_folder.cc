#include "reports/report_folder.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <stdio.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <fstream>
#include <nlohmann/json.hpp>
#include <vector>

#include "io/owned_folder.h"

namespace obsverify::reports {
namespace {

namespace fs = std::filesystem;
using io::Errno;
using io::Fd;
using io::Foreign;
using io::IsMountPoint;
using io::ListAt;
using io::Manifest;
using io::OpenDirAt;
using io::ProcessAlive;
using io::RemoveContents;
using io::Rename2;
using io::SameFile;
using io::StatAt;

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

std::string StagePrefix(const std::string& name) {
  return io::FitName("", name, kStageInfix, kPidDigits);
}
std::string LockName(const std::string& name) { return io::FitName(".", name, ".lock", 0); }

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

// The marker's manifest, every entry checked; throws OutputError naming the folder.
Manifest ReadManifest(const nlohmann::json& marker, const fs::path& shown) {
  Manifest m;
  for (const char* key : {"files", "folders"}) {
    if (!marker.contains(key) || !marker[key].is_array())
      throw OutputError(fmt::format("refusing to replace {}: its {} has no '{}' list",
                                    Quoted(shown), kReportMarker, key));
    for (const nlohmann::json& e : marker[key]) {
      if (!e.is_string() || !io::SafeEntry(e.get<std::string>(), kReportMarker))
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

// What a report folder holds at its top that its manifest does not list: the marker, and the
// staging folders of runs on a mount point.
bool ReportOwnEntry(const std::string& name, const struct stat& st) {
  pid_t pid = 0;
  return (name == kReportMarker && S_ISREG(st.st_mode)) ||
         (S_ISDIR(st.st_mode) && StageName(name, kInnerStagePrefix, &pid));
}

bool FindForeign(int dirfd, const Manifest& m, Foreign* foreign) {
  return io::FindForeign(dirfd, "", m, ReportOwnEntry, foreign);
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
  if (!FindForeign(dir->get(), Manifest{}, &foreign))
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
  if (!FindForeign(dir->get(), *manifest, &foreign))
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
    if (!FindForeign(dir.get(), m, &foreign) || foreign.count > 0) return;
    if (io::RemoveListed(dir.get(), m, kReportMarker).empty())
      ::unlinkat(parent, name.c_str(), AT_REMOVEDIR);
  } catch (const OutputError&) {
    // not a manifest we can trust: left alone
  }
}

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
// one --out replace it one at a time.
io::FolderLock LockBeside(int parent, const std::string& name, const fs::path& shown) {
  const std::string lock = LockName(name);
  try {
    return io::FolderLock(parent, lock, shown.string(), (shown.parent_path() / lock).string());
  } catch (const io::FolderError& e) {
    throw OutputError(e.what());
  }
}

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
    std::string why = io::RemoveListed(dir, old, kReportMarker);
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
  if (const std::string why = io::RemoveListed(dir, old, kReportMarker); !why.empty())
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
  if (const std::string why = io::RemoveListed(dir, old, ""); !why.empty()) fail(why);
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
  const io::FolderLock lock = LockBeside(parent.get(), name_, path_);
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

}  // namespace obsverify::reports
