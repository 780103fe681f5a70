// The report folder's replacement under hostile or unusual conditions (docs/cli.md §20): a
// symbolic link swapped in for a subfolder between the check and the removal, a second run
// replacing the folder at the same moment, a folder that is a mount point, a name of NAME_MAX
// bytes. The nondeterministic versions (real races) are scripts/stress/report_races.sh.
#include "reports/report_folder.h"

#include <gtest/gtest.h>
#include <limits.h>
#include <sys/file.h>
#include <sys/mount.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <set>
#include <string>

#include "tests/cli_run.h"

namespace obsverify {
namespace {

namespace fs = std::filesystem;
using test_support::CliRun;
using test_support::RunCli;
using test_support::Slurp;
using test_support::TempDir;
using test_support::TinyData;

void Put(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary) << text;
}

std::set<std::string> Tree(const fs::path& dir) {
  std::set<std::string> names;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    names.insert(e.path().lexically_relative(dir).generic_string());
  return names;
}

// A report written through the folder's own interface: report.md and plots/fig1.svg.
void WriteReport(const fs::path& out, const std::string& text) {
  reports::ReportFolder folder(out.string());
  const fs::path stage = folder.CreateStage();
  Put(stage / "report.md", text);
  Put(stage / "plots" / "fig1.svg", "<svg/>\n");
  try {
    folder.Commit(stage);
  } catch (...) {
    reports::ReportFolder::Discard(stage);
    throw;
  }
}

// Installs a hook for the scope of one test.
class Hook {
 public:
  explicit Hook(std::function<void(const fs::path&)> f) { reports::SetReplaceHookForTesting(f); }
  ~Hook() { reports::SetReplaceHookForTesting(nullptr); }
};

CliRun Reproduce(const fs::path& out, const fs::path& data) {
  return RunCli({"reproduce", "--out", out.string(), "--data", data.string()}, "reproduce");
}

// Every file the marker lists is present, and the marker is the final one (not partial).
void ExpectCompleteReport(const fs::path& out) {
  const auto marker =
      nlohmann::json::parse(Slurp((out / reports::kReportMarker).string()), nullptr, false);
  ASSERT_TRUE(marker.is_object()) << out;
  EXPECT_FALSE(marker.contains("partial"));
  ASSERT_TRUE(marker["files"].is_array());
  EXPECT_GE(marker["files"].size(), 3u);
  for (const auto& f : marker["files"])
    EXPECT_TRUE(fs::is_regular_file(out / f.get<std::string>()));
}

TEST(ReportFolder, ALinkSwappedInForASubfolderIsNeverFollowed) {
  const fs::path root = TempDir("root");
  const fs::path out = root / "report", outside = root / "outside";
  WriteReport(out, "old\n");
  Put(outside / "fig1.svg", "someone else's figure\n");
  // Between the last check and the removal, plots/ becomes a link to a folder outside.
  Hook swap([&](const fs::path& target) {
    fs::rename(target / "plots", root / "plots.moved");
    fs::create_directory_symlink(outside, target / "plots");
  });
  try {
    WriteReport(out, "new\n");
  } catch (const reports::OutputError& e) {
    EXPECT_NE(std::string(e.what()).find("plots"), std::string::npos) << e.what();
  }
  EXPECT_EQ(Slurp((outside / "fig1.svg").string()), "someone else's figure\n");
  EXPECT_EQ(Tree(outside), (std::set<std::string>{"fig1.svg"}));
}

// The folder itself replaced by a link between the check and the removal.
TEST(ReportFolder, ALinkSwappedInForTheFolderIsNeverFollowed) {
  const fs::path root = TempDir("root");
  const fs::path out = root / "report", outside = root / "outside";
  WriteReport(out, "old\n");
  Put(outside / "report.md", "someone else's report\n");
  Put(outside / "plots" / "fig1.svg", "someone else's figure\n");
  Hook swap([&](const fs::path& target) {
    fs::rename(target, root / "report.moved");
    fs::create_directory_symlink(outside, target);
  });
  EXPECT_THROW(WriteReport(out, "new\n"), reports::OutputError);
  EXPECT_EQ(Slurp((outside / "report.md").string()), "someone else's report\n");
  EXPECT_EQ(Slurp((outside / "plots" / "fig1.svg").string()), "someone else's figure\n");
}

// Another run that tries to replace the folder meanwhile waits for the lock.
TEST(ReportFolder, TheReplacementHoldsTheLock) {
  const fs::path root = TempDir("root");
  const fs::path out = root / "report";
  WriteReport(out, "old\n");
  int tries = 0;
  Hook check([&](const fs::path&) {
    // Another run's attempt to take the lock now fails: it would wait.
    const int fd = ::open((root / ".report.lock").c_str(), O_RDONLY | O_CLOEXEC);
    ASSERT_GE(fd, 0) << "no lock file beside the folder";
    EXPECT_EQ(::flock(fd, LOCK_EX | LOCK_NB), -1);
    EXPECT_EQ(errno, EWOULDBLOCK);
    ::close(fd);
    ++tries;
  });
  WriteReport(out, "new\n");
  EXPECT_EQ(tries, 1);
  EXPECT_EQ(Slurp((out / "report.md").string()), "new\n");
  EXPECT_EQ(Tree(out), (std::set<std::string>{"report.md", "plots", "plots/fig1.svg",
                                              reports::kReportMarker}));
}

// A user's file appearing in the old report while it is replaced is left where it is.
TEST(ReportFolder, AFileAddedDuringTheReplacementIsKept) {
  const fs::path root = TempDir("root");
  const fs::path out = root / "report";
  WriteReport(out, "old\n");
  Hook add([&](const fs::path& target) { Put(target / "plots" / "mine.svg", "mine\n"); });
  try {
    WriteReport(out, "new\n");
  } catch (const reports::OutputError& e) {
    EXPECT_NE(std::string(e.what()).find("left"), std::string::npos) << e.what();
  }
  bool kept = false;
  for (const auto& e : fs::recursive_directory_iterator(root))
    if (e.path().filename() == "mine.svg") kept = Slurp(e.path().string()) == "mine\n";
  EXPECT_TRUE(kept);
}

// Mounts a tmpfs for one test (root only) and unmounts it afterwards.
class TmpfsMount {
 public:
  explicit TmpfsMount(const fs::path& dir) : dir_(dir) {
    fs::create_directories(dir);
    mounted_ = ::geteuid() == 0 && ::mount("tmpfs", dir.c_str(), "tmpfs", 0, "size=16m") == 0;
  }
  ~TmpfsMount() {
    if (mounted_) ::umount2(dir_.c_str(), MNT_DETACH);
  }
  bool mounted() const { return mounted_; }

