// Study files, ensembles, maps, claims and verify on a model other than the pendulum: the relay
// of data/studies/relay.toml through the runner and the command line, and a small decay model
// of this file through the same interfaces.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

#include "reports/model_sections.h"
#include "solvers/systems/relay_model.h"
#include "solvers/systems/table_model_config.h"
#include "studies/model_map.h"
#include "studies/model_roundoff.h"
#include "studies/runner/study_runner.h"
#include "studies/spec/study_file.h"
#include "tests/cli_run.h"
#include "verify/verifier.h"

namespace obsverify {
namespace {

namespace fs = std::filesystem;
using test_support::RunCli;

const std::string kSource = OBSVERIFY_SOURCE_DIR;
const std::string kRelayStudy = kSource + "/data/studies/relay.toml";

// x' = -a x under explicit Euler, x(0) = x0; metrics x_end and its error against exp(-a T).
struct DecayConfig {
  double a = 1, x0 = 1;
};

constexpr Parameter<DecayConfig> kDecayRows[] = {
    {.row = {.name = "a", .key = "a", .flag = "a", .axis = true, .positive = true},
     .get = [](const DecayConfig& c) { return c.a; },
     .set = [](DecayConfig& c, double v) { c.a = v; }},
    {.row = {.name = "x0", .key = "x0", .flag = "x0"},
     .get = [](const DecayConfig& c) { return c.x0; },
     .set = [](DecayConfig& c, double v) { c.x0 = v; }},
};

ModelRunResult SimulateDecay(const DecayConfig& c, const TimedKick& kick,
                             const SimulationOptions& o, const ModelRecording*) {
  ModelRunResult r;
  const long n = GridSteps(o.T, o.dt);
  double x = c.x0;
  if (kick.active()) x = Kicked(kick, x);
  for (long i = 0; i < n; ++i) x -= o.dt * c.a * x;
  r.status = SimulationStatus::kOk;
  r.message.clear();
  r.t_end = o.T;
  r.metrics = {x, std::abs(x - c.x0 * std::exp(-c.a * o.T))};
  return r;
}

const Model& DecayModel() {
  static const Model m = [] {
    Model d;
    d.name = "decay";
    d.description = "x' = -a x";
    d.parameters = RowsOf<DecayConfig>(kDecayRows);
    d.states = {{"x", true, "the state"}};
    d.metrics = {{"x_end", "", "x(T)"}, {"err", "", "|x(T) - x0 exp(-a T)|"}};
    d.make = [] {
      return std::make_unique<TableModelConfig<DecayConfig>>(
          &DecayModel(), kDecayRows, ModelFunctions<DecayConfig>{nullptr, &SimulateDecay});
    };
    return d;
  }();
  return m;
}

std::string Write(const std::string& name, const std::string& text) {
  const fs::path p = test_support::TempDir("files") / name;
  std::ofstream(p) << text;
  return p.string();
}

StudySet RunStudies(const std::vector<Study>& studies, int threads) {
  RunnerOptions o;
  o.threads = threads;
  return StudySet::Run(studies, o);
}

TEST(ModelStudies, RelayStudyRunsThroughTheRunner) {
  const std::vector<Study> studies{LoadStudy(kRelayStudy)};
  const Study& s = studies[0];
  EXPECT_TRUE(s.runs.empty());  // nothing of it goes down the pendulum's path
  ASSERT_EQ(s.model_runs.size(), 8u);
  EXPECT_EQ(&s.model_runs[0].config->model(), &RelayModel());
  const StudySet set = RunStudies(studies, 2);
  std::string why;
  // Explicit Euler's 2-cycle: peak to peak k h.
  const auto x_pp = set.Measured("relay/sign.x_pp", &why);
  ASSERT_TRUE(x_pp) << why;
  EXPECT_NEAR(*x_pp, 1 * 0.03, 1e-12);
  // The implicit Euler lands on 0 at step ceil(1 / 0.03) = 34 and stays.
  EXPECT_EQ(set.Measured("relay/implicit.zero_step", &why).value_or(-1), 34);
  EXPECT_EQ(set.Measured("relay/implicit_window.x_sup", &why).value_or(-1), 0.0);
  EXPECT_EQ(set.Measured("relay/implicit_d.x_sup", &why).value_or(-1), 0.0);
  // cvode-bdf with Filippov sliding: ise = x0^3 / (3 k).
  EXPECT_NEAR(set.Measured("relay/cvode.ise", &why).value_or(-1), 1.0 / 3, 1e-4);
  // The boundary layer's error halves with h (a derived row and the ladder's order).
  EXPECT_NEAR(set.Measured("relay/bl_ratio", &why).value_or(-1), 2, 0.01);
  EXPECT_NEAR(set.Measured("relay/bl_ladder.x_sup.order", &why).value_or(-1), 1, 0.01);
  EXPECT_FALSE(set.Measured("relay/sign.no_such_metric", &why));
  EXPECT_NE(why.find("unknown metric 'no_such_metric'"), std::string::npos) << why;
  EXPECT_EQ(set.Published("relay/sign.x_pp", &why).value_or(-1), 0.03);
}

TEST(ModelStudies, EnsembleKicksEveryKickableStateByOneUlpBothWays) {
  const std::unique_ptr<ModelConfig> base = DecayModel().make();
  base->SetReal(1, 3.0);  // x0
  std::string note;
  const std::vector<ModelRoundoffMember> members =
      ModelRoundoffMembers(DecayModel(), ModelRoundoffOptions{}, &note);
  ASSERT_EQ(members.size(), 10u);  // one state, five sizes, two signs
  EXPECT_NE(note.find("plain members only"), std::string::npos) << note;
  const double ulp = std::numeric_limits<double>::epsilon() * 3.0;
  EXPECT_EQ(members[0].Apply(*base, 1.0)->GetReal(1), 3.0 + ulp);
  EXPECT_EQ(members[1].Apply(*base, 1.0)->GetReal(1), 3.0 - ulp);
  EXPECT_EQ(members[0].Label(DecayModel()), "x+1ulp");
  EXPECT_EQ(members[3].Label(DecayModel()), "x-1e-15");
}

TEST(ModelStudies, RelayEnsembleClasses) {
  const std::vector<Study> studies{LoadStudy(kRelayStudy)};
  const StudySet set = RunStudies(studies, 2);
  const StudyResults& r = *set.Find("relay");
  const int x_pp = RelayModel().MetricIndex("x_pp");
  // From x0 = 1 every member chatters like the exact run: robust.
  const ModelRunOutcome& sign = r.model_runs[0];
  ASSERT_TRUE(sign.ensemble);
  EXPECT_EQ(sign.ensemble->members, 10);
  EXPECT_EQ(sign.ensemble->metrics[x_pp]->analysis.cls, RoundoffClass::kRobust);
  // From x0 = 0 the exact run stays on x = 0, every member chatters: singular.
  const ModelRunOutcome& zero = r.model_runs[1];
  ASSERT_TRUE(zero.ensemble);
  EXPECT_TRUE(zero.result.on_invariant);
  EXPECT_EQ(zero.ensemble->metrics[x_pp]->analysis.cls, RoundoffClass::kSingular);
  EXPECT_NEAR(zero.ensemble->metrics[x_pp]->median, 0.03, 1e-12);
  EXPECT_EQ(*zero.Metric(RelayModel(), "x_pp.min", nullptr), zero.ensemble->metrics[x_pp]->min);
}

TEST(ModelStudies, RelayMapOverKAndH) {
  const std::vector<Study> studies{LoadStudy(kRelayStudy)};
  const StudySet set = RunStudies(studies, 2);
  const StudyResults& r = *set.Find("relay");
  ASSERT_EQ(r.model_maps.size(), 1u);
  const MapResult& m = r.model_maps[0];
  ASSERT_EQ(m.points.size(), 16u);
  for (const MapPoint& p : m.points) {
    ASSERT_TRUE(p.ok) << p.reason;
    EXPECT_NEAR(*p.exact, 1.0, 1e-9) << "k = " << p.x << ", h = " << p.y;  // x_pp = k h
  }
  // The runner's map equals the map run alone, point by point.
  const MapResult alone = RunModelMap(studies[0].model_maps[0].options, 1);
  for (std::size_t i = 0; i < m.points.size(); ++i)
    EXPECT_EQ(*m.points[i].exact, *alone.points[i].exact);
}

TEST(ModelStudies, MapOfAModelOfThisFile) {
  ModelMapOptions o;
  o.config = DecayModel().make();
  o.options.T = 1;
  std::string error;
  ASSERT_TRUE(ResolveModelMapAxis(DecayModel(), "a", &o.x, &error)) << error;
  ASSERT_TRUE(ResolveModelMapAxis(DecayModel(), "dt", &o.y, &error)) << error;
  EXPECT_FALSE(ResolveModelMapAxis(DecayModel(), "x0", &o.y, &error));  // not an axis row
  EXPECT_NE(error.find("not an axis of model 'decay' (dt, a)"), std::string::npos) << error;
  o.x.values = {1, 2};
  o.y.values = {0.1, 0.05};
  o.metric = 1;  // err
  ASSERT_TRUE(o.IsValid(&error)) << error;
  const MapResult m = RunModelMap(o, 2);
  ASSERT_EQ(m.points.size(), 4u);
  // Explicit Euler: halving h halves the error (order 1), at each a.
  for (std::size_t ix = 0; ix < 2; ++ix)
    EXPECT_NEAR(*m.At(ix, 0).exact / *m.At(ix, 1).exact, 2, 0.25);
  EXPECT_NEAR(*m.At(1, 0).exact, std::abs(std::pow(1 - 0.2, 10) - std::exp(-2.0)), 1e-15);
}

TEST(ModelStudies, ThreadCountChangesNothing) {
  const test_support::CliRun one =
      RunCli({"study", kRelayStudy, "--json", "--threads", "1", "--no-progress"}, "t1");
  const test_support::CliRun two =
      RunCli({"study", kRelayStudy, "--json", "--threads", "2", "--no-progress"}, "t2");
  ASSERT_EQ(one.status, 0) << one.err;
  ASSERT_EQ(two.status, 0) << two.err;
  EXPECT_EQ(one.out, two.out);
  EXPECT_NE(one.out.find("\"model_runs\""), std::string::npos);
  EXPECT_NE(one.out.find("\"x_pp\""), std::string::npos);
}

TEST(ModelStudies, VerifyClaimsFileAlone) {
  const test_support::CliRun r = RunCli(
      {"verify", "--claims", kSource + "/data/claims_relay.toml", "--json", "--no-progress"});
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["summary"]["total"], 12);
  EXPECT_EQ(j["summary"]["unexpected"], 0);
  EXPECT_EQ(j["summary"]["reproduced_generic"], 1);
  for (const auto& c : j["claims"])
    EXPECT_EQ(c["id"].get<std::string>().rfind("relay.", 0), 0u) << c["id"];  // that file alone
}

TEST(ModelStudies, FalseClaimDiffers) {
  const std::unique_ptr<Verification> v = Verification::Run(
      kSource + "/data", RunnerOptions{2, false}, kSource + "/tests/data/claims_relay_false.toml");
  ASSERT_EQ(v->results().size(), 2u);
  for (const ClaimResult& r : v->results()) {
    EXPECT_EQ(r.judgement.verdict, Verdict::kDiffers) << r.claim->id << ": " << r.note;
    EXPECT_TRUE(r.unexpected());
  }
  const test_support::CliRun cli =
      RunCli({"verify", "--claims", kSource + "/tests/data/claims_relay_false.toml", "--strict",
              "--no-progress"});
  EXPECT_EQ(cli.status, 1) << cli.err;
  EXPECT_NE(cli.out.find("differs        relay.false_order"), std::string::npos) << cli.out;
}

constexpr const char* kHead = R"(
[study]
id = "mine"

[defaults]
model = "relay"
dt = 0.01
T = 1
)";

