// Study and claim files: the repository's files load; malformed files are refused with one
// line naming the file and the line, by the library and by the command line (exit 2).
#include "studies/spec/study_file.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "studies/runner/study_runner.h"
#include "studies/spec/user_text.h"
#include "tests/cli_run.h"
#include "verify/claims_file.h"

namespace obsverify {
namespace {

namespace fs = std::filesystem;

std::string Write(const std::string& name, const std::string& text) {
  const fs::path dir = test_support::TempDir("files");
  const fs::path p = dir / name;
  std::ofstream(p) << text;
  return p.string();
}

constexpr const char* kGood = R"(
[study]
id = "mine"
title = "a user's own study"

[defaults]
scheme = "sta-bl"
kp = 2000
kv = 90
dt = 2e-4
T = 2
L = 30

[[run]]
id = "a"
published = { ise = "0.0100" }

[[run]]
id = "b"
scheme = "ii"
roundoff = true

[[rig_run]]
id = "rig"
scheme = "ii"
kp = 400
kv = 40
seeds = [3, 4]
published = { ise = "0.00246" }

[[derived]]
id = "zeta"
formula = "poles.zeta"
args = { kp = 2000, kv = 90 }
published = "1.01"

[[derived]]
id = "ratio"
expr = "[mine/a.ise] / [mine/b.ise.median]"

[[run]]
id = "c"
dt = 1e-4
solver = "sampled"
plant_solver = "dopri5"

[[sweep_plot]]
id = "isc_h"
x = "dt"
y = "u_tv"
series = [["a", "c"], ["b"]]
labels = ["b.l.", "I&I"]
reference = "b"
logy = false
section = "Sweeps"
description = "text"
)";

TEST(StudyFile, RepositoryStudiesLoad) {
  const auto studies = LoadStudies(OBSVERIFY_SOURCE_DIR "/data/studies");
  ASSERT_GE(studies.size(), 9u);
  std::set<std::string> ids;
  for (const Study& s : studies) ids.insert(s.id);
  for (const char* id : {"table1", "table2", "table3", "table4", "table5", "table6", "kp_eff",
                         "poles", "convergence"})
    EXPECT_TRUE(ids.contains(id)) << id;
}

TEST(StudyFile, UserStudyLoadsWithDefaultsAndOverrides) {
  const Study s = LoadStudy(Write("good.toml", kGood));
  EXPECT_EQ(s.id, "mine");
  ASSERT_EQ(s.runs.size(), 3u);
  EXPECT_EQ(s.runs[2].options.plant_solver, "dopri5");
  ASSERT_EQ(s.sweep_plots.size(), 1u);
  const SweepPlotSpec& sp = s.sweep_plots[0];
  EXPECT_EQ(sp.x, "dt");
  EXPECT_EQ(sp.y, "u_tv");
  EXPECT_EQ(sp.series, (std::vector<std::vector<std::string>>{{"a", "c"}, {"b"}}));
  EXPECT_EQ(sp.labels, (std::vector<std::string>{"b.l.", "I&I"}));
  EXPECT_EQ(sp.reference, "b");
  EXPECT_TRUE(sp.logx);
  EXPECT_FALSE(sp.logy);
  EXPECT_EQ(sp.section, "Sweeps");
  EXPECT_EQ(s.runs[0].config.scheme, Scheme::kStaBoundaryLayer);
  EXPECT_EQ(s.runs[0].config.gains.kp, 2000);
  EXPECT_EQ(s.runs[0].options.dt, 2e-4);
  EXPECT_EQ(s.runs[1].config.scheme, Scheme::kIi);
  EXPECT_EQ(s.runs[1].roundoff.enabled, true);
  EXPECT_FALSE(s.runs[0].roundoff.enabled.has_value());  // the default: on for euler STA runs
  EXPECT_EQ(s.runs[0].published.at("ise").text, "0.0100");
  EXPECT_DOUBLE_EQ(s.runs[0].published.at("ise").last_digit_unit, 1e-4);
  ASSERT_EQ(s.derived.size(), 2u);
  ASSERT_EQ(s.rig_runs.size(), 1u);
  EXPECT_EQ(s.rig_runs[0].scheme, Scheme::kIi);
  EXPECT_EQ(s.rig_runs[0].seeds, (std::vector<std::uint64_t>{3, 4}));
  EXPECT_EQ(s.rig_runs[0].published.at("ise").text, "0.00246");
}

// An integer past 2^53 (no exact double) is read as the nearest double.
TEST(StudyFile, AnIntegerPastTwoToThe53IsTheNearestDouble) {
  const Study s = LoadStudy(Write("big_int.toml",
                                  "[study]\nid = \"big\"\n\n[[run]]\nid = "
                                  "\"r\"\nscheme = \"ii\"\nkp = "
                                  "9007199254740993\n"));
  ASSERT_EQ(s.runs.size(), 1u);
  EXPECT_EQ(s.runs[0].config.gains.kp, 9007199254740992.0);
}

struct Malformed {
  const char* name;
  std::string text;
  const char* expect;  // a piece of the one-line message
  friend void PrintTo(const Malformed& m, std::ostream* os) { *os << m.name; }
};

class MalformedStudy : public ::testing::TestWithParam<Malformed> {};

TEST_P(MalformedStudy, IsRefusedWithFileAndLine) {
  const Malformed& m = GetParam();
  const std::string path = Write(std::string(m.name) + ".toml", m.text);
  try {
    LoadStudy(path);
    FAIL() << "loaded a malformed file";
  } catch (const DataFileError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path), std::string::npos) << what;
    EXPECT_NE(what.find(m.expect), std::string::npos) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
  }
  // The command line: one line on stderr, nothing on stdout, exit 2.
  const test_support::CliRun r = test_support::RunCli({"study", path});
  EXPECT_EQ(r.status, 2);
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find(m.expect), std::string::npos) << r.err;
}

