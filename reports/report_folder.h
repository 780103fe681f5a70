// The folder `reproduce` writes its report into, and the rules by which it may replace one
// (docs/cli.md §6.17). The tool owns only what it wrote:
//   - A report folder carries a marker, obsverify-report.json, naming the generator and its
//     version and listing every file and subfolder the run wrote (the manifest).
//   - An existing --out is replaced only when it is empty or carries that marker and holds
//     nothing the manifest does not list; then exactly the listed files, the listed (now empty)
//     subfolders and the marker are removed. Anything else (a user's file, a symbolic link, a
//     manifest entry that leaves the folder) refuses the replacement before anything is deleted.
//   - The report is built in a staging sibling OUT.partial-PID and renamed into place. A staging
//     folder left by a killed run (its process no longer alive, our marker inside) is removed by
//     the next run that writes beside it; any other folder of that name is left alone.
//   - `--out DIR/`, `--out ./DIR` and `--out DIR` are one folder; a symbolic link names the
//     folder it points to. The current folder and its parents are refused.
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>

namespace obsverify::cli {

// The report folder could not be written or may not be replaced (exit status 1, not bad input).
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The marker file's name inside a report folder.
inline constexpr const char* kReportMarker = "obsverify-report.json";

class ReportFolder {
 public:
  // Resolves `out` and checks that it may be written, before any work is done; removes stale
  // staging folders of ours beside it. Throws OutputError.
  explicit ReportFolder(const std::string& out);

  // The folder as the user named it, absolute and without a trailing separator.
  const std::filesystem::path& path() const { return path_; }

  // Creates the staging folder (with a marker saying it is partial) and returns it.
  std::filesystem::path CreateStage();
  // Writes the stage's manifest, checks the target again, removes what the old report's
  // manifest lists and renames the stage into place. Throws OutputError.
  void Commit(const std::filesystem::path& stage);
  // Removes a stage that will not be committed (a failed run).
  static void Discard(const std::filesystem::path& stage) noexcept;

 private:
  std::filesystem::path path_;    // as named, normalised
  std::filesystem::path target_;  // symbolic links resolved: where the folder really is
};

}  // namespace obsverify::cli