std::string LoadError(const std::string& body) {
  const std::string path = Write("study.toml", std::string(kHead) + body);
  try {
    LoadStudy(path);
  } catch (const DataFileError& e) {
    return e.what();
  }
  return "loaded";
}

TEST(ModelStudies, ErrorsNameFileLineAndKey) {
  const std::string unknown_metric = LoadError(R"(
[[run]]
id = "a"
published = { x_pp = "0.01", ise_total = "1" }
)");
  EXPECT_NE(unknown_metric.find("study.toml:12: run 'a': unknown metric 'ise_total' (model 'relay' "
                                "has ise, x_sup, x_pp"),
            std::string::npos)
      << unknown_metric;
  const std::string other_model = LoadError(R"(
[[run]]
id = "a"
kp = 400
)");
  EXPECT_NE(other_model.find("study.toml:12: run 'a': unknown key 'kp' (model 'relay' has "),
            std::string::npos)
      << other_model;
  const std::string bad_value = LoadError(R"(
[[run]]
id = "a"
scheme = "bl"
k = -1
)");
  EXPECT_NE(bad_value.find("study.toml:13: run 'a': k = -1: must be > 0"), std::string::npos)
      << bad_value;
  const std::string bad_model = LoadError(R"(
[[run]]
id = "a"
model = "pendulm"
)");
  EXPECT_NE(bad_model.find("study.toml:12: [[run]]: unknown model 'pendulm' (pendulum, relay"),
            std::string::npos)
      << bad_model;
  const std::string bad_axis = LoadError(R"(
[[map]]
id = "m"
x = { key = "scheme", values = [1, 2] }
y = { key = "dt", values = [0.01] }
metric = "x_pp"
)");
  EXPECT_NE(bad_axis.find("study.toml:12: map 'm': x: 'scheme' is not an axis of model 'relay'"),
            std::string::npos)
      << bad_axis;
  const std::string bad_map_metric = LoadError(R"(
[[map]]
id = "m"
x = { key = "k", values = [1, 2] }
y = { key = "dt", values = [0.01] }
metric = "isc"
)");
  EXPECT_NE(bad_map_metric.find("study.toml:14: map 'm': unknown metric 'isc' (model 'relay' has"),
            std::string::npos)
      << bad_map_metric;
  std::string many = "[[map]]\nid = \"m\"\nmetric = \"x_pp\"\nx = { key = \"k\", values = [";
  for (int i = 1; i <= 101; ++i) many += std::to_string(i) + (i < 101 ? ", " : "] }\n");
  many += "y = { key = \"nu\", values = [";
  for (int i = 1; i <= 100; ++i) many += std::to_string(i) + (i < 100 ? ", " : "] }\n");
  const std::string too_large = LoadError(many);
  EXPECT_NE(too_large.find("study.toml:9: map 'm': more than 10000 points"), std::string::npos)
      << too_large;
  // On the command line: one line, exit 2.
  const test_support::CliRun cli =
      RunCli({"study", Write("cli.toml", std::string(kHead) + "[[run]]\nid = \"a\"\nkp = 1\n")});
  EXPECT_EQ(cli.status, 2);
  EXPECT_NE(cli.err.find("obsverify: error: "), std::string::npos) << cli.err;
  EXPECT_NE(cli.err.find("cli.toml:11: run 'a': unknown key 'kp'"), std::string::npos) << cli.err;
}