const std::string kHead = "[study]\nid = \"x\"\n";
const std::string kSweepRun = "[[run]]\nid = \"a\"\n[[sweep_plot]]\nid = \"p\"\n";

INSTANTIATE_TEST_SUITE_P(
    Cases, MalformedStudy,
    ::testing::Values(
        Malformed{"syntax", kHead + "[[run]\nid = \"a\"\n", "TOML syntax error"},
        Malformed{"no_study", "[[run]]\nid = \"a\"\n", "missing table 'study'"},
        Malformed{"unknown_key", kHead + "[[run]]\nid = \"a\"\nkpp = 3\n", "unknown key 'kpp'"},
        Malformed{"bad_scheme", kHead + "[[run]]\nid = \"a\"\nscheme = \"smc\"\n",
                  "unknown scheme 'smc'"},
        Malformed{"number_published", kHead + "[[run]]\nid = \"a\"\npublished = { ise = 0.1 }\n",
                  "strings exactly as printed"},
        Malformed{"bad_metric", kHead + "[[run]]\nid = \"a\"\npublished = { isx = \"1\" }\n",
                  "unknown metric 'isx'"},
        Malformed{"duplicate", kHead + "[[run]]\nid = \"a\"\n[[run]]\nid = \"a\"\n",
                  "duplicate id"},
        Malformed{"bad_dt", kHead + "[[run]]\nid = \"a\"\ndt = -1e-3\n",
                  "bad_dt.toml:5: run 'a': dt = -0.001: must be > 0"},
        Malformed{"string_kp", kHead + "[[run]]\nid = \"a\"\nkp = \"1600\"\n",
                  "'kp' must be a number"},
        Malformed{"bad_formula", kHead + "[[derived]]\nid = \"d\"\nformula = \"poles.zzz\"\n",
                  "unknown formula"},
        Malformed{"bad_expr", kHead + "[[derived]]\nid = \"d\"\nexpr = \"1 + * 2\"\n",
                  "expression"},
        Malformed{"roundoff_not_bool", kHead + "[[run]]\nid = \"a\"\nroundoff = 3\n",
                  "must be true or false"},
        Malformed{"kick_sweep_target",
                  kHead + "[[run]]\nid = \"a\"\nkick_sweep = [1e-12]\nkick_sweep_target = \"u\"\n",
                  "kick_sweep_target must be 'eo', 'x2' or 'xh2'"},
        Malformed{"kick_sweep_negative", kHead + "[[run]]\nid = \"a\"\nkick_sweep = [-1e-12]\n",
                  "every entry of 'kick_sweep' must be > 0"},
        Malformed{"roundoff_plot_without_ensemble",
                  kHead + "[[run]]\nid = \"a\"\nscheme = \"ii\"\nroundoff_plot = true\n",
                  "roundoff_plot needs the run's round-off ensemble"},
        Malformed{"empty", kHead, "no [[run]]"},
        Malformed{"rig_seeds", kHead + "[[rig_run]]\nid = \"r\"\nseeds = [-1]\n", "seeds"},
        Malformed{"rig_key", kHead + "[[rig_run]]\nid = \"r\"\ndt = 1e-3\n", "unknown key 'dt'"},
        Malformed{"sweep_x", kHead + kSweepRun + "x = \"T\"\ny = \"isc\"\nseries = [[\"a\"]]\n",
                  "sweep_plot 'p': unknown run parameter 'T'"},
        Malformed{"sweep_y", kHead + kSweepRun + "x = \"dt\"\ny = \"iscx\"\nseries = [[\"a\"]]\n",
                  "sweep_plot 'p': unknown metric 'iscx'"},
        Malformed{"sweep_run", kHead + kSweepRun + "x = \"dt\"\ny = \"isc\"\nseries = [[\"zz\"]]\n",
                  "sweep_plot 'p': no [[run]] 'zz'"},
        Malformed{"sweep_flat", kHead + kSweepRun + "x = \"dt\"\ny = \"isc\"\nseries = [\"a\"]\n",
                  "every entry of 'series' must be a non-empty array"},
        Malformed{"sweep_labels",
                  kHead + kSweepRun +
                      "x = \"dt\"\ny = \"isc\"\nseries = [[\"a\"]]\nlabels = [\"1\", \"2\"]\n",
                  "one entry per series"},
        Malformed{"plant_solver",
                  kHead + "[[run]]\nid = \"a\"\nsolver = \"sampled\"\nplant_solver = \"euler\"\n",
                  "plant_solver"}),
    [](const auto& param_info) { return std::string(param_info.param.name); });

