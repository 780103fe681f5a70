// The study commands end to end through the binary: verify's JSON shape and exit codes,
// converge's JSON keys, reproduce's files.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "solvers/realisations/arithmetic.h"
#include "tests/cli_run.h"

namespace obsverify {
namespace {

namespace fs = std::filesystem;
using test_support::Lines;
using test_support::RunCli;
using test_support::TempDir;

TEST(VerifyCommand, JsonHasEveryClaimWithAVerdict) {
  const auto r = RunCli({"verify", "--json"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;  // no progress line when stderr is not a terminal
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_TRUE(j.contains("claims"));
  ASSERT_GE(j["claims"].size(), 40u);
  int reproduced = 0, generic = 0, realisation = 0, differs = 0, not_checkable = 0;
  for (const auto& c : j["claims"]) {
    for (const char* k : {"id", "where", "quantity", "published", "measured", "verdict", "note"})
      ASSERT_TRUE(c.contains(k)) << k << " in " << c.dump();
    const std::string v = c["verdict"];
    reproduced += v == "reproduced";
    generic += v == "reproduced-generic";
    realisation += v == "realisation";
    differs += v == "differs";
    not_checkable += v == "not-checkable";
    ASSERT_TRUE(v == "reproduced" || v == "reproduced-generic" || v == "realisation" ||
                v == "differs" || v == "not-checkable")
        << v;
    if (v == "not-checkable") {
      EXPECT_FALSE(c["note"].get<std::string>().empty()) << c["id"];
    }
    if (v != "not-checkable") {
      EXPECT_TRUE(c["measured"].is_number()) << c["id"];
    }
    if (v == "differs" && c["ratio"].is_number()) {
      EXPECT_NE(c["ratio"].get<double>(), 1.0) << c["id"];
    }
  }
  EXPECT_EQ(j["summary"]["total"], j["claims"].size());
  EXPECT_EQ(reproduced + generic + realisation + differs + not_checkable,
            static_cast<int>(j["claims"].size()));
  EXPECT_EQ(j["summary"]["reproduced_generic"], generic);
  EXPECT_EQ(j["summary"]["realisation"], realisation);
  EXPECT_GT(reproduced, 0);
  // The arithmetic reproduces, the I&I figures do not. Each claim is looked up by id and must
  // exist, so renaming one fails here instead of dropping its check.
  std::map<std::string, std::string> verdicts;
  for (const auto& c : j["claims"]) verdicts[c["id"]] = c["verdict"];
  std::map<std::string, std::string> expected{
      {"s3.p2", "reproduced"},
      // -1.45647 printed as -1.455: 1.5 units of the last digit.
      {"s3.p1", "differs"},
      {"s6.levant_ratio", "reproduced"},
      {"t4.5.excess", "reproduced"},
      {"t2.sta.kv100", "reproduced"},
      {"t6.A_ii.ise", "differs"},
      // The exact run sits on eo = 0; the value that survives round-off is the paper's.
      {"t6.A_bl.itae", "reproduced-generic"},
      {"s7.itae_bl", "reproduced-generic"},
      // A mode of the ensemble once the loop has left eo = 0 holds the printed value.
      {"t3.bl.1600.1ms.isc", "realisation"},
      {"t6.A_bl.isc", "realisation"},
      {"t3.bl.2500.1ms.isc", "realisation"},
      // No member and no departure comes within one unit of 5.1414 (the closest: 5.1416).
      {"t6.A_sign.itae", "differs"},
      // The exact run gives 0.029856; the printed 0.03002 is one of the ensemble's modes.
      {"t1.L500", "realisation"},
      // The departure at t_d = 3.385 s (the explain group's closest joint member) reproduces
      // these in every build: the departure members run the pinned plain arithmetic.
      {"t3.sign.1600.1ms.isc", "realisation"},
      {"t6.A_sign.isc", "realisation"}};
  for (const auto& [id, verdict] : expected) {
    ASSERT_TRUE(verdicts.count(id)) << "no claim '" << id << "'";
    EXPECT_EQ(verdicts.at(id), verdict) << id;
  }
}

TEST(VerifyCommand, StrictFailsOnlyOnUnexpectedDifferences) {
  const fs::path dir = TempDir("data");
  fs::create_directories(dir / "studies");
  std::ofstream(dir / "studies" / "s.toml") << R"([study]
id = "s"
[[derived]]
id = "z"
formula = "poles.zeta"
args = { kp = 1600, kv = 1100 }
)";
  auto claims = [&](const char* published, const char* expect) {
    std::ofstream(dir / "claims.toml")
        << "[[claim]]\nid = \"z\"\nwhere = \"Section 3\"\n"
        << "quantity = \"zeta\"\npublished = \"" << published << "\"\nref = \"s/z\"\nexpect = \""
        << expect << "\"\nreason = \"test\"\n";
  };
  claims("13.7", "reproduce");
  EXPECT_EQ(RunCli({"verify", "--strict", "--data", dir.string()}).status, 0);
  claims("20", "reproduce");
  EXPECT_EQ(RunCli({"verify", "--data", dir.string()}).status, 0);
  EXPECT_EQ(RunCli({"verify", "--strict", "--data", dir.string()}).status, 1);
  claims("20", "differ");
  EXPECT_EQ(RunCli({"verify", "--strict", "--data", dir.string()}).status, 0);
  // A claim quoting a number the study disagrees with is a malformed data set.
  std::ofstream(dir / "studies" / "s.toml", std::ios::app) << "published = \"13.9\"\n";
  claims("13.7", "reproduce");
  const auto bad = RunCli({"verify", "--data", dir.string()});
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("quotes"), std::string::npos) << bad.err;
}

// Every *.toml entry of DATA/studies is a study file: one that cannot be one (a symbolic link
// loop, a FIFO, a link to nothing, a folder) is refused with its path and exit 2, by every
// command that reads the folder, never skipped and never waited on.
TEST(StudiesFolder, EntryThatIsNotAStudyFileIsRefusedWithItsPath) {
  struct Case {
    const char* name;
    void (*make)(const fs::path& studies);
    const char* entry;
  };
  const Case cases[] = {
      {"self_loop", [](const fs::path& d) { fs::create_symlink("loop.toml", d / "loop.toml"); },
       "loop.toml"},
      {"two_link_loop",
       [](const fs::path& d) {
         fs::create_symlink("b.toml", d / "a.toml");
         fs::create_symlink("a.toml", d / "b.toml");
       },
       "a.toml"},
      {"fifo", [](const fs::path& d) { ASSERT_EQ(::mkfifo((d / "x.toml").c_str(), 0600), 0); },
       "x.toml"},
      {"dangling_link", [](const fs::path& d) { fs::create_symlink("nowhere.toml", d / "y.toml"); },
       "y.toml"},
      {"folder", [](const fs::path& d) { fs::create_directory(d / "z.toml"); }, "z.toml"},
  };
  for (const Case& c : cases) {
    const fs::path dir = TempDir(std::string("studies_") + c.name);
    fs::create_directories(dir / "studies");
    std::ofstream(dir / "studies" / "s.toml")
        << "[study]\nid = \"s\"\n[[derived]]\nid = \"z\"\nformula = \"poles.zeta\"\n"
        << "args = { kp = 1600, kv = 1100 }\n";
    std::ofstream(dir / "claims.toml")
        << "[[claim]]\nid = \"z\"\nwhere = \"Section 3\"\nquantity = \"zeta\"\n"
        << "published = \"13.7\"\nref = \"s/z\"\nexpect = \"reproduce\"\nreason = \"test\"\n";
    c.make(dir / "studies");
    const std::string entry = (dir / "studies" / c.entry).string();
    const std::vector<std::vector<std::string>> commands = {
        {"verify", "--json", "--data", dir.string()},
        {"reproduce", "--no-progress", "--data", dir.string(), "--out", (dir / "report").string()}};
    for (const std::vector<std::string>& args : commands) {
      const auto r = RunCli(args, std::string("studies_") + c.name, 60);
      EXPECT_EQ(r.status, 2) << c.name << " " << args[0] << ": " << r.err;
      EXPECT_EQ(Lines(r.err), 1) << c.name << " " << args[0] << ": " << r.err;
      EXPECT_EQ(r.err.rfind("obsverify: error: ", 0), 0u) << r.err;
      EXPECT_NE(r.err.find(entry), std::string::npos) << c.name << " " << args[0] << ": " << r.err;
      EXPECT_TRUE(r.out.empty()) << c.name << " " << args[0] << ": " << r.out;
    }
    EXPECT_FALSE(fs::exists(dir / "report"));
  }
}

TEST(ConvergeCommand, JsonKeysAndReferenceNote) {
  const auto r = RunCli({"converge", "--scheme", "ii", "--kp", "1600", "--kv", "1100", "--T", "2",
                         "--dts", "2e-4,1e-4,5e-5", "--json"});
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* k : {"rows", "observed_order", "richardson", "gci", "reference"})
    ASSERT_TRUE(j.contains(k)) << k;
  ASSERT_EQ(j["rows"].size(), 3u);
  EXPECT_GT(j["rows"][0]["h"].get<double>(), j["rows"][2]["h"].get<double>());
  EXPECT_TRUE(j["observed_order"]["ise"]["p"].is_number());
  EXPECT_EQ(j["reference"]["solver"], "cvode-bdf");
  if (!j["reference"]["available"].get<bool>()) {
    EXPECT_NE(j["reference"]["note"].get<std::string>().find("not available"), std::string::npos);
  }
  for (auto bad : std::vector<std::vector<std::string>>{
           {"converge", "--scheme", "ii", "--kp", "1600", "--kv", "1100", "--dts", "1e-3,x"},
           {"converge", "--scheme", "ii", "--kp", "1600", "--kv", "1100", "--dts", "-1e-3"},
           {"converge", "--scheme", "ii", "--kp", "1600", "--kv", "1100", "--threads", "-2"}}) {
    const auto e = RunCli(bad);
    EXPECT_EQ(e.status, 2) << bad.back();
    EXPECT_TRUE(e.out.empty());
  }
}

// converge names its options as every loop command does: --reference is the reference
// trajectory, the reference solver is --reference-solver. A solver name (or none) given to
// --reference is refused with one line that names the new spelling.
TEST(ConvergeCommand, ReferenceIsTheTrajectoryAndTheSolverHasItsOwnOption) {
  const std::vector<std::string> base = {"converge", "--scheme", "ii", "--kp",  "1600",     "--kv",
                                         "1100",     "--T",      "1",  "--dts", "2e-4,1e-4"};
  const auto with = [&](std::vector<std::string> extra) {
    std::vector<std::string> args = base;
    args.insert(args.end(), extra.begin(), extra.end());
    return RunCli(args);
  };
  for (const char* old : {"cvode-bdf", "none", "dopri5"}) {
    const auto e = with({"--reference", old});
    EXPECT_EQ(e.status, 2) << old;
    EXPECT_TRUE(e.out.empty()) << old;
    EXPECT_EQ(e.err,
              "obsverify: error: converge: --reference is the reference trajectory (paper, "
              "multisine); the reference solver is --reference-solver\n")
        << old;
  }
  const auto r = with({"--reference", "multisine", "--reference-solver", "cvode-adams", "--json"});
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["config"]["reference"], "multisine");
  EXPECT_EQ(j["reference"]["solver"], "cvode-adams");
  const auto none = with({"--reference-solver", "none", "--json"});
  ASSERT_EQ(none.status, 0) << none.err;
  const auto jn = nlohmann::json::parse(none.out);
  EXPECT_EQ(jn["config"]["reference"], "paper");
  EXPECT_FALSE(jn["reference"]["available"].get<bool>());
  // The former spelling of the trajectory option is not an option of converge any more.
  const auto t = with({"--trajectory", "multisine"});
  EXPECT_EQ(t.status, 2);
  EXPECT_TRUE(t.out.empty());
}