TEST(ModelStudies, RoundoffAndMapCommandsTakeTheModel) {
  const test_support::CliRun r =
      RunCli({"roundoff", "--model", "relay", "--scheme", "sign", "--k", "1", "--x0", "0", "--dt",
              "0.03", "--T", "3", "--from", "2.1", "--json", "--threads", "2"});
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["model"], "relay");
  EXPECT_EQ(j["roundoff"]["members"], 10);
  EXPECT_EQ(j["roundoff"]["metrics"]["x_pp"]["class"], "singular");
  EXPECT_NE(r.err.find("plain members only"), std::string::npos) << r.err;
  const test_support::CliRun other =
      RunCli({"roundoff", "--model", "relay", "--kp", "3", "--dt", "0.03", "--T", "3"}, "kp");
  EXPECT_EQ(other.status, 2);
  EXPECT_NE(other.err.find("--kp is not a parameter of model 'relay'"), std::string::npos)
      << other.err;
  const test_support::CliRun map = RunCli({"map", kRelayStudy, "--json", "--threads", "2"}, "map");
  ASSERT_EQ(map.status, 0) << map.err;
  const nlohmann::json m = nlohmann::json::parse(map.out);
  ASSERT_EQ(m["maps"].size(), 1u);
  EXPECT_EQ(m["maps"][0]["model"], "relay");
  EXPECT_EQ(m["maps"][0]["points"].size(), 16u);
}

