// The study machinery: published values and the tolerance rule, expressions and formulas, the
// parallel runner's bit-identity and its bound on the work, the convergence estimates and the
// round-off ensemble.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <utility>
#include <vector>

#include "solvers/loop/simulate.h"
#include "studies/byte_codec.h"
#include "studies/convergence.h"
#include "studies/member_batches.h"
#include "studies/result_codec.h"
#include "studies/roundoff.h"
#include "studies/runner/study_runner.h"
#include "studies/spec/expression.h"
#include "studies/spec/formulas.h"
#include "studies/spec/published_value.h"
#include "studies/spec/study_file.h"
#include "studies/watched_run.h"
#include "studies/work_limits.h"
#include "tests/cli_run.h"
#include "verify/verdict.h"

namespace obsverify {
namespace {

PublishedValue P(const char* text) {
  std::string error;
  auto p = ParsePublished(text, &error);
  EXPECT_TRUE(p) << error;
  return *p;
}

TEST(PublishedValue, KeepsThePrintedPrecision) {
  EXPECT_DOUBLE_EQ(P("0.00690").last_digit_unit, 1e-5);
  EXPECT_DOUBLE_EQ(P("2285").last_digit_unit, 1);
  EXPECT_DOUBLE_EQ(P("-1098.5").last_digit_unit, 0.1);
  EXPECT_DOUBLE_EQ(P("2.5e-3").last_digit_unit, 1e-4);
  EXPECT_EQ(P("<0.01").kind, PublishedValue::Kind::kBelow);
  EXPECT_EQ(P("4..6").kind, PublishedValue::Kind::kRange);
  std::string error;
  EXPECT_FALSE(ParsePublished("abc", &error));
  EXPECT_FALSE(ParsePublished("6..4", &error));
  EXPECT_FALSE(ParsePublished("", &error));
}

TEST(Verdict, DefaultToleranceIsOneUnitInTheLastPrintedDigit) {
  EXPECT_DOUBLE_EQ(AllowedDeviation(P("2285"), {}), 1);
  EXPECT_DOUBLE_EQ(AllowedDeviation(P("0.031"), {}), 0.001);
  EXPECT_DOUBLE_EQ(AllowedDeviation(P("0.02988"), {}), 1e-5);
  // One unit off reproduces, on either side, even where the decimal sum is not exact in binary.
  EXPECT_EQ(Judge(P("2285"), {}, 2286.0).verdict, Verdict::kReproduced);
  EXPECT_EQ(Judge(P("2285"), {}, 2284.0).verdict, Verdict::kReproduced);
  EXPECT_EQ(Judge(P("0.02985"), {}, 0.02986).verdict, Verdict::kReproduced);
  EXPECT_EQ(Judge(P("0.02985"), {}, 0.02984).verdict, Verdict::kReproduced);
  EXPECT_EQ(Judge(P("-1.455"), {}, -1.456).verdict, Verdict::kReproduced);
  // 1.01 units off does not.
  EXPECT_EQ(Judge(P("2285"), {}, 2286.01).verdict, Verdict::kDiffers);
  EXPECT_EQ(Judge(P("0.02985"), {}, 0.02985 + 1.01e-5).verdict, Verdict::kDiffers);
  EXPECT_EQ(Judge(P("0.02985"), {}, 0.02985 - 1.01e-5).verdict, Verdict::kDiffers);
  EXPECT_EQ(Judge(P("-1.455"), {}, -1.45601).verdict, Verdict::kDiffers);
  // No relative part: 0.9% off a three-digit figure is several units of its last digit.
  EXPECT_EQ(Judge(P("5.43"), {}, 5.43 * 1.009).verdict, Verdict::kDiffers);
  EXPECT_EQ(Judge(P("5.43"), {}, 5.43 * 0.991).verdict, Verdict::kDiffers);
  EXPECT_EQ(Judge(P("2285"), {}, 2307.8).verdict, Verdict::kDiffers);
  EXPECT_EQ(Judge(P("0.02988"), {}, 0.029856).verdict, Verdict::kDiffers);
  // "0.00000" means zero to five decimals.
  EXPECT_EQ(Judge(P("0.00000"), {}, 4e-6).verdict, Verdict::kReproduced);
  EXPECT_EQ(Judge(P("0.00000"), {}, 7.6e-5).verdict, Verdict::kDiffers);
  EXPECT_EQ(Tolerance{}.Describe(), "last digit");
}

TEST(Verdict, RatioBoundsRangesAndNothingMeasured) {
  const Judgement j = Judge(P("3651"), {}, 2139.0);
  EXPECT_EQ(j.verdict, Verdict::kDiffers);
  EXPECT_NEAR(*j.ratio, 2139.0 / 3651.0, 1e-15);
  EXPECT_EQ(Judge(P("<1"), {}, 0.99).verdict, Verdict::kReproduced);
  EXPECT_EQ(Judge(P("<1"), {}, 1.0).verdict, Verdict::kDiffers);
  EXPECT_EQ(Judge(P("4..6"), {}, 6).verdict, Verdict::kReproduced);
  EXPECT_EQ(Judge(P("4..6"), {}, 16).verdict, Verdict::kDiffers);
  EXPECT_EQ(Judge(P("1.0"), {}, std::nullopt).verdict, Verdict::kNotCheckable);
  EXPECT_EQ(Judge(P("1.0"), {}, std::nan("")).verdict, Verdict::kNotCheckable);
}

TEST(Verdict, ExplicitTolerances) {
  std::string error;
  const auto rel = ParseTolerance("5%", &error);
  ASSERT_TRUE(rel);
  EXPECT_EQ(Judge(P("120"), *rel, 122.1).verdict, Verdict::kReproduced);
  EXPECT_EQ(Judge(P("120"), {}, 122.1).verdict, Verdict::kDiffers);
  const auto abs = ParseTolerance("0.5", &error);
  ASSERT_TRUE(abs);
  EXPECT_DOUBLE_EQ(AllowedDeviation(P("10"), *abs), 0.5);
  Tolerance worded = *rel;
  worded.category = Tolerance::Category::kWording;
  EXPECT_EQ(worded.Describe(), "5% (wording)");
  EXPECT_FALSE(ParseTolerance("-1%", &error));
  EXPECT_FALSE(ParseTolerance("x", &error));
}

TEST(Verdict, ToleranceKindsAreTheFourCategories) {
  for (const char* name : {"seed-average", "read-off-plot", "hardware", "wording"}) {
    const auto c = ParseToleranceCategory(name);
    ASSERT_TRUE(c) << name;
    EXPECT_EQ(ToleranceCategoryName(*c), name);
  }
  for (const char* name : {"", "none", "Hardware", "convenience", "wording "})
    EXPECT_FALSE(ParseToleranceCategory(name)) << name;
}

TEST(Expression, ArithmeticFunctionsConstantsAndReferences) {
  const ReferenceResolver resolve = [](const ExpressionReference& r,
                                       std::string* why) -> std::optional<double> {
    if (r.kind == ExpressionReference::Kind::kMeasured && r.name == "s/a.ise") return 2.0;
    if (r.kind == ExpressionReference::Kind::kPublished && r.name == "c") return 8.0;
    if (why) *why = "unknown " + r.name;
    return std::nullopt;
  };
  std::string error;
  EXPECT_DOUBLE_EQ(*EvaluateExpression("1 + 2 * 3 ^ 2", resolve, &error), 19);
  EXPECT_DOUBLE_EQ(*EvaluateExpression("2 ^ 3 ^ 2", resolve, &error), 512);  // right-assoc.
  EXPECT_DOUBLE_EQ(*EvaluateExpression("-[s/a.ise] + {c} / 4", resolve, &error), 0);
  EXPECT_DOUBLE_EQ(*EvaluateExpression("max(1, min(5, 3))", resolve, &error), 3);
  EXPECT_NEAR(*EvaluateExpression("rig.J / rig.b", resolve, &error), 0.0287 / 0.1102, 1e-15);
  EXPECT_NEAR(*EvaluateExpression("(pendulum.mlg * sin(0.3))^2 * 58", resolve, &error),
              std::pow(14.11 * std::sin(0.3), 2) * 58, 1e-9);
  EXPECT_FALSE(EvaluateExpression("[s/b.ise]", resolve, &error));
  EXPECT_NE(error.find("unknown s/b.ise"), std::string::npos);
  EXPECT_FALSE(EvaluateExpression("1 +", resolve, &error));
  EXPECT_FALSE(EvaluateExpression("foo(1)", resolve, &error));
  EXPECT_FALSE(EvaluateExpression("log(-1)", resolve, &error));  // not finite
  std::vector<ExpressionReference> refs;
  EXPECT_TRUE(CheckExpression("[a/b.c] + {d}", &refs, &error));
  EXPECT_EQ(refs.size(), 2u);
}

TEST(Formulas, UseTheStudyCode) {
  std::string error;
  EXPECT_NEAR(*EvaluateFormula("poles.p1", {{"kp", 1600}, {"kv", 1100}}, &error), -1.45647, 1e-5);
  EXPECT_NEAR(*EvaluateFormula("gains.excess", {{"alpha1", 100}, {"alpha2", 1500}}, &error),
              150 / (1.5 / std::sqrt(1.1)), 1e-9);
  EXPECT_NEAR(*EvaluateFormula("poles.kv_for_slow_pole", {{"kp", 1600}, {"a", 10}}, &error), 170,
              1e-12);
  EXPECT_FALSE(EvaluateFormula("poles.p1", {{"kp", 1600}}, &error));  // missing kv
  EXPECT_FALSE(EvaluateFormula("poles.p1", {{"kp", 1600}, {"kv", 1}, {"x", 1}}, &error));
  // Complex poles: the modal ISE is not defined.
  EXPECT_FALSE(EvaluateFormula("poles.ise_nom_modal", {{"kp", 4000}, {"kv", 60}}, &error));
}

// A short run of the test studies below: L = 25, xh2(0) = 0.5, T = 3 s at dt.
StudyRun ShortRun(std::string id, Scheme scheme, double kp, double kv, double dt = 5e-4) {
  StudyRun r;
  r.id = std::move(id);
  r.config.scheme = scheme;
  r.config.gains = {kp, kv};
  r.config.L = 25;
  r.config.xh2_0 = 0.5;
  r.options.dt = dt;
  r.options.T = 3;
  return r;
}

// A small study with every kind of job: both STA variants, the I&I, an ensemble.
std::vector<Study> SmallStudies() {
  Study s;
  s.id = "s";
  auto add = [&](const char* id, Scheme scheme, double kp, double kv, int members) {
    s.runs.push_back(ShortRun(id, scheme, kp, kv));
    s.runs.back().roundoff.enabled = members > 0;
  };
  add("ii", Scheme::kIi, 1600, 400, 0);
  add("bl", Scheme::kStaBoundaryLayer, 6400, 160, 0);
  add("sign", Scheme::kStaSign, 6400, 160, 4);
  add("ii2", Scheme::kIi, 2500, 100, 2);
  add("bl2", Scheme::kStaBoundaryLayer, 2500, 100, 0);
  return {s};
}

bool BitEqual(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

TEST(StudyRunner, ResultsAreBitIdenticalForAnyThreadCount) {
  const std::vector<Study> studies = SmallStudies();
  const StudySet one = StudySet::Run(studies, {1, false});
  for (int threads : {2, 3, 7}) {
    const StudySet many = StudySet::Run(studies, {threads, false});
    const auto& a = one.results()[0].runs;
    const auto& b = many.results()[0].runs;
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
      ASSERT_TRUE(a[i].result.ok()) << a[i].result.message;
      EXPECT_TRUE(BitEqual(a[i].result.metrics.ise, b[i].result.metrics.ise)) << threads;
      EXPECT_TRUE(BitEqual(a[i].result.metrics.itae, b[i].result.metrics.itae)) << threads;
      EXPECT_TRUE(BitEqual(a[i].result.metrics.isc, b[i].result.metrics.isc)) << threads;
      EXPECT_EQ(a[i].saturated_samples, b[i].saturated_samples);
      ASSERT_EQ(a[i].ensemble.has_value(), b[i].ensemble.has_value());
      if (a[i].ensemble) {
        EXPECT_TRUE(BitEqual(a[i].ensemble->isc.median, b[i].ensemble->isc.median));
        EXPECT_TRUE(BitEqual(a[i].ensemble->ise.max, b[i].ensemble->ise.max));
      }
    }
  }
  // And equal to a plain serial Simulate() of the same configuration.
  const StudyRun& r = studies[0].runs[1];
  const SimulationResult direct = Simulate(r.config, r.options);
  EXPECT_TRUE(BitEqual(direct.metrics.isc, one.results()[0].runs[1].result.metrics.isc));
}

// Every byte of a run's outcome that the runner fills: the run, its kicks and its members.
std::string OutcomeBytes(const RunOutcome& o) {
  ByteWriter w;
  Encode(w, o.result);
  w.I64(o.saturated_samples);
  w.Bool(o.on_invariant);
  for (const SimulationResult& k : o.kick_sweep) Encode(w, k);
  for (const SimulationResult& m : o.member_results) Encode(w, m);
  for (char c : o.member_on_invariant) w.Bool(c != 0);
  w.Bool(o.ensemble.has_value());
  if (o.ensemble) {
    w.F64(o.ensemble->isc.median);
    w.F64(o.ensemble->ise.spread);
    w.F64(o.ensemble->itae.max);
  }
  return w.Take();
}

std::vector<std::string> SetBytes(const StudySet& set) {
  std::vector<std::string> out;
  for (const StudyResults& s : set.results())
    for (const RunOutcome& o : s.runs) out.push_back(OutcomeBytes(o));
  return out;
}

// Two studies that repeat each other's runs (another id, the same configuration and options):
// the repeated runs, kicks and ensembles are simulated once and shared, and every result is
// the one each run gets on its own, for any thread count.
TEST(StudyRunner, RepeatedRunsAreSimulatedOnceWithTheSameResults) {
  std::vector<Study> studies = SmallStudies();
  studies[0].runs[1].kick_sweep = {1e-13, 1e-11};
  Study copy = studies[0];
  copy.id = "copy";
  for (StudyRun& r : copy.runs) r.id += "_again";
  // The run "sign" again, with a kick of size 0: the run is shared, the kick (the same run
  // once more) is not, as only a run as specified counts its saturated samples.
  StudyRun kicked = ShortRun("kicked", Scheme::kStaSign, 6400, 160);
  kicked.roundoff.enabled = false;
  kicked.kick_sweep = {0.0};
  kicked.kick_sweep_target = studies[0].runs[2].kick_sweep_target;
  copy.runs.push_back(kicked);
  studies.push_back(copy);
  RunnerOptions plain{1, false};
  plain.memo = false;
  const StudySet alone = StudySet::Run(studies, plain);
  const std::vector<std::string> expected = SetBytes(alone);
  for (int threads : {1, 2, 4}) {
    for (bool memo : {false, true}) {
      RunnerOptions o{threads, false};
      o.memo = memo;
      const StudySet set = StudySet::Run(studies, o);
      EXPECT_EQ(SetBytes(set), expected) << threads << " threads, memo " << memo;
      // The copy's runs, kicks and ensembles repeat the first study's; only the kick is new.
      const long all = alone.Simulations();
      EXPECT_EQ(set.Simulations(), memo ? (all - 2) / 2 + 1 : all) << threads;
    }
  }
  const auto& a = alone.results();
  EXPECT_EQ(OutcomeBytes(a[0].runs[2]), OutcomeBytes(a[1].runs[2]));  // the premise
  EXPECT_FALSE(a[0].runs[2].members.empty());
}

// The ladders and the traces share one pool: each lands in its own slot, equal to the ladder
// run on its own, for any thread count.
TEST(StudyRunner, LaddersAndTracesAreTheSameForAnyThreadCount) {
  std::vector<Study> studies = SmallStudies();
  Study& s = studies[0];
  for (int k = 0; k < 3; ++k) {
    ConvergenceSpec c;
    c.id = "ladder" + std::to_string(k);
    c.config = s.runs[k].config;
    c.options = s.runs[k].options;
    c.dts = {1e-3, 5e-4, 2.5e-4};
    s.convergence.push_back(c);
  }
  for (const char* run : {"bl", "sign", "ii2"}) {
    TraceSpec t;
    t.id = t.label = t.run = run;
    s.traces.push_back(t);
  }
  auto bytes = [](const StudyResults& r) {
    ByteWriter w;
    for (const ConvergenceReport& c : r.convergence) {
      for (const ConvergenceRow& row : c.rows) Encode(w, row.result);
      Encode(w, c.reference.result);
    }
    for (const TraceOutcome& t : r.traces)
      for (const auto& [name, v] : t.signals) {
        w.Str(name);
        for (double x : v) w.F64(x);
      }
    return w.Take();
  };
  RunnerOptions one{1, false};
  one.figures = true;
  const StudySet serial = StudySet::Run(studies, one);
  const StudyResults& r = serial.results()[0];
  ASSERT_EQ(r.convergence.size(), 3u);
  ASSERT_EQ(r.traces.size(), 3u);
  ConvergenceOptions co;
  co.dts = s.convergence[2].dts;
  co.threads = 1;
  const ConvergenceReport direct =
      RunConvergence(s.convergence[2].config, s.convergence[2].options, co);
  ASSERT_EQ(direct.rows.size(), r.convergence[2].rows.size());
  for (std::size_t i = 0; i < direct.rows.size(); ++i)
    EXPECT_TRUE(
        BitEqual(direct.rows[i].result.metrics.isc, r.convergence[2].rows[i].result.metrics.isc));
  // Each trace in its own slot: the recorded e1 of its run, from t = 0.
  for (std::size_t k = 0; k < r.traces.size(); ++k) {
    const StudyRun& run = *s.FindRun(s.traces[k].run);
    std::vector<double> e1;
    Recording rec;
    rec.every = 0;
    rec.sink = [&](const TrajectorySample& x) { e1.push_back(x.out.e1); };
    SimulationOptions from0 = run.options;
    from0.t_from = 0;
    Simulate(run.config, from0, &rec);
    ASSERT_FALSE(e1.empty());
    EXPECT_EQ(r.traces[k].signals.at("e1"), e1) << s.traces[k].run;
  }
  for (int threads : {2, 4}) {
    RunnerOptions o{threads, false};
    o.figures = true;
    EXPECT_EQ(bytes(StudySet::Run(studies, o).results()[0]), bytes(r)) << threads;
  }
}

// The runs, their kicks and their members are counted before anything is planned; past the
// limit the set refuses to run, naming the study's file.
TEST(StudyRunner, WorkBeyondTheLimitIsRefusedBeforeAnythingRuns) {
  std::vector<Study> studies = SmallStudies();
  studies[0].path = "s.toml";
  studies[0].runs[0].kick_sweep = {1e-12, 1e-11, 1e-10};
  const WorkCount w = StudyRunsWork(studies[0]);
  const double members =
      RoundoffMemberCount(studies[0].runs[2].config, studies[0].runs[2].options,
                          RoundoffOptions{}) +
      RoundoffMemberCount(studies[0].runs[3].config, studies[0].runs[3].options, RoundoffOptions{});
  EXPECT_EQ(w.runs, 5 + 3 + members);
  RunnerOptions o{1, false};
  o.limits.runs = static_cast<long>(w.runs) - 1;
  try {
    StudySet::Run(studies, o);
    ADD_FAILURE() << "ran past the limit";
  } catch (const WorkLimitError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("s.toml: the study's runs need ", 0), 0u) << e.what();
    EXPECT_NE(std::string(e.what()).find("(--max-runs raises it)"), std::string::npos);
  }
  o.limits.runs = static_cast<long>(w.runs);
  EXPECT_EQ(StudySet::Run(studies, o).results()[0].runs.size(), 5u);
  // Two studies within the limit each, past it together.
  studies.push_back(studies[0]);
  studies[1].id = "t";
  try {
    StudySet::Run(studies, o);
    ADD_FAILURE() << "ran past the limit";
  } catch (const WorkLimitError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("the 2 studies together need ", 0), 0u) << e.what();
  }
}