// The example sweep (examples/gain_sweep.toml) loads and runs: 16 exact b.l. runs, every one ok
// and without an ensemble, in the order of the file.
TEST(StudyCommand, ExampleGainSweepRuns) {
  const std::string file = std::string(OBSVERIFY_SOURCE_DIR) + "/examples/gain_sweep.toml";
  const auto r = RunCli({"study", file, "--json"});
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["studies"].size(), 1u);
  const auto& runs = j["studies"][0]["runs"];
  ASSERT_EQ(runs.size(), 16u);
  EXPECT_EQ(runs[0]["id"], "kp900_kv400");
  EXPECT_EQ(runs[15]["id"], "kp3600_kv1600");
  for (const auto& run : runs) {
    EXPECT_EQ(run["status"], "ok") << run["id"];
    EXPECT_EQ(run["scheme"], "sta-bl") << run["id"];
    EXPECT_FALSE(run.contains("roundoff") && run["roundoff"].is_object()) << run["id"];
  }
}

TEST(RoundoffCommand, Json) {
  const auto r = RunCli({"roundoff",
                         "--scheme",
                         "sta-sign",
                         "--kp",
                         "2500",
                         "--kv",
                         "100",
                         "--L",
                         "20",
                         "--dt",
                         "1e-3",
                         "--T",
                         "3",
                         "--realisations",
                         "plain",
                         "--kicks",
                         "xh2",
                         "--magnitudes",
                         "ulp,1e-14,1e-12",
                         "--departure-points",
                         "0",
                         "--json"});
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  // plain: the mirror of the first kick, then the three kicks.
  EXPECT_EQ(j["members"], 4);
  ASSERT_EQ(j["runs"].size(), 4u);
  EXPECT_EQ(j["runs"][0]["target"], "xh2");
  EXPECT_TRUE(j["sensitive"].get<bool>());
  // The exact run stays on eo = 0 and is outside every mode of the kicked members.
  EXPECT_EQ(j["isc"]["classification"]["exact_mode"], -1);
  for (const std::vector<std::string>& bad :
       std::vector<std::vector<std::string>>{{"--kicks", "xh3"},
                                             {"--realisations", "plain,fast"},
                                             {"--magnitudes", "1e-2"},
                                             {"--magnitudes", "x"}}) {
    std::vector<std::string> args{"roundoff", "--scheme", "sta-sign", "--kp", "2500", "--kv",
                                  "100",      "--L",      "20",       "--dt", "1e-3"};
    args.insert(args.end(), bad.begin(), bad.end());
    const auto e = RunCli(args);
    EXPECT_EQ(e.status, 2) << bad.back();
    EXPECT_TRUE(e.out.empty());
  }
}