TEST(ModelStudies, ModelEntriesCountInTheLimitsOfTheWork) {
  const Study s = LoadStudy(kRelayStudy);
  // 8 runs, two with 10 members; 4 ladder steps; 16 map points.
  EXPECT_EQ(StudyRunsWork(s).runs, 8 + 20 + 4 + 16);
  const test_support::CliRun r =
      RunCli({"study", kRelayStudy, "--max-runs", "47", "--no-progress"}, "limit");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("relay.toml: the study's runs need 48 simulations, more than the limit "
                       "of 47 (--max-runs raises it)"),
            std::string::npos)
      << r.err;
}

TEST(ModelStudies, PendulumEntriesBesideModelEntries) {
  // A pendulum run says model = "pendulum" explicitly, next to a relay run.
  const std::string path = Write("mixed.toml", R"(
[study]
id = "mixed"

[[run]]
id = "p"
model = "pendulum"
scheme = "ii"
T = 1

[[run]]
id = "r"
model = "relay"
dt = 0.01
T = 2
from = 1.5
)");
  const std::vector<Study> studies{LoadStudy(path)};
  ASSERT_EQ(studies[0].runs.size(), 1u);
  ASSERT_EQ(studies[0].model_runs.size(), 1u);
  const StudySet set = RunStudies(studies, 2);
  std::string why;
  EXPECT_TRUE(set.Measured("mixed/p.ise", &why)) << why;
  EXPECT_NEAR(set.Measured("mixed/r.x_pp", &why).value_or(-1), 0.01, 1e-12) << why;
}