// Every embedded study (the paper's, with their maps as reproduce runs them, and the examples)
// stays well inside the default limits: at most a tenth of each.
TEST(StudyRunner, EmbeddedStudiesAreWellInsideTheDefaultLimits) {
  namespace fs = std::filesystem;
  const fs::path root = OBSVERIFY_SOURCE_DIR;
  std::vector<Study> studies = LoadStudies((root / "data/studies").string());
  for (const auto& e : fs::directory_iterator(root / "examples"))
    if (e.path().extension() == ".toml") studies.push_back(LoadStudy(e.path().string()));
  WorkCount total, largest_map;
  for (const Study& s : studies) {
    total.Add(StudyRunsWork(s));
    for (const MapSpec& m : s.maps) {
      const WorkCount w = MapWork(m.options);  // every map, reported or not
      total.Add(w);
      if (w.runs > largest_map.runs) largest_map = w;
    }
  }
  std::cout << "embedded studies: " << total.runs << " simulations, " << total.steps
            << " steps; the largest map " << largest_map.runs << " simulations, "
            << largest_map.steps << " steps\n";
  EXPECT_GT(total.runs, 1000);
  EXPECT_LE(total.runs, kDefaultMaxRuns / 10.0);
  EXPECT_LE(total.steps, kDefaultMaxTotalSteps / 10.0);
}