// A small data set of the same shape as data/ (the Panel runs shortened to 3 s) keeps this
// test fast; the full reproduction is `make reproduce`.
fs::path MiniDataSet() {
  const fs::path dir = TempDir("data");
  fs::create_directories(dir / "studies");
  for (const char* f : {"section3_poles.toml", "table4_gains.toml"})
    fs::copy_file(fs::path(OBSVERIFY_SOURCE_DIR) / "data/studies" / f, dir / "studies" / f);
  std::ofstream(dir / "studies" / "table6.toml") << R"([study]
id = "table6"
where = "Table 6"
title = "Panels A and B, shortened"
[defaults]
dt = 1e-3
T = 3
[[run]]
id = "A_ii"
scheme = "ii"
published = { ise = "0.00690" }
[[run]]
id = "A_bl"
scheme = "sta-bl"
L = 15
published = { ise = "0.02985" }
[[run]]
id = "A_sign"
scheme = "sta-sign"
L = 15
published = { isc = "2179" }
[[run]]
id = "B_ii"
scheme = "ii"
kv = 400
[[run]]
id = "B_bl"
scheme = "sta-bl"
kp = 6400
kv = 160
L = 40
xh2_0 = 2
prior = [0.01, 0.01]
[[run]]
id = "B_sign"
scheme = "sta-sign"
kp = 6400
kv = 160
L = 40
xh2_0 = 2
prior = [0.01, 0.01]
[[convergence]]
id = "ii"
scheme = "ii"
T = 2
dts = [4e-4, 2e-4, 1e-4]
[[trace]]
id = "trace_A_ii"
run = "A_ii"
[[trace]]
id = "trace_B_ii"
run = "B_ii"
[[trace]]
id = "trace_B_sign"
run = "B_sign"
[[figure]]
id = "panel_e1"
section = "Time responses"
traces = ["trace_A_ii", "trace_B_ii"]
signal = "e1"
until = 1.0
[[spectrum]]
id = "spectrum_bands"
traces = ["trace_B_ii", "trace_B_sign"]
from = 0.5
bands = [{ name = "below_5hz", lo_hz = 0, hi_hz = 5 }, { name = "top", lo_nyquist = 0.8, hi_nyquist = 1 }]
comb = 20
[[spectrum]]
id = "spectrum_claimed"
traces = ["trace_B_ii"]
from = 0.5
bands = [{ name = "below_5hz", lo_hz = 0, hi_hz = 5 }]
decimals = 1
claims = { trace_B_ii = { below_5hz = "hw" } }
)";
  std::ofstream(dir / "claims.toml") << R"([[claim]]