 private:
  fs::path dir_;
  bool mounted_ = false;
};

TEST(ReportFolder, AMountPointIsReplacedFileByFile) {
  const fs::path root = TempDir("root");
  const fs::path data = TinyData(root), out = root / "mnt";
  TmpfsMount mount(out);
  if (!mount.mounted()) GTEST_SKIP() << "needs root and a tmpfs mount";
  struct stat before {};
  ASSERT_EQ(::stat(out.c_str(), &before), 0);
  // An empty mount point, then its own report replaced, then a run through the API.
  for (int run = 0; run < 2; ++run) {
    const CliRun r = Reproduce(out, data);
    ASSERT_EQ(r.status, 0) << r.err;
    ExpectCompleteReport(out);
  }
  WriteReport(out, "api\n");
  EXPECT_EQ(Slurp((out / "report.md").string()), "api\n");
  EXPECT_EQ(Tree(out), (std::set<std::string>{"report.md", "plots", "plots/fig1.svg",
                                              reports::kReportMarker}));
  struct stat after {};
  ASSERT_EQ(::stat(out.c_str(), &after), 0);
  EXPECT_EQ(after.st_dev, before.st_dev);  // still the mounted file system
  EXPECT_EQ(after.st_ino, before.st_ino);
  // A user's file on the mount point still refuses the replacement, and stays.
  Put(out / "notes.txt", "mine\n");
  EXPECT_EQ(Reproduce(out, data).status, 1);
  EXPECT_EQ(Slurp((out / "notes.txt").string()), "mine\n");
  EXPECT_EQ(Slurp((out / "report.md").string()), "api\n");
}

TEST(ReportFolder, ANameOfNameMaxBytesIsWrittenAndReplaced) {
  const fs::path root = TempDir("root");
  const fs::path data = TinyData(root), out = root / std::string(NAME_MAX, 'r');
  for (int run = 0; run < 2; ++run) {
    const CliRun r = Reproduce(out, data);
    ASSERT_EQ(r.status, 0) << r.err;
    ExpectCompleteReport(out);
  }
  for (const auto& e : fs::directory_iterator(root))
    EXPECT_LE(e.path().filename().string().size(), static_cast<std::size_t>(NAME_MAX));
  // Every name beside it is one of ours: the folder, its lock file, the data.
  EXPECT_EQ(std::distance(fs::directory_iterator(root), fs::directory_iterator()), 3);
}

}  // namespace
}  // namespace obsverify
