#include "reports/report_folder.h"

#include <fmt/format.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <vector>

namespace obsverify::cli {
namespace {

namespace fs = std::filesystem;

constexpr const char* kGenerator = "obsverify reproduce";
constexpr const char* kStageInfix = ".partial-";
// A marker is a short JSON file; anything much larger is not ours.
constexpr std::uintmax_t kMaxMarkerBytes = 16 << 20;

std::string Quoted(const fs::path& p) { return "'" + p.string() + "'"; }

// What is at p, links not followed (not_found when nothing is; no error code to carry).
fs::file_type Kind(const fs::path& p) {
  std::error_code ec;
  return fs::symlink_status(p, ec).type();
}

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

// A marker of ours: a JSON object whose generator is obsverify's. Returns it, or null.
nlohmann::json ReadMarker(const fs::path& file) {
  std::error_code ec;
  if (Kind(file) != fs::file_type::regular) return nullptr;
  if (fs::file_size(file, ec) > kMaxMarkerBytes || ec) return nullptr;
  std::ifstream in(file, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  nlohmann::json j = nlohmann::json::parse(text.str(), nullptr, /*allow_exceptions=*/false);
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

enum class TargetState { kAbsent, kEmpty, kReport };

// What is at `target` now, and whether it may be replaced: nothing, an empty folder, or a
// report folder of ours holding only what its manifest lists (which is returned). Anything else
// throws OutputError; nothing is changed.
TargetState Inspect(const fs::path& target, const fs::path& shown, Manifest* manifest) {
  std::error_code ec;
  const fs::file_status st = fs::symlink_status(target, ec);
  if (ec && ec != std::errc::no_such_file_or_directory)
    throw OutputError("cannot inspect " + Quoted(shown) + ": " + ec.message());
  if (!fs::exists(st)) return TargetState::kAbsent;
  if (fs::is_symlink(st))
    throw OutputError("refusing to replace " + Quoted(shown) + ": it is a dangling symbolic link");
  if (!fs::is_directory(st)) throw OutputError(Quoted(shown) + " exists and is not a folder");
  if (fs::is_empty(target, ec) && !ec) return TargetState::kEmpty;
  const nlohmann::json marker = ReadMarker(target / kReportMarker);
  if (marker.is_null())
    throw OutputError(fmt::format(
        "refusing to replace {}: it is not an obsverify report folder (it has no {} marker; "
        "choose a new or empty --out)",
        Quoted(shown), kReportMarker));
  *manifest = ReadManifest(marker, shown);
  // Every entry present must be one the manifest lists (links are never followed).
  std::vector<std::string> foreign;
  std::size_t count = 0;
  fs::recursive_directory_iterator it(target, ec), end;
  for (; !ec && it != end; it.increment(ec)) {
    const std::string rel = it->path().lexically_relative(target).generic_string();
    if (rel == kReportMarker) continue;
    const fs::file_status s = it->symlink_status(ec);
    if (ec) break;
    const bool listed = fs::is_symlink(s)        ? false
                        : fs::is_directory(s)    ? manifest->folders.count(rel) > 0
                        : fs::is_regular_file(s) ? manifest->files.count(rel) > 0
                                                 : false;
    if (listed) continue;
    ++count;
    if (foreign.size() < 3) foreign.push_back(rel);
    if (fs::is_directory(s) && !fs::is_symlink(s)) it.disable_recursion_pending();
  }
  if (ec) throw OutputError("cannot inspect " + Quoted(shown) + ": " + ec.message());
  if (count > 0) {
    std::string names;
    for (const std::string& f : foreign) names += (names.empty() ? "" : ", ") + f;
    if (count > foreign.size()) names += fmt::format(" and {} more", count - foreign.size());
    throw OutputError(fmt::format(
        "refusing to replace {}: it holds what obsverify did not write ({}); nothing was removed",
        Quoted(shown), names));
  }
  return TargetState::kReport;
}

// Removes exactly what the manifest lists, then the marker and the folder itself.
void RemoveReport(const fs::path& target, const fs::path& shown, const Manifest& m) {
  std::error_code ec;
  for (const std::string& f : m.files) {
    if (Kind(target / f) == fs::file_type::regular) fs::remove(target / f, ec);
    if (ec) break;
  }
  // Deepest first, and only when empty (fs::remove never removes a non-empty folder).
  std::vector<std::string> folders(m.folders.begin(), m.folders.end());
  std::sort(folders.begin(), folders.end(), [](const std::string& a, const std::string& b) {
    return std::count(a.begin(), a.end(), '/') > std::count(b.begin(), b.end(), '/');
  });
  for (const std::string& f : folders) {
    if (ec) break;
    if (Kind(target / f) == fs::file_type::directory) fs::remove(target / f, ec);
  }
  if (!ec) fs::remove(target / kReportMarker, ec);
  if (!ec) fs::remove(target, ec);
  if (ec) throw OutputError("cannot replace " + Quoted(shown) + ": " + ec.message());
}

nlohmann::json MarkerHead() {
  return {{"generator", kGenerator},
          {"version", OBSVERIFY_VERSION},
          {"note",
           "written by obsverify reproduce; a new run replaces only the files and folders "
           "listed here (docs/cli.md)"}};
}

void WriteMarker(const fs::path& dir, const nlohmann::json& j) {
  std::ofstream out(dir / kReportMarker, std::ios::binary | std::ios::trunc);
  out << j.dump(1) << '\n';
  out.close();
  if (!out) throw OutputError("cannot write " + Quoted(dir / kReportMarker));
}

bool ProcessAlive(pid_t pid) { return ::kill(pid, 0) == 0 || errno != ESRCH; }

// Staging folders OUT.partial-PID of runs that are no longer alive and that carry our marker:
// a killed run's leftovers. The folder was created exclusively by that run and holds only what
// it wrote, so it goes as a whole (links inside are removed, never followed).
void RemoveStaleStages(const fs::path& target) {
  const fs::path parent = target.parent_path();
  const std::string prefix = target.filename().string() + kStageInfix;
  std::error_code ec;
  std::vector<fs::path> stale;
  for (fs::directory_iterator it(parent, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.size() <= prefix.size() || name.compare(0, prefix.size(), prefix) != 0) continue;
    const std::string digits = name.substr(prefix.size());
    if (digits.size() > 9 ||
        !std::all_of(digits.begin(), digits.end(), [](char ch) { return ch >= '0' && ch <= '9'; }))
      continue;
    const pid_t pid = static_cast<pid_t>(std::stol(digits));
    if (pid <= 0 || pid == ::getpid() || ProcessAlive(pid)) continue;
    if (Kind(it->path()) != fs::file_type::directory) continue;
    if (ReadMarker(it->path() / kReportMarker).is_null()) continue;
    stale.push_back(it->path());
  }
  for (const fs::path& p : stale) fs::remove_all(p, ec);  // best effort: not this run's output
}

}  // namespace

ReportFolder::ReportFolder(const std::string& out) : path_(Normalised(out)) {
  std::error_code ec;
  target_ = fs::weakly_canonical(path_, ec);
  if (ec) throw OutputError("cannot resolve " + Quoted(path_) + ": " + ec.message());
  const fs::path cwd = fs::weakly_canonical(fs::current_path(ec), ec);
  if (ec) throw OutputError("cannot resolve the current folder: " + ec.message());
  if (!target_.has_relative_path() || IsSameOrParent(target_, cwd))
    throw OutputError("refusing to replace " + Quoted(path_) +
                      ": it is the current folder or one of its parents");
  Manifest unused;
  Inspect(target_, path_, &unused);
  RemoveStaleStages(target_);
}

fs::path ReportFolder::CreateStage() {
  const fs::path stage = target_.parent_path() /
                         (target_.filename().string() + kStageInfix + std::to_string(::getpid()));
  std::error_code ec;
  fs::create_directories(target_.parent_path(), ec);
  if (ec) throw OutputError("cannot create " + Quoted(target_.parent_path()) + ": " + ec.message());
  if (!fs::create_directory(stage, ec)) {
    // A folder of our process id: a dead run's of ours (a reused id) goes, anything else stays.
    if (ec || ReadMarker(stage / kReportMarker).is_null())
      throw OutputError("cannot create " + Quoted(stage) + ": " +
                        (ec ? ec.message() : "it exists and is not an obsverify staging folder"));
    fs::remove_all(stage, ec);
    if (!ec) fs::create_directory(stage, ec);
    if (ec) throw OutputError("cannot create " + Quoted(stage) + ": " + ec.message());
  }
  nlohmann::json marker = MarkerHead();
  marker["partial"] = true;
  WriteMarker(stage, marker);
  return stage;
}

void ReportFolder::Commit(const fs::path& stage) {
  // The manifest: everything the run wrote into the stage.
  nlohmann::json files = nlohmann::json::array(), folders = nlohmann::json::array();
  std::error_code ec;
  std::vector<std::string> f, d;
  for (fs::recursive_directory_iterator it(stage, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string rel = it->path().lexically_relative(stage).generic_string();
    const fs::file_status s = it->symlink_status(ec);
    if (ec || rel == kReportMarker) continue;
    if (fs::is_directory(s)) d.push_back(rel);
    if (fs::is_regular_file(s)) f.push_back(rel);
  }
  if (ec) throw OutputError("cannot list " + Quoted(stage) + ": " + ec.message());
  std::sort(f.begin(), f.end());
  std::sort(d.begin(), d.end());
  nlohmann::json marker = MarkerHead();
  marker["files"] = f;
  marker["folders"] = d;
  WriteMarker(stage, marker);

  // Checked again: the folder may have changed while the report was computed.
  Manifest old;
  const TargetState state = Inspect(target_, path_, &old);
  if (state == TargetState::kReport) RemoveReport(target_, path_, old);
  if (state == TargetState::kEmpty) fs::remove(target_, ec);
  if (!ec) fs::rename(stage, target_, ec);
  if (ec) throw OutputError("cannot move the report into " + Quoted(path_) + ": " + ec.message());
}

void ReportFolder::Discard(const fs::path& stage) noexcept {
  std::error_code ec;
  fs::remove_all(stage, ec);
}

}  // namespace obsverify::cli