// A study whose runs would take some 3e10 steps is one error line naming the file, at once.
TEST(StudyCli, WorkBeyondTheLimitIsOneErrorLine) {
  const std::string path = (test_support::TempDir("files") / "long.toml").string();
  std::ofstream(path) << R"([study]
id = "long"

[[run]]
id = "a"
scheme = "ii"
kp = 1600
kv = 400
dt = 1e-6
T = 1000
kick_sweep = [1e-15, 1e-14, 1e-13, 1e-12, 1e-11, 1e-10, 1e-9, 1e-8, 1e-7, 1e-6,
              2e-15, 2e-14, 2e-13, 2e-12, 2e-11, 2e-10, 2e-9, 2e-8, 2e-7, 2e-6,
              3e-15, 3e-14, 3e-13, 3e-12, 3e-11, 3e-10, 3e-9, 3e-8, 3e-7, 3e-6]
)";
  const auto r = test_support::RunCli({"study", path, "--json"});
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_EQ(r.out, "");
  EXPECT_EQ(test_support::Lines(r.err), 1) << r.err;
  EXPECT_EQ(r.err, "obsverify: error: " + path +
                       ": the study's runs need 3.1e+10 steps in all (T / dt summed over the "
                       "simulations), more than the limit of 20000000000 (--max-total-steps "
                       "raises it)\n");
  const auto runs = test_support::RunCli({"study", path, "--max-runs", "30"});
  EXPECT_EQ(runs.status, 2);
  EXPECT_NE(runs.err.find(": the study's runs need 31 simulations, more than the limit of 30"),
            std::string::npos)
      << runs.err;
}

