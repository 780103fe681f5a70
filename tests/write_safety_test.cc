// What the tool writes, tried as a full disk, a FIFO, a long name, a signal and a restrictive
// mode would try it (docs/cli.md §2, §7, §20): single files are replaced in one step or
// not at all and keep their mode, a failed write to stdout is an I/O error, a trajectory is
// bounded in size and stops at its first failed write, and a signal leaves no temporary file
// and no progress line behind.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <poll.h>
#include <pty.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "tests/cli_run.h"

namespace obsverify {
namespace {

namespace fs = std::filesystem;
using test_support::CliRun;
using test_support::Lines;
using test_support::RunCli;
using test_support::Slurp;
using test_support::TempDir;
using test_support::TempPath;

// How a child is started: its stdout (a file name, "/dev/full"), a limit on the size of any file
// it writes (RLIMIT_FSIZE with SIGXFSZ ignored: a write past it fails with EFBIG, as on a full
// disk), and stderr on a pseudo-terminal.
struct Child {
  std::string out = "/dev/null";
  rlim_t max_file_bytes = RLIM_INFINITY;
  bool pty = false;
};

struct Started {
  pid_t pid = -1;
  int pty_master = -1;
  std::string err_path;
};

Started Start(const std::vector<std::string>& args, const Child& how) {
  std::vector<std::string> storage{OBSVERIFY_BINARY};
  storage.insert(storage.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : storage) argv.push_back(a.data());
  argv.push_back(nullptr);
  Started s;
  s.err_path = TempPath("child.err");
  int master = -1, slave = -1;
  if (how.pty && ::openpty(&master, &slave, nullptr, nullptr, nullptr) != 0) return s;
  s.pid = ::fork();
  if (s.pid == 0) {
    const int in = ::open("/dev/null", O_RDONLY);
    const int o = ::open(how.out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int e = how.pty ? slave : ::open(s.err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (in < 0 || o < 0 || e < 0) ::_exit(127);
    ::dup2(in, 0);
    ::dup2(o, 1);
    ::dup2(e, 2);
    if (how.max_file_bytes != RLIM_INFINITY) {
      ::signal(SIGXFSZ, SIG_IGN);  // an ignored signal stays ignored across execv
      const rlimit limit{how.max_file_bytes, how.max_file_bytes};
      ::setrlimit(RLIMIT_FSIZE, &limit);
    }
    ::alarm(300);  // a hung child ends the test rather than the suite
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  if (how.pty) {
    ::close(slave);
    s.pty_master = master;
  }
  return s;
}

// Waits for the child: the exit status, or -signal when a signal ended it.
int Wait(pid_t pid) {
  int raw = 0;
  if (::waitpid(pid, &raw, 0) != pid) return -1000;
  return WIFEXITED(raw) ? WEXITSTATUS(raw) : -WTERMSIG(raw);
}

CliRun RunChild(const std::vector<std::string>& args, const Child& how) {
  const Started s = Start(args, how);
  CliRun r;
  r.status = Wait(s.pid);
  r.timed_out = r.status == -SIGALRM;
  r.err = Slurp(s.err_path);
  fs::remove(s.err_path);
  return r;
}

mode_t Mode(const fs::path& p) {
  struct stat st;
  return ::stat(p.c_str(), &st) == 0 ? (st.st_mode & 07777) : 0;
}

std::vector<std::string> Names(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

// simulate sta-sign on a grid of `dt` up to `T`.
std::vector<std::string> Simulate(const std::string& T = "0.1", const std::string& dt = "1e-3") {
  return {"simulate", "--scheme", "sta-sign", "--kp", "1600", "--kv", "1100",
          "--L",      "20",       "--dt",     dt,     "--T",  T};
}

std::vector<std::string> With(std::vector<std::string> a, const std::vector<std::string>& more) {
  a.insert(a.end(), more.begin(), more.end());
  return a;
}

// A study with one small map (2 x 2 exact runs of 2 s), or a long one for the signal tests.
std::string MapStudy(const fs::path& dir, bool long_map = false) {
  const fs::path path = dir / "maps.toml";
  std::ofstream(path) << "[study]\nid = \"m\"\n\n[defaults]\nT = " << (long_map ? 200 : 2)
                      << "\nL = 20\ndt = 1e-4\n\n[[map]]\nid = \"a\"\nscheme = \"sta-sign\"\n"
                      << "x = { key = \"kp\", linspace = [1000, 2000, " << (long_map ? 40 : 2)
                      << "] }\ny = { key = \"kv\", values = [100, 1100] }\nmetric = \"ise\"\n";
  return path.string();
}

// A data folder with one derived study and its claim: verify and reproduce in a moment.
fs::path SmallData() {
  const fs::path dir = TempDir("data");
  fs::create_directories(dir / "studies");
  std::ofstream(dir / "studies" / "s.toml")
      << "[study]\nid = \"s\"\n[[derived]]\nid = \"z\"\nformula = \"poles.zeta\"\n"
         "args = { kp = 1600, kv = 1100 }\n";
  std::ofstream(dir / "claims.toml")
      << "[[claim]]\nid = \"z\"\nwhere = \"Section 3\"\nquantity = \"zeta\"\n"
         "published = \"13.7\"\nref = \"s/z\"\nexpect = \"reproduce\"\nreason = \"test\"\n";
  return dir;
}

// map --csv --------------------------------------------------------------------------------

TEST(WriteSafety, MapCsvRefusesAFifoBeforeTheRun) {
  const fs::path dir = TempDir("fifo");
  const fs::path fifo = dir / "f.csv";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0644), 0);
  const CliRun r = RunCli({"map", MapStudy(dir), "--csv", fifo.string()}, "fifo", 120);
  EXPECT_FALSE(r.timed_out) << "map --csv opened the FIFO and waited for a reader";
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_EQ(Lines(r.err), 1) << r.err;
  EXPECT_EQ(r.err,
            "obsverify: I/O error: cannot write " + fifo.string() + ": it is not a regular file\n");
  EXPECT_TRUE(fs::is_fifo(fifo));
}

TEST(WriteSafety, MapCsvOnAFullDiskKeepsTheOldFile) {
  const fs::path dir = TempDir("full");
  const fs::path csv = dir / "points.csv";
  const std::string old(5000, 'x');
  std::ofstream(csv) << old;
  // Room for 250 bytes per file: the error line fits, the new table (330 bytes) does not.
  const CliRun r = RunChild({"map", MapStudy(dir), "--csv", csv.string()}, {.max_file_bytes = 250});
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_EQ(r.err, "obsverify: I/O error: cannot write " + csv.string() + ": File too large\n");
  EXPECT_EQ(Slurp(csv), old);
  EXPECT_EQ(Names(dir), (std::vector<std::string>{"maps.toml", "points.csv"}));
}

// stdout -----------------------------------------------------------------------------------

TEST(WriteSafety, AFailedWriteToStdoutIsAnIoError) {
  const fs::path data = SmallData();
  const fs::path dir = TempDir("stdout");
  const std::string study = MapStudy(dir);
  const std::vector<std::vector<std::string>> commands = {
      Simulate(),
      {"poles", "--kp", "1600", "--kv", "1100"},
      {"study", (data / "studies" / "s.toml").string()},
      {"verify", "--data", data.string()},
      {"map", study},
      {"reproduce", "--data", data.string(), "--out", (dir / "report").string()},
      {"simulate", "--help"},
  };
  for (const auto& command : commands) {
    for (const bool json : {false, true}) {
      if (json && command.back() == "--help") continue;
      const auto args = json ? With(command, {"--json"}) : command;
      const CliRun r = RunChild(args, {.out = "/dev/full"});
      EXPECT_EQ(r.status, 1) << args[0] << (json ? " --json" : "") << ": " << r.err;
      EXPECT_EQ(r.err,
                "obsverify: I/O error: cannot write standard output: No space left on device\n")
          << args[0] << (json ? " --json" : "");
    }
  }
}

TEST(WriteSafety, StdoutToAFullFileIsNotAnEmptySuccess) {
  const fs::path data = SmallData();
  const fs::path out = TempDir("out") / "out.json";
  const CliRun r = RunChild({"verify", "--data", data.string(), "--json"},
                            {.out = out.string(), .max_file_bytes = 100});
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_EQ(r.err, "obsverify: I/O error: cannot write standard output: File too large\n");
}

// --trajectory -----------------------------------------------------------------------------

TEST(WriteSafety, TrajectoryAboveTheLimitIsRefusedBeforeTheRun) {
  const fs::path dir = TempDir("limit");
  const fs::path file = dir / "t.csv";
  // 2e7 rows: about 5 GB, over the default 2 GiB. The size limit is a safety net for a tool
  // that would start writing.
  const auto big = With(Simulate("2e4"), {"--trajectory", file.string()});
  const CliRun r = RunChild(big, {.max_file_bytes = 1 << 20});
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_EQ(r.err,
            "obsverify: error: --trajectory: the recording would take about 4.66 GiB, over the "
            "limit of 2147483648 bytes (2 GiB); raise it with --max-trajectory-bytes, or thin "
            "the rows with --every\n");
  // The option sets the limit, --every thins below it: 1e5 rows are over 30000 bytes, 101 rows
  // (at most 25250 bytes) are not.
  const std::vector<std::string> limited =
      With(Simulate("100"), {"--trajectory", file.string(), "--max-trajectory-bytes", "30000"});
  const CliRun small = RunChild(limited, {});
  EXPECT_EQ(small.status, 2) << small.err;
  EXPECT_NE(small.err.find("over the limit of 30000 bytes"), std::string::npos) << small.err;
  EXPECT_EQ(Names(dir), std::vector<std::string>{});
  const CliRun thinned = RunChild(With(limited, {"--every", "1"}), {});
  EXPECT_EQ(thinned.status, 0) << thinned.err;
  EXPECT_EQ(Lines(Slurp(file)), 102);  // the header and t = 0, 1, ..., 100
}

TEST(WriteSafety, TrajectoryOverTheLimitDuringAnAdaptiveRunStops) {
  const fs::path dir = TempDir("adaptive");
  const fs::path file = dir / "t.csv";
  const CliRun r =
      RunChild({"simulate", "--scheme", "ii", "--kp", "1600", "--kv", "1100", "--solver", "dopri5",
                "--T", "2", "--trajectory", file.string(), "--max-trajectory-bytes", "20000"},
               {});
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_EQ(Lines(r.err), 1) << r.err;
  EXPECT_EQ(r.err,
            "obsverify: error: --trajectory: the recording grew past the limit of 20000 bytes "
            "(19.5 KiB); raise it with --max-trajectory-bytes, or thin the rows with --every\n");
  EXPECT_EQ(Names(dir), std::vector<std::string>{});
}

TEST(WriteSafety, TrajectoryStopsAtTheFirstFailedWrite) {
  const fs::path dir = TempDir("efbig");
  const fs::path file = dir / "t.csv";
  std::ofstream(file) << "keep\n";
  const CliRun r =
      RunChild(With(Simulate("100", "1e-4"), {"--trajectory", file.string(), "--json"}),
               {.max_file_bytes = 1 << 20});
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_EQ(r.err, "obsverify: I/O error: --trajectory: cannot write " + file.string() +
                       ": File too large\n");
  EXPECT_EQ(Slurp(file), "keep\n");
  EXPECT_EQ(Names(dir), std::vector<std::string>{"t.csv"});
}

// Waits (up to a minute) until `dir` holds a file whose name starts with `prefix`.
bool AppearsIn(const fs::path& dir, const std::string& prefix) {
  for (int i = 0; i < 6000; ++i) {
    for (const std::string& n : Names(dir))
      if (n.starts_with(prefix) && fs::file_size(dir / n) > 0) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return false;
}

TEST(WriteSafety, ASignalRemovesTheTemporaryTrajectoryFile) {
  for (const int sig : {SIGTERM, SIGINT}) {
    const fs::path dir = TempDir("signal");
    const fs::path file = dir / "t.csv";
    std::ofstream(file) << "keep\n";
    // 1e8 rows: minutes of writing, far more than the test waits.
    const Started s = Start(With(Simulate("1e4", "1e-4"),
                                 {"--trajectory", file.string(), "--max-trajectory-bytes", "1e12"}),
                            {.max_file_bytes = 1ull << 30});
    ASSERT_TRUE(AppearsIn(dir, ".t.csv.")) << Slurp(s.err_path);
    ::kill(s.pid, sig);
    EXPECT_EQ(Wait(s.pid), -sig);
    EXPECT_EQ(Names(dir), std::vector<std::string>{"t.csv"}) << "signal " << sig;
    EXPECT_EQ(Slurp(file), "keep\n");
    fs::remove(s.err_path);
  }
}

// Modes and long names ---------------------------------------------------------------------

TEST(WriteSafety, EveryWriterKeepsTheModeOfTheFileItReplaces) {
  const fs::path dir = TempDir("mode");
  const std::string study = MapStudy(dir);
  const std::vector<std::pair<std::string, std::vector<std::string>>> writers = {
      {"trajectory.csv", With(Simulate(), {"--trajectory", (dir / "trajectory.csv").string()})},
      {"map.csv", {"map", study, "--csv", (dir / "map.csv").string()}},
      {"rig.csv",
       {"rig-synth", "--experiment", "tracking", "--T", "1", "--out", (dir / "rig.csv").string()}},
  };
  for (const auto& [name, args] : writers) {
    std::ofstream(dir / name) << "old\n";
    ASSERT_EQ(::chmod((dir / name).c_str(), 0600), 0);
    const CliRun r = RunCli(args, "mode");
    ASSERT_EQ(r.status, 0) << name << ": " << r.err;
    EXPECT_NE(Slurp(dir / name), "old\n") << name;
    EXPECT_EQ(Mode(dir / name), 0600u) << name;
  }
}

TEST(WriteSafety, AFileNameOfNameMaxCharactersIsWritten) {
  const fs::path dir = TempDir("long");
  const std::string study = MapStudy(dir);
  const std::string stem(251, 'n');
  const std::vector<std::pair<std::string, std::vector<std::string>>> writers = {
      {"t", With(Simulate(), {"--trajectory"})},
      {"m", {"map", study, "--csv"}},
      {"r", {"rig-synth", "--experiment", "tracking", "--T", "1", "--out"}},
  };
  for (const auto& [tag, args] : writers) {
    const fs::path file = dir / (tag + stem.substr(1) + ".csv");
    ASSERT_EQ(file.filename().string().size(), 255u);
    const CliRun r = RunCli(With(args, {file.string()}), "long");
    EXPECT_EQ(r.status, 0) << tag << ": " << r.err;
    EXPECT_TRUE(fs::is_regular_file(file)) << tag;
  }
  EXPECT_EQ(Names(dir).size(), 4u);  // the study and the three files: no temporary left
}

// The progress line -------------------------------------------------------------------------

// Everything the child writes to the terminal until it exits.
std::string ReadAll(int fd, const std::function<void(const std::string&)>& on_data) {
  std::string text;
  char buf[4096];
  for (;;) {
    pollfd p{fd, POLLIN, 0};
    if (::poll(&p, 1, 60000) <= 0) break;
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n <= 0) break;  // EIO once the child is gone
    text.append(buf, static_cast<std::size_t>(n));
    on_data(text);
  }
  return text;
}

TEST(WriteSafety, ASignalErasesTheProgressLine) {
  const fs::path dir = TempDir("progress");
  const Started s = Start({"map", MapStudy(dir, /*long_map=*/true)}, {.pty = true});
  ASSERT_GE(s.pty_master, 0);
  bool sent = false;
  const std::string text = ReadAll(s.pty_master, [&](const std::string& t) {
    if (!sent && t.find("obsverify: map a ") != std::string::npos) {
      ::kill(s.pid, SIGINT);
      sent = true;
    }
  });
  ::close(s.pty_master);
  EXPECT_EQ(Wait(s.pid), -SIGINT);
  ASSERT_TRUE(sent) << text;
  // The last thing on the line: blanks over the progress text, the cursor back at its start.
  const std::size_t cr = text.find_last_of('\r', text.size() - 2);
  ASSERT_NE(cr, std::string::npos) << text;
  const std::string tail = text.substr(cr + 1);
  EXPECT_TRUE(!tail.empty() && tail.back() == '\r' &&
              tail.find_first_not_of(' ') == tail.size() - 1)
      << "left on the terminal: '" << tail << "' after " << ::testing::PrintToString(text);
}

// docs/cli.md -----------------------------------------------------------------------------

// The keys of `verify --json`'s summary are the ones docs/cli.md §13 lists.
TEST(WriteSafety, VerifySummaryKeysAreTheDocumentedOnes) {
  const std::string doc = Slurp(std::string(OBSVERIFY_SOURCE_DIR) + "/docs/cli.md");
  const std::size_t at = doc.find("## 13. `verify`");
  ASSERT_NE(at, std::string::npos);
  const std::string section = doc.substr(at, doc.find("## 14.", at) - at);
  std::smatch m;
  ASSERT_TRUE(std::regex_search(section, m, std::regex(R"(`summary` \(`([^)]*)`\))"))) << section;
  std::set<std::string> documented;
  std::string list = m[1];
  list.erase(std::remove(list.begin(), list.end(), '\n'), list.end());
  std::istringstream in(list);
  for (std::string key; std::getline(in, key, ',');) {
    key.erase(0, key.find_first_not_of(" `"));
    key.erase(key.find_last_not_of(" `") + 1);
    documented.insert(key);
  }
  const CliRun r = RunCli({"verify", "--data", SmallData().string(), "--json"}, "summary");
  ASSERT_EQ(r.status, 0) << r.err;
  std::set<std::string> emitted;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  ASSERT_TRUE(j.contains("summary")) << r.out;
  for (const auto& [key, value] : j["summary"].items()) emitted.insert(key);
  EXPECT_EQ(emitted, documented);
}

}  // namespace
}  // namespace obsverify
