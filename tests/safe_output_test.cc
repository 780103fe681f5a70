// The tool owns only what it wrote (docs/cli.md §20): `reproduce` replaces
// a folder only when it is one of its own reports and then removes only the files its manifest
// lists; `--out DIR/`, `--out ./DIR/` and `--out .` are the normalised folder (or refused before
// anything is deleted); a killed run's staging folder is cleaned by the next run; `rig-synth`
// writes through a unique temporary file and through a symbolic link.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <string>

#include "reports/report_folder.h"
#include "tests/cli_run.h"

namespace obsverify {
namespace {

namespace fs = std::filesystem;
using test_support::CliRun;
using test_support::Lines;
using test_support::RunCli;
using test_support::Slurp;
using test_support::TempDir;
using test_support::TinyData;

void Put(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary) << text;
}

CliRun Reproduce(const std::string& out, const fs::path& data) {
  return RunCli({"reproduce", "--out", out, "--data", data.string()}, "reproduce");
}

// A refusal: exit 1 (an output it may not write, docs/cli.md §2), one line, nothing on stdout.
void ExpectRefused(const CliRun& r, const std::string& why) {
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_EQ(Lines(r.err), 1) << r.err;
  EXPECT_EQ(r.err.rfind("obsverify: error: ", 0), 0u) << r.err;
  EXPECT_NE(r.err.find(why), std::string::npos) << r.err;
}

std::set<std::string> Entries(const fs::path& dir) {
  std::set<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.insert(e.path().filename().string());
  return names;
}

// Runs the binary from another working directory (restored afterwards).
class InDirectory {
 public:
  explicit InDirectory(const fs::path& dir) : old_(fs::current_path()) { fs::current_path(dir); }
  ~InDirectory() { fs::current_path(old_); }

