// The progress line (studies/progress.h): its text with a fake clock and sink, and the CLI's
// rule: shown on a terminal (a pseudo-terminal here), silent on a pipe or with --no-progress,
// never on stdout.
#include "studies/progress.h"

#include <gtest/gtest.h>
#include <pty.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>
#include <string>
#include <vector>

#include "tests/cli_run.h"

namespace obsverify {
namespace {

struct Fake {
  double now = 0;
  std::vector<std::string> out;
};

TEST(ProgressLine, FormatsDoneTotalAndTimeLeft) {
  EXPECT_EQ(ProgressLine::Format("map a", 0, 10, 0), "obsverify: map a 0/10");
  EXPECT_EQ(ProgressLine::Format("map a", 2, 10, 1.0), "obsverify: map a 2/10, about 4 s left");
  EXPECT_EQ(ProgressLine::Format("x", 1, 4, 50), "obsverify: x 1/4, about 2 min 30 s left");
  EXPECT_EQ(ProgressLine::Format("x", 10, 10, 7), "obsverify: x 10/10");
}

TEST(ProgressLine, RedrawsInPlaceRateLimitedAndClears) {
  Fake f;
  {
    ProgressLine p(
        "sims", 4, [&](std::string_view s) { f.out.emplace_back(s); }, [&] { return f.now; }, 1.0);
    f.now = 1;
    p.Done(1);  // first draw
    f.now = 1.5;
    p.Done(2);  // within the interval: skipped
    f.now = 2;
    p.Done(3);
    f.now = 2.1;
    p.Done(4);  // the last job is always drawn
    p.Finish();
    p.Finish();  // idempotent
  }
  ASSERT_EQ(f.out.size(), 4u);
  EXPECT_EQ(f.out[0], "\robsverify: sims 1/4, about 3 s left");
  EXPECT_EQ(f.out[1], "\robsverify: sims 3/4, about 1 s left");
  // Shorter than the line before: blanks cover the rest.
  std::string last = "\robsverify: sims 4/4", clear = "\r";
  last.append(f.out[1].size() - last.size(), ' ');
  clear.append(last.find_last_not_of(' '), ' ').push_back('\r');  // the last text's width
  EXPECT_EQ(f.out[2], last);
  EXPECT_EQ(f.out[3], clear);
}

TEST(ProgressLine, DisabledWritesNothing) {
  ProgressLine p = ProgressLine::OnStderr("x", 3, false);
  EXPECT_FALSE(p.enabled());
  EXPECT_FALSE(static_cast<bool>(p.Callback()));
  p.Done(1);
  p.Finish();
}

// Runs the binary with stderr on a pseudo-terminal and stdout on a file.
struct TtyRun {
  int status = -1;
  std::string out, err;
};

TtyRun RunOnTty(std::vector<std::string> args) {
  int master = -1, slave = -1;
  TtyRun r;
  if (openpty(&master, &slave, nullptr, nullptr, nullptr) != 0) return r;
  const std::string out = test_support::TempPath("tty.out");
  args.insert(args.begin(), OBSVERIFY_BINARY);
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t pid = fork();
  if (pid == 0) {
    const int o = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int in = ::open("/dev/null", O_RDONLY);
    ::dup2(in, 0);
    ::dup2(o, 1);
    ::dup2(slave, 2);
    ::close(master);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  ::close(slave);
  char buf[4096];
  for (ssize_t n; (n = ::read(master, buf, sizeof buf)) > 0;) r.err.append(buf, n);
  int raw = 0;
  ::waitpid(pid, &raw, 0);
  ::close(master);
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  r.out = test_support::Slurp(out);
  std::filesystem::remove(out);
  return r;
}

constexpr const char* kMap = R"([study]
id = "m"

[[map]]
id = "a"
scheme = "sta-bl"
T = 1
x = { key = "kp", values = [1600, 2500] }
y = { key = "kv", values = [100, 1100] }
)";

TEST(ProgressCli, ShownOnATerminalOnlyAndNeverOnStdout) {
  const std::string path = test_support::TempPath("m.toml");
  std::ofstream(path) << kMap;
  const auto pipe = test_support::RunCli({"map", path, "--json"});
  ASSERT_EQ(pipe.status, 0) << pipe.err;
  EXPECT_EQ(pipe.err, "");
  const TtyRun tty = RunOnTty({"map", path, "--json"});
  ASSERT_EQ(tty.status, 0) << tty.err;
  EXPECT_NE(tty.err.find("\robsverify: map a 4/4"), std::string::npos) << tty.err;
  EXPECT_EQ(tty.err.back(), '\r');  // cleared at the end
  EXPECT_EQ(tty.out, pipe.out);     // stdout is the same
  const TtyRun quiet = RunOnTty({"map", path, "--json", "--no-progress"});
  ASSERT_EQ(quiet.status, 0);
  EXPECT_EQ(quiet.err, "");
  EXPECT_EQ(quiet.out, pipe.out);
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace obsverify