// A study's own runs and their kicks are batched like a map's (studies/watched_run.h,
// SimulateWatchedBatch): runs of one STA scheme and grid share lanes. Each run is still its own
// SimulateWatched(), bit for bit and with its saturated-sample count, and each kick its own
// Simulate(), whatever the batching or the thread count.
TEST(StudyRunner, BatchedRunsAreTheSeparateRunsBitForBit) {
  Study s;
  s.id = "sweep";
  for (int k = 0; k < 11; ++k)
    s.runs.push_back(ShortRun("bl" + std::to_string(k), Scheme::kStaBoundaryLayer, 900 + 500 * k,
                              160 + 100 * k, 1e-3));
  s.runs.push_back(ShortRun("ii", Scheme::kIi, 1600, 400, 1e-3));
  s.runs.push_back(ShortRun("fine", Scheme::kStaBoundaryLayer, 6400, 160, 5e-4));
  s.runs[2].kick_sweep = {1e-15, 1e-13, 1e-11, 1e-9};
  const std::vector<Study> studies{s};
  int saturating = 0;
  for (int threads : {1, 3}) {
    const StudySet set = StudySet::Run(studies, {threads, false});
    const auto& runs = set.results()[0].runs;
    ASSERT_EQ(runs.size(), s.runs.size());
    for (std::size_t i = 0; i < runs.size(); ++i) {
      const WatchedRun w = SimulateWatched(s.runs[i].config, s.runs[i].options);
      ASSERT_TRUE(w.result.ok()) << w.result.message;
      EXPECT_TRUE(BitEqual(runs[i].result.metrics.ise, w.result.metrics.ise)) << s.runs[i].id;
      EXPECT_TRUE(BitEqual(runs[i].result.metrics.itae, w.result.metrics.itae)) << s.runs[i].id;
      EXPECT_TRUE(BitEqual(runs[i].result.metrics.isc, w.result.metrics.isc)) << s.runs[i].id;
      EXPECT_TRUE(BitEqual(runs[i].result.path.u_tv, w.result.path.u_tv)) << s.runs[i].id;
      EXPECT_EQ(runs[i].result.stats.steps, w.result.stats.steps) << s.runs[i].id;
      EXPECT_EQ(runs[i].saturated_samples, w.saturated_samples) << s.runs[i].id;
      EXPECT_EQ(runs[i].on_invariant, w.on_invariant) << s.runs[i].id;
      saturating += w.saturated_samples > 0;
    }
    const StudyRun& kicked = s.runs[2];
    ASSERT_EQ(runs[2].kick_sweep.size(), kicked.kick_sweep.size());
    for (std::size_t k = 0; k < kicked.kick_sweep.size(); ++k) {
      const RoundoffMember m{Arithmetic::kPlain, kicked.kick_sweep_target, kicked.kick_sweep[k]};
      const SimulationResult direct = Simulate(m.Apply(kicked.config), kicked.options);
      EXPECT_TRUE(BitEqual(runs[2].kick_sweep[k].metrics.isc, direct.metrics.isc)) << k;
      EXPECT_TRUE(BitEqual(runs[2].kick_sweep[k].metrics.ise, direct.metrics.ise)) << k;
    }
  }
  EXPECT_GT(saturating, 0);  // the counts compared are not all zero
  // The premise of the comparison above: these jobs, laid out as the runner lays them out (each
  // run, then its kicks), do form lane batches. bl0, bl1, bl2, its four kicks and bl3 fill the
  // first batch of 8, bl4..bl10 the second; the finer grid is a lane batch of its own and the
  // I&I no lane batch.
  std::vector<SimulationJob> jobs;
  for (std::size_t i = 0; i < s.runs.size(); ++i) {
    jobs.push_back({s.runs[i].config, s.runs[i].options});
    for (double kick : s.runs[i].kick_sweep) {
      const RoundoffMember m{Arithmetic::kPlain, s.runs[i].kick_sweep_target, kick};
      jobs.push_back({m.Apply(s.runs[i].config), s.runs[i].options});
    }
  }
  const std::vector<MemberBatch> batches = BatchJobs(jobs);
  int in_lanes = 0, lane_batches = 0;
  for (const MemberBatch& b : batches) {
    if (!b.lanes) continue;
    in_lanes += static_cast<int>(b.members.size());
    ++lane_batches;
  }
  EXPECT_EQ(in_lanes, 16);
  EXPECT_EQ(lane_batches, 3);
}