// Three runs and the head of a [[matrix]]; line 15 is the matrix's first key after its id.
const std::string kMatrixRuns = kHead +
                                "[[run]]\nid = \"a\"\nscheme = \"sta-bl\"\n"
                                "[[run]]\nid = \"b\"\nscheme = \"sta-bl\"\ndt = 5e-4\n"
                                "[[run]]\nid = \"ref\"\nsolver = \"cvode-bdf\"\n"
                                "[[matrix]]\nid = \"m\"\n";

INSTANTIATE_TEST_SUITE_P(
    MatrixCases, MalformedStudy,
    ::testing::Values(
        Malformed{
            "matrix_unknown_run",
            kMatrixRuns + "reference = \"ref\"\nruns = [\"a\", \"zz\"]\nmetrics = [\"ise\"]\n",
            "matrix_unknown_run.toml:16: matrix 'm': 'runs': no [[run]] 'zz' in this study"},
        Malformed{"matrix_unknown_reference",
                  kMatrixRuns + "reference = \"zz\"\nruns = [\"a\"]\nmetrics = [\"ise\"]\n",
                  "matrix_unknown_reference.toml:15: matrix 'm': 'reference': no [[run]] 'zz'"},
        Malformed{
            "matrix_reference_among_runs",
            kMatrixRuns + "reference = \"ref\"\nruns = [\"a\", \"ref\"]\nmetrics = [\"ise\"]\n",
            "matrix_reference_among_runs.toml:16: matrix 'm': 'runs': 'ref' is the reference"},
        Malformed{"matrix_unknown_metric",
                  kMatrixRuns + "reference = \"ref\"\nruns = [\"a\"]\nmetrics = [\"isx\"]\n",
                  "matrix_unknown_metric.toml:17: matrix 'm': 'metrics': unknown metric 'isx'"},
        Malformed{"matrix_ensemble_metric",
                  kMatrixRuns + "reference = \"ref\"\nruns = [\"a\"]\nmetrics = [\"ise.median\"]\n",
                  "matrix 'm': 'metrics': unknown metric 'ise.median'"},
        Malformed{"matrix_empty_runs",
                  kMatrixRuns + "reference = \"ref\"\nruns = []\nmetrics = [\"ise\"]\n",
                  "matrix_empty_runs.toml:16: matrix 'm': 'runs' must be a non-empty array"},
        Malformed{"matrix_empty_metrics",
                  kMatrixRuns + "reference = \"ref\"\nruns = [\"a\"]\nmetrics = []\n",
                  "matrix_empty_metrics.toml:17: matrix 'm': 'metrics' must be a non-empty array"},
        Malformed{"matrix_missing_runs", kMatrixRuns + "reference = \"ref\"\nmetrics = [\"ise\"]\n",
                  "matrix 'm': missing key 'runs'"},
        Malformed{"matrix_missing_reference", kMatrixRuns + "runs = [\"a\"]\nmetrics = [\"ise\"]\n",
                  "matrix_missing_reference.toml:13: matrix 'm': missing key 'reference'"},
        Malformed{"matrix_duplicate_run",
                  kMatrixRuns +
                      "reference = \"ref\"\nruns = [\"a\", \"b\", \"a\"]\nmetrics = [\"ise\"]\n",
                  "matrix_duplicate_run.toml:16: matrix 'm': 'runs': 'a' is listed twice"},
        Malformed{
            "matrix_duplicate_metric",
            kMatrixRuns +
                "reference = \"ref\"\nruns = [\"a\"]\nmetrics = [\"ise\", \"isc\", \"ise\"]\n",
            "matrix_duplicate_metric.toml:17: matrix 'm': 'metrics': 'ise' is listed twice"},
        Malformed{"matrix_adaptive_run",
                  kMatrixRuns + "reference = \"a\"\nruns = [\"ref\"]\nmetrics = [\"ise\"]\n",
                  "matrix 'm': 'runs': run 'ref' has the adaptive solver 'cvode-bdf'"},
        Malformed{"matrix_one_cell_twice",
                  kHead + "[[run]]\nid = \"a\"\n[[run]]\nid = \"a2\"\nkp = 2000\n[[run]]\nid = "
                          "\"ref\"\ndt = 1e-4\n[[matrix]]\nid = \"m\"\nreference = \"ref\"\n"
                          "runs = [\"a\", \"a2\"]\nmetrics = [\"ise\"]\n",
                  "matrix 'm': 'runs': 'a' and 'a2' have the same scheme, solver and step h"},
        Malformed{
            "matrix_unknown_key",
            kMatrixRuns + "reference = \"ref\"\nruns = [\"a\"]\nmetrics = [\"ise\"]\ncolour = 1\n",
            "matrix 'm': unknown key 'colour'"},
        Malformed{"matrix_duplicate_id",
                  kMatrixRuns + "reference = \"ref\"\nruns = [\"a\"]\nmetrics = [\"ise\"]\n"
                                "[[matrix]]\nid = \"a\"\n",
                  "matrix 'a': duplicate id"}),
    [](const auto& param_info) { return std::string(param_info.param.name); });