id = "p1"
where = "Section 3"
quantity = "slow pole"
published = "-1.455"
ref = "poles/p1"
[[claim]]
id = "ii"
where = "Table 6"
quantity = "I&I ISE"
published = "0.00690"
ref = "table6/A_ii.ise"
expect = "differ"
reason = "unpublished Proposition 1"
[[claim]]
id = "hw"
where = "Table 7"
quantity = "hardware ISE"
published = "0.00118"
expect = "not-checkable"
reason = "needs the rig logs"
)";
  return dir;
}

TEST(ReproduceCommand, WritesTheReport) {
  const fs::path out = TempDir("out") / "report";
  const fs::path data = MiniDataSet();
  const auto r = RunCli({"reproduce", "--out", out.string(), "--data", data.string(), "--json"});
  ASSERT_EQ(r.status, 0) << r.err;
  const auto summary = nlohmann::json::parse(r.out);
  EXPECT_EQ(summary["claims"], 3);
  // -1.45647 against the printed -1.455 is 1.5 units of its last digit: it differs.
  EXPECT_EQ(summary["reproduced"], 0);
  EXPECT_EQ(summary["differs"], 2);
  EXPECT_EQ(summary["not_checkable"], 1);
  EXPECT_GE(summary["plots"].get<int>(), 4);
  EXPECT_EQ(summary["plots_not_rendered"], 0);
  EXPECT_NE(summary["report_html"].get<std::string>().find("report.html"), std::string::npos);
  for (const char* f : {"report.html", "report.md", "tables/claims.json", "tables/claims.csv",
                        "tables/table6.json", "tables/table6_runs.csv", "tables/roundoff.csv",
                        "tables/convergence_ii.json", "tables/spectrum_bands.csv"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  int svg = 0, csv = 0;
  for (const auto& e : fs::directory_iterator(out / "plots")) svg += e.path().extension() == ".svg";
  for (const auto& e : fs::directory_iterator(out / "tables"))
    csv += e.path().extension() == ".csv";
  EXPECT_GE(svg, 4);
  EXPECT_GE(csv, 6);
  std::ifstream html(out / "report.html");
  const std::string text((std::istreambuf_iterator<char>(html)), {});
  EXPECT_GE(std::count(text.begin(), text.end(), '<'), 100);
  size_t tables = 0;
  for (size_t p = text.find("<table"); p != std::string::npos; p = text.find("<table", p + 1))
    ++tables;
  EXPECT_GE(tables, 8u);
  EXPECT_NE(text.find("plots/convergence_ise.svg"), std::string::npos);
  EXPECT_NE(text.find("plots/panel_e1.svg"), std::string::npos);
  // A spectrum band beside the paper's figure, quoted from the claim it names.
  std::ifstream md(out / "report.md");
  const std::string markdown((std::istreambuf_iterator<char>(md)), {});
  EXPECT_NE(markdown.find("| B_ii | below_5hz | 0.00118 | "), std::string::npos) << markdown;
  // The report was built beside --out and moved into place: nothing else is left there
  // (whatever process id the partial folder was named after) but the lock file (§20).
  std::set<std::string> left;
  for (const auto& e : fs::directory_iterator(out.parent_path()))
    left.insert(e.path().filename().string());
  EXPECT_EQ(left, (std::set<std::string>{".report.lock", "report"}));
  // It refuses to replace a folder that is not a report, and leaves it alone.
  const fs::path foreign = out.parent_path() / "foreign";
  fs::create_directories(foreign);
  std::ofstream(foreign / "precious.txt") << "keep";
  const auto refused = RunCli({"reproduce", "--out", foreign.string(), "--data", data.string()});
  // Not bad input but an output it may not write: exit 1 with its own message (docs/cli.md).
  EXPECT_EQ(refused.status, 1);
  EXPECT_NE(refused.err.find("not an obsverify report folder"), std::string::npos) << refused.err;
  EXPECT_TRUE(fs::exists(foreign / "precious.txt"));
}

}  // namespace
}  // namespace obsverify