TEST(StudyRunner, ResolvesReferences) {
  const std::vector<Study> studies = SmallStudies();
  const StudySet set = StudySet::Run(studies, {0, false});
  std::string why;
  EXPECT_TRUE(set.Measured("s/bl.ise", &why)) << why;
  EXPECT_TRUE(set.Measured("s/sign.isc.median", &why)) << why;
  EXPECT_FALSE(set.Measured("s/bl.isc.median", &why));  // no ensemble on that run
  EXPECT_FALSE(set.Measured("s/nope.ise", &why));
  EXPECT_FALSE(set.Measured("t/bl.ise", &why));
  EXPECT_FALSE(set.Measured("s/bl", &why));
}

TEST(Convergence, ObservedOrderOfKnownSequences) {
  // f(h) = 1 + h: order 1; f(h) = 1 + h^2: order 2, with a constant and a varying ratio.
  auto f1 = [](double h) { return 1 + h; };
  auto f2 = [](double h) { return 1 + 3 * h * h; };
  EXPECT_NEAR(*ObservedOrder(f1(0.25), f1(0.5), f1(1), 2, 2).p, 1, 1e-12);
  EXPECT_NEAR(*ObservedOrder(f2(0.25), f2(0.5), f2(1), 2, 2).p, 2, 1e-9);
  EXPECT_NEAR(*ObservedOrder(f2(0.1), f2(0.3), f2(0.6), 3, 2).p, 2, 1e-6);
  const OrderEstimate osc = ObservedOrder(1.0, 1.1, 0.9, 2, 2);
  EXPECT_TRUE(osc.oscillatory);
  EXPECT_FALSE(ObservedOrder(1, 1, 1, 2, 2).p);
}