TEST(StudyFile, AMatrixEntryLoads) {
  const Study s = LoadStudy(Write(
      "matrix.toml", kMatrixRuns +
                         "section = \"Errors\"\ntitle = \"Against ref\"\nreference = "
                         "\"ref\"\nruns = [\"b\", \"a\"]\nmetrics = [\"isc\", \"eo_sup\"]\n"));
  ASSERT_EQ(s.matrices.size(), 1u);
  const MatrixSpec& m = s.matrices[0];
  EXPECT_EQ(m.id, "m");
  EXPECT_EQ(m.section, "Errors");
  EXPECT_EQ(m.title, "Against ref");
  EXPECT_EQ(m.reference, "ref");
  EXPECT_EQ(m.runs, (std::vector<std::string>{"b", "a"}));
  EXPECT_EQ(m.metrics, (std::vector<std::string>{"isc", "eo_sup"}));
}

TEST(StudyFile, MissingFileIsOneLine) {
  const test_support::CliRun r = test_support::RunCli({"study", "/nonexistent/x.toml"});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("cannot open"), std::string::npos) << r.err;
}

TEST(ClaimsFile, HasAtLeastFortyClaimsWithValidFields) {
  const std::vector<Claim> claims = LoadClaims(OBSVERIFY_SOURCE_DIR "/data/claims.toml");
  EXPECT_GE(claims.size(), 40u);
  std::set<std::string> ids;
  int arithmetic = 0, internal = 0, not_checkable = 0;
  for (const Claim& c : claims) {
    EXPECT_TRUE(ids.insert(c.id).second) << c.id;
    EXPECT_FALSE(c.where.empty()) << c.id;
    EXPECT_FALSE(c.quantity.empty()) << c.id;
    EXPECT_FALSE(c.published.text.empty()) << c.id;
    if (c.tolerance.kind != Tolerance::Kind::kDefault) {
      EXPECT_FALSE(c.tolerance.reason.empty()) << c.id;
      EXPECT_NE(c.tolerance.category, Tolerance::Category::kNone) << c.id;
    }
    if (c.expect != Expectation::kReproduce) {
      EXPECT_FALSE(c.reason.empty()) << c.id;
    }
    EXPECT_EQ(c.expect == Expectation::kNotCheckable, c.measure.empty()) << c.id;
    arithmetic += c.measure.kind == Measure::Kind::kFormula;
    internal += c.internal;
    not_checkable += c.expect == Expectation::kNotCheckable;
  }
  EXPECT_GE(arithmetic, 20);
  EXPECT_GE(internal, 10);
  EXPECT_GE(not_checkable, 10);
}