 private:
  fs::path old_;
};

// A process id that is certainly not alive: a child that has exited and been reaped.
pid_t DeadPid() {
  const pid_t pid = ::fork();
  if (pid == 0) ::_exit(0);
  int status = 0;
  ::waitpid(pid, &status, 0);
  return pid;
}

// Measured on main: the folder was left with only the new report.
TEST(SafeOutput, AFolderWithAThesisAndAnOldReportIsRefusedAndKept) {
  const fs::path root = TempDir("root");
  const fs::path data = TinyData(root), out = root / "thesis";
  Put(out / "thesis.tex", "\\documentclass{article}\n");
  Put(out / "src/main.c", "int main(void) { return 0; }\n");
  Put(out / "report.md", "an old report\n");
  ExpectRefused(Reproduce(out.string(), data), "not an obsverify report folder");
  EXPECT_EQ(Slurp((out / "thesis.tex").string()), "\\documentclass{article}\n");
  EXPECT_EQ(Slurp((out / "src/main.c").string()), "int main(void) { return 0; }\n");
  EXPECT_EQ(Slurp((out / "report.md").string()), "an old report\n");
  EXPECT_EQ(Entries(root), (std::set<std::string>{"data", "thesis"}));
}

TEST(SafeOutput, ItsOwnReportIsReplacedAndItsManifestListsWhatItWrote) {
  const fs::path root = TempDir("root");
  const fs::path data = TinyData(root), out = root / "report";
  const CliRun first = Reproduce(out.string(), data);
  ASSERT_EQ(first.status, 0) << first.err;
  const auto marker =
      nlohmann::json::parse(Slurp((out / reports::kReportMarker).string()), nullptr, false);
  ASSERT_TRUE(marker.is_object());
  EXPECT_EQ(marker["generator"], "obsverify reproduce");
  EXPECT_TRUE(marker["version"].is_string());
  std::set<std::string> listed;
  for (const auto& f : marker["files"]) listed.insert(f.get<std::string>());
  EXPECT_TRUE(listed.count("report.md") && listed.count("report.html") &&
              listed.count("tables/claims.json"));
  // Every file in the folder is listed (the marker aside).
  for (const auto& e : fs::recursive_directory_iterator(out)) {
    const std::string rel = e.path().lexically_relative(out).generic_string();
    if (e.is_regular_file() && rel != reports::kReportMarker) {
      EXPECT_TRUE(listed.count(rel)) << rel;
    }
  }
  Put(out / "report.md", "edited by the user, still the tool's file\n");
  const CliRun second = Reproduce(out.string(), data);
  ASSERT_EQ(second.status, 0) << second.err;
  EXPECT_NE(Slurp((out / "report.md").string()).find("paper's tables"), std::string::npos);
  EXPECT_EQ(Entries(root), (std::set<std::string>{"data", "report", ".report.lock"}));
}

TEST(SafeOutput, AUserFileInAReportFolderRefusesTheReplacement) {
  const fs::path root = TempDir("root");
  const fs::path data = TinyData(root), out = root / "report";
  ASSERT_EQ(Reproduce(out.string(), data).status, 0);
  const std::string report = Slurp((out / "report.md").string());
  for (const fs::path& mine :
       {out / "notes.txt", out / "tables" / "mine.csv", out / "drafts" / "chapter1.tex"}) {
    Put(mine, "mine\n");
    ExpectRefused(Reproduce(out.string(), data), "holds what obsverify did not write");
    EXPECT_EQ(Slurp(mine.string()), "mine\n") << mine;
    EXPECT_EQ(Slurp((out / "report.md").string()), report);
    fs::remove(mine);
  }
}

// Measured on main: `--out DIR/` deleted the existing report (and a user's file) and exited.
TEST(SafeOutput, ATrailingSlashIsTheSameFolder) {
  const fs::path root = TempDir("root");
  const fs::path data = TinyData(root), out = root / "report";
  ASSERT_EQ(Reproduce(out.string(), data).status, 0);
  const CliRun again = Reproduce(out.string() + "/", data);
  ASSERT_EQ(again.status, 0) << again.err;
  EXPECT_TRUE(fs::exists(out / "report.md"));
  EXPECT_TRUE(fs::exists(out / reports::kReportMarker));
  EXPECT_EQ(Entries(root), (std::set<std::string>{"data", "report", ".report.lock"}));
  Put(out / "mine.txt", "mine\n");
  ExpectRefused(Reproduce(out.string() + "/", data), "mine.txt");
  ExpectRefused(Reproduce(out.string() + "/./", data), "mine.txt");
  EXPECT_EQ(Slurp((out / "mine.txt").string()), "mine\n");
  EXPECT_TRUE(fs::exists(out / "report.md"));
}

// Measured on main: `--out .` deleted the files of the current folder and exited.
TEST(SafeOutput, TheCurrentFolderIsRefused) {
  const fs::path root = TempDir("root");
  const fs::path data = TinyData(root), here = root / "here";
  Put(here / "keep.txt", "keep\n");
  Put(here / "report.md", "old\n");
  {
    InDirectory cd(here);
    ExpectRefused(Reproduce(".", data), "current folder");
    ExpectRefused(Reproduce("./", data), "current folder");
    ExpectRefused(Reproduce("..", data), "current folder");
  }
  EXPECT_EQ(Entries(here), (std::set<std::string>{"keep.txt", "report.md"}));
  // Even one of its own reports: the current folder is never replaced.
  const fs::path report = root / "report";
  ASSERT_EQ(Reproduce(report.string(), data).status, 0);
  const std::set<std::string> before = Entries(report);
  {
    InDirectory cd(report);
    ExpectRefused(Reproduce(".", data), "current folder");
  }
  EXPECT_EQ(Entries(report), before);
}

TEST(SafeOutput, DotSlashNamesTheNormalisedFolder) {
  const fs::path root = TempDir("root");
  const fs::path data = TinyData(root);
  InDirectory cd(root);
  const CliRun first = Reproduce("./x/", data);
  ASSERT_EQ(first.status, 0) << first.err;
  EXPECT_TRUE(fs::exists(root / "x" / "report.md"));
  const CliRun second = Reproduce("./x/", data);
  ASSERT_EQ(second.status, 0) << second.err;
  EXPECT_EQ(Entries(root), (std::set<std::string>{"data", "x", ".x.lock"}));
}

// Measured on main: a killed run left OUT.partial-PID behind forever.
TEST(SafeOutput, AKilledRunsStagingFolderIsCleanedByTheNextRun) {
  const fs::path root = TempDir("root");
  const fs::path data = TinyData(root), out = root / "report";
  // What a killed run leaves: a staging folder of a dead process with the tool's partial marker
  // (here a finished report moved to that name), and beside it two that are not to be touched:
  // a live process's (this test's) and a user's folder without the marker.
  ASSERT_EQ(Reproduce((root / "made").string(), data).status, 0);
  const std::string dead = "report.partial-" + std::to_string(DeadPid());
  const std::string live = "report.partial-" + std::to_string(::getpid());
  const std::string user = "report.partial-" + std::to_string(DeadPid());
  fs::copy(root / "made", root / live, fs::copy_options::recursive);
  fs::rename(root / "made", root / dead);
  // A killed run's marker is still the partial one the staging folder starts with (no manifest).
  auto marker = nlohmann::json::parse(Slurp((root / dead / reports::kReportMarker).string()));
  marker.erase("files");
  marker.erase("folders");
  marker["partial"] = true;
  Put(root / dead / reports::kReportMarker, marker.dump());
  Put(root / user / "notes.txt", "mine\n");
  const CliRun r = Reproduce(out.string(), data);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_FALSE(fs::exists(root / dead));
  EXPECT_TRUE(fs::exists(root / live / reports::kReportMarker));
  EXPECT_EQ(Slurp((root / user / "notes.txt").string()), "mine\n");
  EXPECT_EQ(Entries(root),
            (std::set<std::string>{"data", "report", live, user, ".report.lock", ".made.lock"}));
}

TEST(SafeOutput, AManifestEntryThatLeavesTheFolderIsRefused) {
  const fs::path root = TempDir("root");
  const fs::path data = TinyData(root), out = root / "report";
  const fs::path outside = root / "outside.txt";
  Put(outside, "outside\n");
  for (const std::string& entry :
       {std::string("../outside.txt"), outside.string(), std::string("tables/../../outside.txt")}) {
    ASSERT_EQ(Reproduce(out.string(), data).status, 0);
    auto marker = nlohmann::json::parse(Slurp((out / reports::kReportMarker).string()));
    marker["files"].push_back(entry);
    Put(out / reports::kReportMarker, marker.dump());
    ExpectRefused(Reproduce(out.string(), data), "not a path inside the folder");
    EXPECT_EQ(Slurp(outside.string()), "outside\n");
    EXPECT_TRUE(fs::exists(out / "report.md"));
    fs::remove_all(out);
  }
  // A symbolic link inside the folder, though the manifest lists its name, is not the tool's.
  ASSERT_EQ(Reproduce(out.string(), data).status, 0);
  fs::remove(out / "report.md");
  fs::create_symlink(outside, out / "report.md");
  ExpectRefused(Reproduce(out.string(), data), "report.md");
  EXPECT_EQ(Slurp(outside.string()), "outside\n");
  EXPECT_TRUE(fs::is_symlink(out / "report.md"));
}

TEST(SafeOutput, ASymlinkedReportFolderIsWrittenThroughAndStaysALink) {
  const fs::path root = TempDir("root");
  const fs::path data = TinyData(root);
  ASSERT_EQ(Reproduce((root / "real").string(), data).status, 0);
  fs::create_directory_symlink("real", root / "link");
  const CliRun r = Reproduce((root / "link").string(), data);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(fs::is_symlink(root / "link"));
  EXPECT_TRUE(fs::exists(root / "real" / "report.md"));
  EXPECT_EQ(Entries(root), (std::set<std::string>{"data", "link", "real", ".real.lock"}));
}

CliRun Synth(const std::string& out) {
  return RunCli({"rig-synth", "--experiment", "tracking", "--T", "0.1", "--out", out}, "synth");
}

// Measured on main: rig-synth deleted an unrelated OUT.tmp.
TEST(SafeOutput, RigSynthLeavesAnUnrelatedTmpFileAlone) {
  const fs::path dir = TempDir("dir");
  Put(dir / "log.csv.tmp", "precious\n");
  const CliRun r = Synth((dir / "log.csv").string());
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(Slurp((dir / "log.csv.tmp").string()), "precious\n");
  EXPECT_EQ(Slurp((dir / "log.csv").string()).rfind("# generator: obsverify rig-synth", 0), 0u);
  EXPECT_EQ(Entries(dir), (std::set<std::string>{"log.csv", "log.csv.tmp"}));
}

// Measured on main: rig-synth replaced a symlinked --out with a regular file.
TEST(SafeOutput, RigSynthWritesThroughASymlink) {
  const fs::path dir = TempDir("dir");
  Put(dir / "logs" / "target.csv", "old\n");
  fs::permissions(dir / "logs" / "target.csv", fs::perms(0640));
  fs::create_symlink("logs/target.csv", dir / "link.csv");
  const CliRun r = Synth((dir / "link.csv").string());
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(fs::is_symlink(dir / "link.csv"));
  EXPECT_EQ(fs::read_symlink(dir / "link.csv"), "logs/target.csv");
  const std::string text = Slurp((dir / "logs" / "target.csv").string());
  EXPECT_EQ(text.rfind("# generator: obsverify rig-synth", 0), 0u) << text;
  EXPECT_EQ(fs::status(dir / "logs" / "target.csv").permissions(), fs::perms(0640));
  EXPECT_EQ(Entries(dir / "logs"), (std::set<std::string>{"target.csv"}));
  // A dangling link: its target is created, the link stays.
  fs::create_symlink("logs/new.csv", dir / "dangling.csv");
  ASSERT_EQ(Synth((dir / "dangling.csv").string()).status, 0);
  EXPECT_TRUE(fs::is_symlink(dir / "dangling.csv"));
  EXPECT_TRUE(fs::is_regular_file(dir / "logs" / "new.csv"));
}

TEST(SafeOutput, RigSynthIntoAFolderIsAnIoErrorAndLeavesNothing) {
  const fs::path dir = TempDir("dir");
  fs::create_directory(dir / "a_folder");
  const CliRun r = Synth((dir / "a_folder").string());
  EXPECT_EQ(r.status, 1);
  EXPECT_TRUE(r.out.empty());
  EXPECT_EQ(Lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("directory"), std::string::npos) << r.err;
  EXPECT_EQ(Entries(dir), (std::set<std::string>{"a_folder"}));
  EXPECT_TRUE(fs::is_empty(dir / "a_folder"));
}

}  // namespace
}  // namespace obsverify