TEST(Convergence, EulerIsFirstOrderOnTheSmoothIiLoop) {
  // The I&I loop is smooth (no sign), and with h below the friction term's Euler limit
  // (0.365 ms) Euler must show its order 1.
  LoopConfig c;
  c.scheme = Scheme::kIi;
  c.gains = {1600, 1100};
  SimulationOptions o;
  o.T = 5;
  ConvergenceOptions co;
  co.dts = {2e-4, 1e-4, 5e-5, 2.5e-5};
  std::string error;
  ASSERT_TRUE(ValidateConvergence(c, o, co, &error)) << error;
  const ConvergenceReport r = RunConvergence(c, o, co);
  ASSERT_EQ(r.rows.size(), 4u);
  for (int m : {0, 1, 2}) {
    ASSERT_TRUE(r.metrics[m].order.p) << kMetricNames[m] << ": " << r.metrics[m].order.note;
    EXPECT_NEAR(*r.metrics[m].order.p, 1.0, 0.1) << kMetricNames[m];
    ASSERT_TRUE(r.metrics[m].richardson);
    ASSERT_TRUE(r.metrics[m].gci);
    // The extrapolate lies beyond the finest value, on the side the ladder moves to.
    const double f1 = MetricValue(r.rows[3].result.metrics, m);
    const double f2 = MetricValue(r.rows[2].result.metrics, m);
    EXPECT_GT((*r.metrics[m].richardson - f1) * (f1 - f2), 0);
  }
  // Without the CVODE solver the reference degrades with a note, never silently.
  if (!r.reference.available) {
    EXPECT_FALSE(r.reference.note.empty());
  }
}