std::string ClaimsLoadError(const std::string& tolerance_keys) {
  const std::string path = Write("claims_bad.toml", R"([[claim]]
id = "c"
where = "Table 1"
quantity = "q"
published = "1.0"
formula = "gains.levant_ratio"
)" + tolerance_keys);
  try {
    LoadClaims(path);
  } catch (const DataFileError& e) {
    const std::string what = e.what();  // "path:line: problem"
    return what.rfind(path, 0) == 0 ? what.substr(path.size()) : what;
  }
  return "loaded";
}

TEST(ClaimsFile, ToleranceNeedsAKindAndAReason) {
  // The claim's keys end at line 6; the tolerance keys follow from line 7.
  EXPECT_EQ(ClaimsLoadError("tolerance = \"5%\"\ntolerance_kind = \"wording\"\n"),
            ":7: claim 'c': a tolerance other than the default needs a 'tolerance_reason'");
  EXPECT_EQ(ClaimsLoadError("tolerance = \"5%\"\ntolerance_reason = \"r\"\n"),
            ":7: claim 'c': a tolerance other than the default needs a 'tolerance_kind' "
            "('seed-average', 'read-off-plot', 'hardware' or 'wording')");
  EXPECT_EQ(
      ClaimsLoadError(
          "tolerance = \"5%\"\ntolerance_kind = \"close enough\"\ntolerance_reason = \"r\"\n"),
      ":8: claim 'c': tolerance_kind must be 'seed-average', 'read-off-plot', "
      "'hardware' or 'wording', not 'close enough'");
  EXPECT_EQ(ClaimsLoadError("tolerance_kind = \"hardware\"\n"),
            ":7: claim 'c': 'tolerance_kind' without a 'tolerance'");
  EXPECT_EQ(ClaimsLoadError("tolerance_reason = \"r\"\n"),
            ":7: claim 'c': 'tolerance_reason' without a 'tolerance'");
  EXPECT_EQ(ClaimsLoadError("tolerance = 0.5\ntolerance_kind = \"hardware\"\n"
                            "tolerance_reason = \"rig noise\"\n"),
            "loaded");
  const std::vector<Claim> ok = LoadClaims(
      Write("claims_ok.toml",
            "[[claim]]\nid = \"c\"\nwhere = \"w\"\nquantity = \"q\"\npublished = \"120\"\n"
            "formula = \"gains.levant_ratio\"\ntolerance = \"5%\"\ntolerance_kind = \"wording\"\n"
            "tolerance_reason = \"roughly\"\n"));
  ASSERT_EQ(ok.size(), 1u);
  EXPECT_EQ(ok[0].tolerance.category, Tolerance::Category::kWording);
  EXPECT_EQ(ok[0].tolerance.Describe(), "5% (wording)");
}

// ---------------------------------------------------------------------------------------------
// Derived rows: each is evaluated once per request, however many rows refer to it.

// A study of `rows` derived rows: d0 = 1, and each further row the sum of `refs` references to
// the row before it (or, with `backwards`, to the row after it, written first).
std::string DerivedChain(int rows, int refs, bool backwards = false) {
  std::string text = "[study]\nid = \"chain\"\n";
  for (int k = 0; k < rows; ++k) {
    const int row = backwards ? rows - 1 - k : k;
    text += "[[derived]]\nid = \"d" + std::to_string(row) + "\"\nexpr = \"";
    if (row == 0) text += "1";
    for (int r = 0; r < refs && row > 0; ++r)
      text += (r ? " + " : "") + std::string("[chain/d") + std::to_string(row - 1) + "]";
    text += "\"\n";
  }
  return text;
}

struct ChainResult {
  std::vector<DerivedOutcome> rows;  // by row number
  long evaluations = 0;
};

ChainResult EvaluateChain(const std::string& text) {
  const std::vector<Study> studies{LoadStudy(Write("chain.toml", text))};
  const StudySet set = StudySet::Run(studies, RunnerOptions{1, false});
  ChainResult out;
  out.rows.resize(studies[0].derived.size());
  for (std::size_t i = 0; i < studies[0].derived.size(); ++i)
    out.rows[std::stoul(studies[0].derived[i].id.substr(1))] = set.results()[0].derived[i];
  out.evaluations = set.DerivedEvaluations();
  return out;
}