TEST(ModelStudies, ReportTablesOfAModelStudy) {
  const std::vector<Study> studies{LoadStudy(kRelayStudy)};
  const StudySet set = RunStudies(studies, 2);
  const std::string text = reports::ModelEntriesText(*set.Find("relay"));
  EXPECT_NE(text.find("Runs of model relay"), std::string::npos) << text;
  EXPECT_NE(text.find("x_pp: paper 0.0300, reproduced"), std::string::npos) << text;
  EXPECT_NE(text.find("Ladder "), std::string::npos);
  EXPECT_NE(text.find("Map "), std::string::npos);
  const nlohmann::json j = reports::ModelEntriesJson(*set.Find("relay"));
  EXPECT_EQ(j["model_runs"][0]["model"], "relay");
  EXPECT_EQ(j["model_runs"][0]["parameters"]["k"], 1.0);
  EXPECT_EQ(j["model_runs"][0]["roundoff"]["metrics"]["x_pp"]["class"], "robust");
}

std::string ReadText(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), {});
}

std::size_t Count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t p = text.find(what); p != std::string::npos; p = text.find(what, p + 1)) ++n;
  return n;
}

TEST(ModelStudies, MapCsvOfTheRelay) {
  const fs::path csv = test_support::TempDir("csv") / "kh.csv";
  const test_support::CliRun r =
      RunCli({"map", kRelayStudy, "--csv", csv.string(), "--json", "--threads", "2"}, "csv");
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string text = ReadText(csv);
  ASSERT_EQ(Count(text, "\n"), 17u) << text;  // the header and 16 points
  EXPECT_EQ(text.substr(0, text.find('\n')), "map,k,dt,status,x_pp/(k*dt),reason");
  // The first point (k = 0.5, h = 0.01) to the last bit of the JSON's value.
  const std::string row =
      text.substr(text.find('\n') + 1, text.find('\n', text.find('\n') + 1) - text.find('\n') - 1);
  const std::string head = "kh,0.5,0.01,ok,";
  ASSERT_EQ(row.substr(0, head.size()), head) << row;
  const std::string value = row.substr(head.size(), row.size() - head.size() - 1);
  EXPECT_EQ(row.back(), ',');  // no reason
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(std::stod(value), j["maps"][0]["points"][0]["value"].get<double>()) << row;
  EXPECT_NEAR(std::stod(value), 1.0, 1e-9);
}

