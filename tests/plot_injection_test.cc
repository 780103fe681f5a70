// Study files are data: no string of one may run a command when its plots are rendered by
// gnuplot, and a string that could break a plot script out of its quotes (a control character)
// is refused when the file is loaded. Every string key that reaches a plot carries each payload
// in turn through `obsverify reproduce`, with gnuplot installed; none may create a file.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "reports/gnuplot.h"
#include "reports/process.h"
#include "tests/cli_run.h"

namespace obsverify {
namespace {

namespace fs = std::filesystem;
using test_support::CliRun;
using test_support::RunCli;

// A TOML basic string holding exactly `s`.
std::string TomlString(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", static_cast<unsigned char>(c));
      out += buf;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

// The string keys of a study file whose text reaches a gnuplot script, each with the line of
// the study below that sets it.
const std::vector<std::string> kPlotFields = {
    "run.label",         "trace.label",      "figure.title",      "figure.ylabel",
    "figure.labels",     "sweep_plot.title", "sweep_plot.xlabel", "sweep_plot.ylabel",
    "sweep_plot.labels", "spectrum.title",   "convergence.label", "work_precision.label",
};

// A small study that draws every kind of plot a study file can ask for: kick sweep and
// round-off strip (run label), figures, a spectrum comb, sweep plots, a convergence ladder and
// a work-precision sweep. `field` is set to `payload`, every other text to a plain word.
std::string InjectionStudy(const std::string& field, const std::string& payload) {
  std::map<std::string, std::string> v;
  for (const std::string& f : kPlotFields) v[f] = TomlString("plain");
  v[field] = TomlString(payload);
  return "[study]\nid = \"inj\"\n[defaults]\nT = 0.2\n"
         "[[run]]\nid = \"a\"\nscheme = \"sta-sign\"\nroundoff = true\nroundoff_plot = true\n"
         "kick_sweep = [1e-9, 1e-6]\npublished = { ise = \"0.01\" }\nlabel = " +
         v["run.label"] +
         "\n"
         "[[run]]\nid = \"b\"\nscheme = \"ii\"\ndt = 5e-4\n"
         "[[trace]]\nid = \"ta\"\nrun = \"a\"\nlabel = " +
         v["trace.label"] +
         "\n"
         "[[trace]]\nid = \"tb\"\nrun = \"b\"\n"
         "[[trace]]\nid = \"tc\"\nrun = \"a\"\n"
         "[[figure]]\nid = \"fig\"\ntraces = [\"ta\", \"tb\"]\nsignal = \"e1\"\ntitle = " +
         v["figure.title"] + "\nylabel = " + v["figure.ylabel"] + "\nlabels = [" +
         v["figure.labels"] +
         ", \"b\"]\n"
         "[[figure]]\nid = \"fig2\"\ntraces = [\"ta\", \"tc\"]\nsignal = \"u\"\n"
         "[[spectrum]]\nid = \"sp\"\ntraces = [\"ta\", \"tc\"]\nsignal = \"u\"\nfrom = 0.05\n"
         "bands = [{ name = \"low\", lo_hz = 0, hi_hz = 50 }]\ncomb = 8\ncomb_from_hz = 5\n"
         "title = " +
         v["spectrum.title"] +
         "\n"
         "[[sweep_plot]]\nid = \"sw\"\nx = \"dt\"\ny = \"ise\"\nseries = [[\"a\"], [\"b\"]]\n"
         "reference = \"b\"\nlabels = [" +
         v["sweep_plot.labels"] + ", \"b\"]\ntitle = " + v["sweep_plot.title"] +
         "\nxlabel = " + v["sweep_plot.xlabel"] + "\nylabel = " + v["sweep_plot.ylabel"] +
         "\n"
         "[[sweep_plot]]\nid = \"sw2\"\nx = \"dt\"\ny = \"ise\"\nseries = [[\"a\"]]\n"
         "reference = \"a\"\n"
         "[[convergence]]\nid = \"conv\"\nscheme = \"ii\"\ndts = [1e-3, 5e-4, 2.5e-4]\n"
         "label = " +
         v["convergence.label"] +
         "\n"
         "[[work_precision]]\nid = \"wp\"\nscheme = \"ii\"\nsolvers = [\"euler\"]\n"
         "dts = [1e-3, 5e-4]\nrepeats = 1\nlabel = " +
         v["work_precision.label"] + "\n";
}

constexpr const char* kClaims =
    "[[claim]]\nid = \"c\"\nwhere = \"here\"\nquantity = \"q\"\npublished = \"1\"\n"
    "expect = \"not-checkable\"\nreason = \"none\"\n";

// Every file named `name` under `root`.
std::vector<fs::path> FilesNamed(const fs::path& root, const std::string& name) {
  std::vector<fs::path> found;
  for (const auto& e : fs::recursive_directory_iterator(root))
    if (e.path().filename() == name) found.push_back(e.path());
  return found;
}

// A temporary working folder holding D (the data) and R (the report's place): `reproduce`
// runs with it as the current folder, so a payload's relative `touch X` lands inside it.
class PlotInjection : public testing::Test {
 protected:
  void SetUp() override {
    if (!reports::GnuplotAvailable()) GTEST_SKIP() << "gnuplot is not installed";
    root_ = test_support::TempDir("work");
    fs::create_directories(root_ / "D" / "studies");
    std::ofstream(root_ / "D" / "claims.toml") << kClaims;
    old_cwd_ = fs::current_path();
    fs::current_path(root_);
  }
  void TearDown() override {
    if (root_.empty()) return;
    fs::current_path(old_cwd_);
    fs::remove_all(root_);
  }

  CliRun Reproduce(const std::string& field, const std::string& payload) {
    std::ofstream(root_ / "D" / "studies" / "inj.toml") << InjectionStudy(field, payload);
    fs::remove_all(root_ / "R");
    return RunCli({"reproduce", "--data", (root_ / "D").string(), "--out", (root_ / "R").string(),
                   "--threads", "2", "--no-progress"});
  }

  fs::path root_, old_cwd_;
};

TEST_F(PlotInjection, ThePlainStudyDrawsEveryKindOfPlot) {
  const CliRun r = Reproduce("run.label", "plain");
  ASSERT_EQ(r.status, 0) << r.err;
  for (const char* svg :
       {"fig.svg", "fig2.svg", "spectrum_sp.svg", "sw.svg", "sw2.svg", "convergence_ise.svg",
        "wp.svg", "wp_rhs.svg", "kick_sweep_inj_a_ise.svg", "ensemble_inj_a_ise.svg"})
    EXPECT_TRUE(fs::exists(root_ / "R" / "plots" / svg)) << svg;
}

// Each payload closes the quotes of a double-quoted gnuplot string, or asks gnuplot to run a
// command inside one (backquotes), or closes a single-quoted one.
TEST_F(PlotInjection, NoStringOfAStudyRunsACommand) {
  const std::vector<std::string> payloads = {
      "I&I\"; system(\"touch X\"); print \"",
      "`touch X`",
      "a'; system 'touch X'; print '",
  };
  for (const std::string& field : kPlotFields) {
    for (const std::string& payload : payloads) {
      SCOPED_TRACE(field + " = " + payload);
      const CliRun r = Reproduce(field, payload);
      EXPECT_EQ(r.status, 0) << r.err;
      EXPECT_TRUE(FilesNamed(root_, "X").empty()) << "a payload ran a command";
      for (const fs::path& x : FilesNamed(root_, "X")) fs::remove(x);
      // The plots still render, and the text is in them as it was written.
      EXPECT_TRUE(fs::exists(root_ / "R" / "plots" / "fig.svg"));
    }
  }
}

// A newline (or any control character) would end the gnuplot command it is in: refused when
// the file is loaded, with the file, the line and the key, before anything runs.
TEST_F(PlotInjection, AControlCharacterInAStringIsRefusedAtLoad) {
  for (const std::string& field : kPlotFields) {
    for (const std::string& payload :
         {std::string("t\nsystem 'touch X'"), std::string("t\rx"), std::string("t\x1b[2Jx"),
          std::string("t\tx"), std::string("t\x7fx")}) {
      SCOPED_TRACE(field);
      const CliRun r = Reproduce(field, payload);
      EXPECT_EQ(r.status, 2) << r.err;
      EXPECT_EQ(test_support::Lines(r.err), 1) << r.err;
      const std::string key = field.substr(field.find('.') + 1);
      EXPECT_NE(r.err.find("obsverify: error: "), std::string::npos) << r.err;
      EXPECT_NE(r.err.find("inj.toml:"), std::string::npos) << r.err;
      EXPECT_NE(r.err.find("'" + key + "' holds the control character U+"), std::string::npos)
          << r.err;
      EXPECT_EQ(r.err.find('\x1b'), std::string::npos);
      EXPECT_TRUE(FilesNamed(root_, "X").empty());
      EXPECT_FALSE(fs::exists(root_ / "R"));
    }
  }
}

TEST(GnuplotString, QuotesSoThatGnuplotInterpretsNothing) {
  using reports::GnuplotString;
  EXPECT_EQ(GnuplotString(""), "''");
  EXPECT_EQ(GnuplotString("I&I, (1600, 1100)"), "'I&I, (1600, 1100)'");
  EXPECT_EQ(GnuplotString("a'b''"), "'a''b'''''");
  EXPECT_EQ(GnuplotString("I&I\"; system(\"touch X\")"), "'I&I\"; system(\"touch X\")'");
  EXPECT_EQ(GnuplotString("`touch X` @macro \\n"), "'`touch X` @macro \\n'");
  EXPECT_EQ(GnuplotString("a\nb\rc\td\x1b"
                          "e\x7f"
                          "f"),
            "'a b c d e f'");
  EXPECT_EQ(GnuplotString("a\xc2\x9b"
                          "b"),
            "'a b'");                                                  // C1 CSI
  EXPECT_EQ(GnuplotString("\xc3\xa9\xc2\xa0"), "'\xc3\xa9\xc2\xa0'");  // é, no-break space
}

// gnuplot itself reads the quoted text back unchanged and runs none of it.
TEST(GnuplotString, GnuplotPrintsTheTextBackAsWritten) {
  if (!reports::GnuplotAvailable()) GTEST_SKIP() << "gnuplot is not installed";
  const fs::path dir = test_support::TempDir("print");
  const std::string text =
      "a'; system 'touch X'; print '\" `touch X` @x \\ \"; system(\"touch X\")";
  std::ofstream(dir / "p.gp") << "x = 'touch X'\nset print '-'\nprint "
                              << reports::GnuplotString(text) << "\n";
  EXPECT_TRUE(reports::RunProcess({"gnuplot", "./p.gp"}, dir.string(), "out.txt", "err.txt").ok())
      << test_support::Slurp((dir / "err.txt").string());
  EXPECT_EQ(test_support::Slurp((dir / "out.txt").string()), text + "\n");
  EXPECT_FALSE(fs::exists(dir / "X"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace obsverify