TEST(DerivedRows, ARowReferredToTwiceIsEvaluatedOnce) {
  const ChainResult twice = EvaluateChain(DerivedChain(26, 2));
  EXPECT_EQ(twice.evaluations, 26);  // 2^26 - 1 without memoisation
  for (std::size_t k = 0; k < twice.rows.size(); ++k)
    ASSERT_EQ(twice.rows[k].value, std::ldexp(1.0, static_cast<int>(k))) << twice.rows[k].error;
  const ChainResult four = EvaluateChain(DerivedChain(26, 4));
  EXPECT_EQ(four.evaluations, 26);
  EXPECT_EQ(four.rows.back().value, std::ldexp(1.0, 50)) << four.rows.back().error;
}

TEST(DerivedRows, AMemberRequestEvaluatesEachRowOnceMore) {
  const std::vector<Study> studies{LoadStudy(Write("chain.toml", DerivedChain(26, 4)))};
  const StudySet set = StudySet::Run(studies, RunnerOptions{1, false});
  const long before = set.DerivedEvaluations();
  std::string why;
  StudySet::MemberInfo info;
  EXPECT_EQ(set.Measured("chain/d25", &why, 0, &info), std::ldexp(1.0, 50)) << why;
  EXPECT_EQ(set.DerivedEvaluations() - before, 26);
  EXPECT_EQ(set.Measured("chain/d25", &why), std::ldexp(1.0, 50));  // the stored value
  EXPECT_EQ(set.DerivedEvaluations() - before, 26);
}

TEST(DerivedRows, ALongChainInFileOrderEvaluates) {
  // 33 rows were reported as a cycle; 20,000 took minutes (ids were found by linear search).
  const ChainResult r = EvaluateChain(DerivedChain(20000, 1));
  EXPECT_EQ(r.evaluations, 20000);
  for (const DerivedOutcome& o : r.rows) ASSERT_EQ(o.value, 1.0) << o.error;
}

TEST(DerivedRows, AChainWaitingOnTooManyRowsNamesTheLimit) {
  const ChainResult ok = EvaluateChain(DerivedChain(kMaxDerivedDepth, 1, true));
  EXPECT_EQ(ok.rows.back().value, 1.0) << ok.rows.back().error;
  const ChainResult deep = EvaluateChain(DerivedChain(200, 1, true));
  const DerivedOutcome& top = deep.rows.back();  // written first, waits on all the others
  EXPECT_FALSE(top.value);
  EXPECT_NE(top.error.find("a chain of derived rows waits on more than 64 rows at once "
                           "(kMaxDerivedDepth)"),
            std::string::npos)
      << top.error;
  EXPECT_EQ(top.error.find("cycle"), std::string::npos) << top.error;
  EXPECT_EQ(deep.rows.front().value, 1.0);
}

TEST(DerivedRows, ACycleIsACycleNamingItsRows) {
  const ChainResult r = EvaluateChain(
      "[study]\nid = \"chain\"\n[[derived]]\nid = \"d0\"\nexpr = \"[chain/d1] + 1\"\n"
      "[[derived]]\nid = \"d1\"\nexpr = \"[chain/d2]\"\n[[derived]]\nid = \"d2\"\n"
      "expr = \"2 * [chain/d0]\"\n[[derived]]\nid = \"d3\"\nexpr = \"[chain/d3]\"\n");
  for (const DerivedOutcome& o : r.rows) EXPECT_FALSE(o.value);
  EXPECT_NE(r.rows[0].error.find("derived rows refer to each other in a cycle: 'chain/d0' -> "
                                 "'chain/d1' -> 'chain/d2' -> 'chain/d0'"),
            std::string::npos)
      << r.rows[0].error;
  EXPECT_NE(r.rows[3].error.find("cycle: 'chain/d3' -> 'chain/d3'"), std::string::npos)
      << r.rows[3].error;
}

// ---------------------------------------------------------------------------------------------
// What a study file's text may do to an error line and to the terminal.

std::string LoadError(const std::string& text) {
  const std::string path = Write("echo.toml", text);
  try {
    LoadStudy(path);
  } catch (const DataFileError& e) {
    return e.what();
  }
  return "";
}