TEST(ModelStudies, MapCsvRefusesMapsWithDifferentColumns) {
  const std::string path = Write("two_maps.toml", std::string(kHead) + R"(
[[map]]
id = "kh"
x = { key = "k", values = [1, 2] }
y = { key = "dt", values = [0.01] }
metric = "x_pp"

[[map]]
id = "nuh"
scheme = "bl"
x = { key = "nu", values = [1, 2] }
y = { key = "dt", values = [0.01] }
metric = "x_pp"
)");
  const fs::path csv = test_support::TempDir("two") / "out.csv";
  const test_support::CliRun r = RunCli({"map", path, "--csv", csv.string()}, "two");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("obsverify: error: --csv: maps 'kh' and 'nuh' of "), std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(csv));
  // One of them is written.
  const test_support::CliRun one =
      RunCli({"map", path, "--csv", csv.string(), "--map", "nuh"}, "one");
  ASSERT_EQ(one.status, 0) << one.err;
  EXPECT_EQ(ReadText(csv).substr(0, 29), "map,nu,dt,status,x_pp,reason\n");
}

TEST(ModelStudies, ReportShowsTheRelayStudyOnceWithItsHeatmap) {
  const fs::path data = test_support::TempDir("report_data");
  fs::create_directories(data / "studies");
  fs::copy_file(kRelayStudy, data / "studies" / "relay.toml");
  fs::copy_file(kSource + "/data/claims_relay.toml", data / "claims.toml");
  const fs::path out = data / "report";
  const test_support::CliRun r =
      RunCli({"reproduce", "--data", data.string(), "--out", out.string(), "--no-progress"}, "rep");
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string md = ReadText(out / "report.md");
  EXPECT_EQ(Count(md, "## Relay model: Chattering"), 1u) << md;
  EXPECT_EQ(Count(md, "Studies on other models"), 0u);
  // The section holds its runs, its ladder, its map and then its derived rows.
  const std::size_t heading = md.find("## Relay model: Chattering"),
                    runs = md.find("Runs of model"), ladder = md.find("Ladder boundary layer"),
                    map = md.find("Map explicit"), derived = md.find("x_sup(h) / x_sup(h / 2)");
  EXPECT_LT(heading, runs);
  EXPECT_LT(runs, ladder);
  EXPECT_LT(ladder, map);
  EXPECT_LT(map, derived);
  EXPECT_NE(derived, std::string::npos);
  EXPECT_TRUE(fs::exists(out / "plots" / "map_relay_kh.svg"));
  EXPECT_EQ(Count(md, "plots/map_relay_kh.svg"), 1u);
  EXPECT_NE(ReadText(out / "plots" / "map_relay_kh.svg").find("<rect class=\"cell\""),
            std::string::npos);
  EXPECT_EQ(ReadText(out / "tables" / "map_relay_kh.csv").substr(0, 35),
            "map,k,dt,status,x_pp/(k*dt),reason\n");
}

}  // namespace
}  // namespace obsverify
