// The folder `reproduce` writes its report into, and the rules by which it may replace one
// (docs/cli.md §20). The tool owns only what it wrote:
//   - A report folder carries a marker, obsverify-report.json, naming the generator and its
//     version and listing every file and subfolder the run wrote (the manifest).
//   - An existing --out is replaced only when it is empty or carries that marker and holds
//     nothing the manifest does not list; then exactly the listed files, the listed (now empty)
//     subfolders and the marker are removed. Anything else (a user's file, a symbolic link, a
//     manifest entry that leaves the folder) refuses the replacement before anything is deleted.
//   - Every check and removal goes through opened folder descriptors, never through a link: what
//     is checked is what is removed, and a link swapped in meanwhile is not followed.
//   - The report is built in a staging sibling OUT.partial-PID. It replaces an old report in one
//     step (the two trade names), and the old one, now at the staging name, loses what it lists.
//     A folder that is a mount point cannot be renamed: the stage is then a hidden subfolder
//     .obsverify-partial-PID and the entries are replaced one by one.
//   - Runs into one --out replace it one at a time, under an advisory lock on .OUT.lock beside
//     it (a waiting run waits; the lock file stays).
//   - A staging folder left by a killed run (its process no longer alive, our marker inside) is
//     removed by the next run that writes beside it; any other folder of that name is left alone.
//   - Names too long for the file system (NAME_MAX) are shortened with a hash for the staging
//     folder and the lock file.
//   - `--out DIR/`, `--out ./DIR` and `--out DIR` are one folder; a symbolic link names the
//     folder it points to. The current folder and its parents are refused.
#pragma once

#include <filesystem>
#include <functional>
#include <stdexcept>
#include <string>

namespace obsverify::reports {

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
  // Writes the stage's manifest; then, under the lock, checks the target again, puts the stage
  // in its place and removes what the old report's manifest lists. Throws OutputError.
  void Commit(const std::filesystem::path& stage);
  // Removes a stage that will not be committed (a failed run): only what the tool wrote there.
  static void Discard(const std::filesystem::path& stage) noexcept;

 private:
  std::filesystem::path path_;    // as named, normalised
  std::filesystem::path target_;  // symbolic links resolved: where the folder really is
  std::string name_;              // target_'s last component
  bool in_place_ = false;         // a mount point: staged inside, replaced entry by entry
};

// For tests: called under the lock, after the last check of the folder and before anything in
// it is moved or removed, with the folder's path. Null removes the hook.
void SetReplaceHookForTesting(std::function<void(const std::filesystem::path&)> hook);

}  // namespace obsverify::reports