TEST(EchoedText, IsEscapedAndCut) {
  EXPECT_EQ(EchoText("plain"), "plain");
  EXPECT_EQ(EchoText("a\x1b[2Jb\x7f\n"), "a\\x1b[2Jb\\x7f\\x0a");
  EXPECT_EQ(EchoText("\xc2\x9b"
                     "1m"),
            "\\u009b1m");
  EXPECT_EQ(EchoText(std::string(64, 'k')), std::string(64, 'k'));
  EXPECT_EQ(EchoText(std::string(65, 'k')), std::string(64, 'k') + "...");
  // Cut by characters, never inside one.
  std::string e;
  for (int i = 0; i < 70; ++i) e += "\xc3\xa9";
  EXPECT_EQ(EchoText(e), e.substr(0, 128) + "...");
  EXPECT_EQ(FindControlCharacter("a\tb"), 1u);
  EXPECT_EQ(FindControlCharacter("a\tb\r\n", true), std::string_view::npos);
  EXPECT_EQ(FindControlCharacter("\xc2\xa0\xc2\x85"), 2u);
}

TEST(EchoedText, AHugeUnknownKeyOrValueGivesAShortLine) {
  const std::string big(3 << 20, 'k');
  for (const std::string& text :
       {kHead + "[[run]]\nid = \"a\"\n" + big + " = 1\n",
        kHead + "[[run]]\nid = \"a\"\nscheme = \"" + big + "\"\n",
        kHead + "[[run]]\nid = \"" + big + "\"\nkpp = 1\n", kHead + big + " = 1\n"}) {
    const std::string what = LoadError(text);
    EXPECT_LT(what.size(), 400u) << what.substr(0, 400);
    EXPECT_NE(what.find(std::string(64, 'k') + "..."), std::string::npos) << what.substr(0, 400);
  }
  const std::string path = Write("big.toml", kHead + "[[run]]\nid = \"a\"\n" + big + " = 1\n");
  const test_support::CliRun r = test_support::RunCli({"study", path});
  EXPECT_EQ(r.status, 2);
  EXPECT_LT(r.err.size(), 400u);
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1);
}

TEST(EchoedText, EscapeSequencesNeverReachTheTerminal) {
  // A quoted key may hold anything; an unknown one is echoed escaped.
  const std::string key = LoadError(kHead + "[[run]]\nid = \"a\"\n\"\\u001b[2J\\u009b\" = 1\n");
  EXPECT_NE(key.find("unknown key '\\x1b[2J\\u009b'"), std::string::npos) << key;
  EXPECT_EQ(key.find('\x1b'), std::string::npos);
  // A value is refused where it is written.
  const std::string value =
      LoadError(kHead + "[[run]]\nid = \"a\"\nnote = \"\\u001b]0;title\\u0007\"\n");
  EXPECT_NE(value.find("echo.toml:5: run 'a': 'note' holds the control character U+001B"),
            std::string::npos)
      << value;
  const std::string published =
      LoadError(kHead + "[[run]]\nid = \"a\"\npublished = { ise = \"1\\u001b\" }\n");
  EXPECT_NE(published.find(":5: run 'a': 'published' holds the control character U+001B"),
            std::string::npos)
      << published;
  const std::string label = LoadError(kHead + "[[run]]\nid = \"a\"\nlabel = \"\\u009bm\"\n");
  EXPECT_NE(label.find("'label' holds the control character U+009B"), std::string::npos) << label;
  // On the command line too: one line, no escape character.
  const std::string path = Write("esc.toml", kHead + "[[run]]\nid = \"a\"\n\"\\u001b[2J\" = 1\n");
  const test_support::CliRun r = test_support::RunCli({"study", path});
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err.find('\x1b'), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("\\x1b[2J"), std::string::npos) << r.err;
}

TEST(EchoedText, AnExpressionMaySpanLines) {
  const std::string path =
      Write("expr.toml", kHead + "[[derived]]\nid = \"d\"\nexpr = \"\"\"\n1 +\n\t2\r\n\"\"\"\n");
  const Study s = LoadStudy(path);
  EXPECT_EQ(s.derived.at(0).measure.text, "1 +\n\t2\n");  // toml++ reads CRLF as LF
  EXPECT_NE(LoadError(kHead + "[[derived]]\nid = \"d\"\nexpr = \"1 + \\u001b\"\n")
                .find("'expr' holds the control character U+001B"),
            std::string::npos);
}