TEST(Convergence, RejectsBadLadders) {
  LoopConfig c;
  c.scheme = Scheme::kIi;
  SimulationOptions o;
  std::string error;
  EXPECT_FALSE(ValidateConvergence(c, o, {{}, "", 1.25, 0}, &error));
  EXPECT_FALSE(ValidateConvergence(c, o, {{1e-3, 1e-3}, "", 1.25, 0}, &error));
  EXPECT_FALSE(ValidateConvergence(c, o, {{1e-3, -1}, "", 1.25, 0}, &error));
  EXPECT_FALSE(ValidateConvergence(c, o, {{7e-3}, "", 1.25, 0}, &error));  // not on the grid
}

TEST(Roundoff, SignStaOnItsSurfaceIsSensitiveBoundaryLayerOffItIsNot) {
  SimulationOptions o;
  o.dt = 1e-3;
  o.T = 5;
  LoopConfig sign;
  sign.scheme = Scheme::kStaSign;
  sign.gains = {2500, 100};
  sign.L = 20;
  RoundoffOptions ro;
  ro.realisations = {Arithmetic::kPlain};
  ro.targets = {KickTarget::kXh2};
  ro.magnitudes = {0, 1e-14};
  ro.departure_points = 0;  // the kicks at t = 0 only: every member chatters from the start
  auto run = [&](const LoopConfig& c) {
    const SimulationResult base = Simulate(c, o);
    std::vector<SimulationResult> members;
    for (const RoundoffMember& m : RoundoffMembers(c, o, ro))
      members.push_back(Simulate(m.Apply(c), m.Apply(o)));
    return SummariseEnsemble(base, members);
  };
  const EnsembleSummary s = run(sign);
  EXPECT_TRUE(s.sensitive);
  EXPECT_FALSE(s.isc.base_inside);  // the exact start does not chatter, every member does
  EXPECT_GT(s.isc.min, 1.2 * s.isc.base);
  EXPECT_EQ(s.isc_modes.exact_mode, -1);  // the exact run is outside every mode
  LoopConfig bl = sign;
  bl.scheme = Scheme::kStaBoundaryLayer;
  bl.xh2_0 = 2;
  const EnsembleSummary b = run(bl);
  EXPECT_FALSE(b.sensitive);
  EXPECT_LT(b.isc.spread, 1e-9);
  EXPECT_EQ(b.isc_modes.cls, RoundoffClass::kRobust);
  // One ulp of xh2(0) = 2 is eps max(2, scale 1); the plain realisation's first member is the
  // mirror of the first kick, then +1 ulp, then -1e-14 (the signs alternate).
  const std::vector<RoundoffMember> m = RoundoffMembers(bl, o, ro);
  ASSERT_EQ(m.size(), 3u);
  EXPECT_EQ(m[0].delta, -2 * std::numeric_limits<double>::epsilon());
  EXPECT_EQ(m[1].delta, 2 * std::numeric_limits<double>::epsilon());
  EXPECT_EQ(m[2].delta, -1e-14);
}

}  // namespace
}  // namespace obsverify