TEST(EchoedText, TheClaimsReaderCutsWhatItEchoes) {
  const std::string big(3 << 20, 'k');
  const std::string head = "[[claim]]\nid = \"";
  for (const std::string& text :
       {head + big + "\"\nwhere = \"w\"\nquantity = \"q\"\npublished = \"1\"\nzz = 1\n",
        head + "c\"\nwhere = \"w\"\nquantity = \"q\"\npublished = \"1\"\ntolerance = \"" + big +
            "\"\ntolerance_reason = \"r\"\n",
        head + "c\"\nwhere = \"w\"\nquantity = \"q\"\npublished = \"1\"\nexpect = \"" + big +
            "\"\n"}) {
    const std::string path = Write("claims.toml", text);
    try {
      LoadClaims(path);
      ADD_FAILURE() << "loaded";
    } catch (const DataFileError& e) {
      const std::string what = e.what();
      EXPECT_LT(what.size(), 600u) << what.substr(0, 600);
      EXPECT_NE(what.find(std::string(64, 'k') + "..."), std::string::npos) << what.substr(0, 600);
    }
  }
}

// ---------------------------------------------------------------------------------------------
// A spectrum's window must hold samples of its traces.

std::string SpectrumStudy(const std::string& from) {
  return kHead +
         "[[run]]\nid = \"r\"\nscheme = \"ii\"\nT = 2\ndt = 1e-3\n[[trace]]\nid = \"t\"\n"
         "run = \"r\"\n[[rig_run]]\nid = \"g\"\nscheme = \"ii\"\n[[trace]]\nid = \"tg\"\n"
         "run = \"g\"\n[[spectrum]]\nid = \"s\"\ntraces = [\"tg\", \"t\"]\nsignal = \"u\"\n"
         "bands = [{ name = \"all\", lo_nyquist = 0, hi_nyquist = 1 }]\nfrom = " +
         from + "\n";
}

TEST(SpectrumWindow, AWindowAfterTheRunsEndIsRefusedAtLoad) {
  EXPECT_EQ(LoadError(SpectrumStudy("1.99")), "");
  for (const char* from : {"2", "1.9995", "5"}) {
    const std::string what = LoadError(SpectrumStudy(from));
    EXPECT_NE(what.find("echo.toml:22: spectrum 's': the window starts at from = "),
              std::string::npos)
        << what;
    EXPECT_NE(what.find("but trace 't' ends at 2 s (the window needs two samples of every "
                        "trace)"),
              std::string::npos)
        << what;
  }
  // A synthesised rig run ends where rig-synth's tracking run does, at 12 s.
  std::string rig_only = SpectrumStudy("12");
  rig_only.replace(rig_only.find("[\"tg\", \"t\"]"), 11, "[\"tg\"]");
  EXPECT_NE(LoadError(rig_only).find("but trace 'tg' ends at 12 s"), std::string::npos)
      << LoadError(rig_only);
}

// A [[work_precision]] entry is the sweep the runner runs: its own values, and the library's
// defaults for a ladder it leaves out.
TEST(WorkPrecisionEntry, OptionsAreTheEntrysSweep) {
  const Study s = LoadStudy(Write("wp.toml", kHead + "[[work_precision]]\nid = \"w\"\nscheme = "
                                                     "\"sta-bl\"\nkp = 900\nT = 2\nsolvers = "
                                                     "[\"euler\", \"rk4\"]\ndts = [1e-3, 5e-4]\n"
                                                     "repeats = 2\n"));
  ASSERT_EQ(s.work_precision.size(), 1u);
  const WorkPrecisionOptions o = s.work_precision[0].Options();
  const WorkPrecisionOptions defaults;
  EXPECT_EQ(o.config.scheme, Scheme::kStaBoundaryLayer);
  EXPECT_EQ(o.config.gains.kp, 900);
  EXPECT_EQ(o.T, 2);
  EXPECT_EQ(o.solvers, (std::vector<std::string>{"euler", "rk4"}));
  EXPECT_EQ(o.dts, (std::vector<double>{1e-3, 5e-4}));
  EXPECT_EQ(o.rtols, defaults.rtols);
  EXPECT_EQ(o.repeats, 2);
  EXPECT_EQ(o.repeat_budget_seconds, defaults.repeat_budget_seconds);
  // The loader checks the same options: a step that does not divide T is refused at load.
  EXPECT_NE(LoadError(kHead + "[[work_precision]]\nid = \"w\"\nT = 2\ndts = [3e-1]\n")
                .find("every WorkPrecisionOptions::dts step must divide WorkPrecisionOptions::T"),
            std::string::npos);
}

}  // namespace
}  // namespace obsverify
