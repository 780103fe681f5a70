// Parameter maps (studies/map.h, docs/study_format.md "Maps"): the file's grid is read strictly,
// a map's points are bit for bit the separate runs, ratios are member by member, failed points
// carry no number, the CSV, JSON and SVG have the shape the report relies on, and a map's size is
// bounded before anything is planned.
#include "studies/map.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "reports/map_report.h"
#include "reports/svg_heatmap.h"
#include "solvers/loop/simulate.h"
#include "studies/spec/study_file.h"
#include "studies/work_limits.h"
#include "tests/cli_run.h"

namespace obsverify {
namespace {

namespace fs = std::filesystem;
using reports::Heatmap;

std::string Write(const std::string& name, const std::string& text) {
  const fs::path p = test_support::TempDir("files") / name;
  std::ofstream(p) << text;
  return p.string();
}

// The message of loading `text` as a study file ("" when it loads).
std::string LoadError(const std::string& text) {
  try {
    LoadStudy(Write("m.toml", text));
  } catch (const DataFileError& e) {
    return e.what();
  }
  return "";
}

constexpr const char* kHead = R"([study]
id = "m"

[defaults]
T = 2
L = 20
)";

// A small map: (kp, kv) 2 x 2, sign over b.l., a 6-member ensemble.
MapOptions SmallMap(MapPoints points) {
  MapOptions o;
  o.x = {"kp", {1600, 2500}};
  o.y = {"kv", {100, 1100}};
  o.run.config.scheme = Scheme::kStaSign;
  o.run.config.L = 20;
  o.run.options.dt = 1e-3;
  o.run.options.T = 2;
  o.run.ensemble = true;
  MapSide over = o.run;
  over.config.scheme = Scheme::kStaBoundaryLayer;
  o.over = over;
  o.value = MapValue::kRatio;
  o.metric = "isc";
  o.points = points;
  o.roundoff.realisations = {Arithmetic::kPlain, Arithmetic::kObserverOrderB};
  o.roundoff.targets = {KickTarget::kEo};
  o.roundoff.magnitudes = {0, 1e-12};
  o.threads = 2;
  return o;
}

std::uint64_t Bits(double v) { return std::bit_cast<std::uint64_t>(v); }

TEST(MapFile, ReadsAGridWithLinspaceAndLogspace) {
  const std::string path = Write("m.toml", std::string(kHead) + R"(
[[map]]
id = "a"
scheme = "sta-bl"
x = { key = "kp", linspace = [1000, 2000, 3] }
y = { key = "dt", logspace = [1e-4, 1e-3, 2] }
metric = "ise"
)");
  const Study s = LoadStudy(path);
  ASSERT_EQ(s.maps.size(), 1u);
  const MapOptions& o = s.maps[0].options;
  EXPECT_EQ(o.x.values, (std::vector<double>{1000, 1500, 2000}));
  EXPECT_EQ(o.y.values, (std::vector<double>{1e-4, 1e-3}));
  EXPECT_EQ(o.value, MapValue::kMetric);
  EXPECT_EQ(o.points, MapPoints::kExact);
  EXPECT_EQ(o.run.config.scheme, Scheme::kStaBoundaryLayer);
  EXPECT_TRUE(s.maps[0].report);
}

TEST(MapFile, ErrorsNameFileLineAndKey) {
  const std::string head(kHead);
  struct Case {
    std::string body, line, says;
  };
  const std::vector<Case> cases = {
      {"[[map]]\nid = \"a\"\nx = { key = \"kq\", values = [1] }\ny = { key = \"kv\", values = "
       "[1] }\n",
       ":10:", "'kq' is not a map parameter"},
      {"[[map]]\nid = \"a\"\nx = { key = \"kp\", values = [1] }\ny = { key = \"kp\", values = "
       "[2] }\n",
       ":11:", "x and y sweep the same parameter"},
      {"[[map]]\nid = \"a\"\nx = { key = \"kp\", linspace = [1, 2, 1] }\ny = { key = \"kv\", "
       "values = [1] }\n",
       ":10:", "n must be in [2, 1000]"},
      {"[[map]]\nid = \"a\"\nx = { key = \"kp\", values = [1600] }\ny = { key = \"kv\", values = "
       "[1100] }\nvalue = \"ratio\"\n",
       ":8:", "a ratio needs 'over'"},
      {"[[map]]\nid = \"a\"\nx = { key = \"kp\", values = [1600] }\ny = { key = \"kv\", values = "
       "[1100] }\nvalue = \"class\"\npoints = \"exact\"\n",
       ":13:", "a class needs points = 'ensemble' or 'both'"},
      {"[[map]]\nid = \"a\"\nx = { key = \"dt\", values = [1e-3, 0] }\ny = { key = \"kv\", "
       "values = [1100] }\n",
       ":10:", "point dt = 0, kv = 1100: dt = 0"},
      {"[[map]]\nid = \"a\"\nx = { key = \"kp\", values = [1600] }\ny = { key = \"kv\", values = "
       "[1100] }\nmetric = \"ise\"\nkp = 3\n",
       ":13:", "'kp' is set per point by the map"},
      {"[[map]]\nid = \"a\"\nx = { key = \"kp\", values = [1600] }\ny = { key = \"kv\", values = "
       "[1100] }\nmetrik = \"ise\"\n",
       ":12:", "unknown key 'metrik'"},
      {"[[map]]\nid = \"a\"\nscheme = \"ii\"\npoints = \"ensemble\"\nx = { key = \"kp\", values = "
       "[1600] }\ny = { key = \"kv\", values = [1100] }\n",
       ":8:", "need the run's round-off ensemble"},
  };
  for (const Case& c : cases) {
    const std::string e = LoadError(head + "\n" + c.body);
    EXPECT_NE(e.find("m.toml" + c.line), std::string::npos) << c.body << "\n-> " << e;
    EXPECT_NE(e.find("map 'a'"), std::string::npos) << e;
    EXPECT_NE(e.find(c.says), std::string::npos) << c.body << "\n-> " << e;
  }
}

TEST(Map, PointsAreTheSeparateRunsBitForBit) {
  const MapOptions o = SmallMap(MapPoints::kBoth);
  std::string error;
  ASSERT_TRUE(o.IsValid(&error)) << error;
  const MapResult m = RunMap(o);
  ASSERT_TRUE(m.ran) << m.reason;
  ASSERT_EQ(m.points.size(), 4u);
  for (std::size_t iy = 0; iy < 2; ++iy) {
    for (std::size_t ix = 0; ix < 2; ++ix) {
      LoopConfig sign = o.run.config, bl = o.over->config;
      sign.gains = bl.gains = {o.x.values[ix], o.y.values[iy]};
      const SimulationOptions so = o.run.options;
      const SimulationResult a = Simulate(sign, so), b = Simulate(bl, so);
      const MapPoint& p = m.At(ix, iy);
      ASSERT_TRUE(p.ok) << p.reason;
      EXPECT_EQ(Bits(*p.exact), Bits(a.metrics.isc / b.metrics.isc));
      // The ensemble, member by member, computed here on its own.
      const auto members = RoundoffMembers(sign, so, o.roundoff);
      const auto members_bl = RoundoffMembers(bl, so, o.roundoff);
      ASSERT_EQ(members.size(), members_bl.size());
      std::vector<double> ratios;
      std::vector<char> inv;
      for (std::size_t k = 0; k < members.size(); ++k) {
        const SimulationResult ma = Simulate(members[k].Apply(sign), members[k].Apply(so));
        const SimulationResult mb = Simulate(members_bl[k].Apply(bl), members_bl[k].Apply(so));
        ratios.push_back(ma.metrics.isc / mb.metrics.isc);
        inv.push_back(ma.path.on_invariant || mb.path.on_invariant);
      }
      const FigureAnalysis f = AnalyseFigure(*p.exact, ratios, inv);
      ASSERT_TRUE(p.generic && f.Generic());
      EXPECT_EQ(Bits(*p.generic), Bits(*f.Generic()));
      EXPECT_EQ(p.cls, f.cls);
      EXPECT_EQ(p.analysis->members, static_cast<int>(members.size()));
    }
  }
  // Thread count does not matter.
  MapOptions one = o;
  one.threads = 1;
  const MapResult m1 = RunMap(one);
  for (std::size_t k = 0; k < 4; ++k) {
    EXPECT_EQ(Bits(*m1.points[k].exact), Bits(*m.points[k].exact));
    EXPECT_EQ(Bits(*m1.points[k].generic), Bits(*m.points[k].generic));
  }
}

TEST(Map, ADenominatorThatSetsTheAxisIsOneRunPerRow) {
  MapOptions o;
  o.x = {"dt", {1e-3, 5e-4}};
  o.y = {"L", {20, 40}};
  o.run.config.scheme = Scheme::kStaSign;
  o.run.options.T = 1;
  MapSide limit = o.run;
  limit.options.dt = 2.5e-4;  // the denominator's own step: the same for every column
  o.over = limit;
  o.over_fixes_x = true;
  o.value = MapValue::kRatio;
  o.metric = "ise";
  const MapPlan plan = PlanMap(o);
  EXPECT_EQ(plan.jobs.size(), 4u + 2u);  // 4 points, 2 denominators (one per L)
  const MapResult m = RunMap(o, plan);
  for (std::size_t iy = 0; iy < 2; ++iy) {
    LoopConfig c = o.run.config;
    c.L = o.y.values[iy];
    SimulationOptions fine = o.run.options;
    fine.dt = 2.5e-4;
    const double den = Simulate(c, fine).metrics.ise;
    for (std::size_t ix = 0; ix < 2; ++ix) {
      SimulationOptions so = o.run.options;
      so.dt = o.x.values[ix];
      EXPECT_EQ(Bits(*m.At(ix, iy).exact), Bits(Simulate(c, so).metrics.ise / den));
    }
  }
}

TEST(Map, AFailedPointHasAReasonAndNoNumber) {
  MapOptions o;
  o.x = {"xh2_0", {0, 50}};  // a start far outside the bound below
  o.y = {"kv", {1100}};
  o.run.config.scheme = Scheme::kStaBoundaryLayer;
  o.run.options.T = 1;
  o.run.options.dt = 1e-3;
  o.run.options.divergence_bound = 10;
  o.metric = "ise";
  const MapResult m = RunMap(o);
  ASSERT_TRUE(m.ran);
  EXPECT_TRUE(m.At(0, 0).ok);
  const MapPoint& bad = m.At(1, 0);
  EXPECT_FALSE(bad.ok);
  EXPECT_FALSE(bad.exact.has_value());
  EXPECT_NE(bad.reason.find("diverged"), std::string::npos) << bad.reason;
  EXPECT_EQ(m.failed, 1);
  MapSpec spec;
  spec.id = "f";
  spec.options = o;
  const nlohmann::json j = reports::MapJson("s", spec, m);
  EXPECT_TRUE(j["grid"][1]["exact"].is_null());
  EXPECT_TRUE(j["grid"][1]["reason"].is_string());
  EXPECT_TRUE(j["grid"][0]["reason"].is_null());
  EXPECT_TRUE(j["grid"][0]["exact"].is_number());
  const std::string csv = reports::Csv(reports::MapPointsTable({{&spec, &m}}));
  EXPECT_EQ(test_support::Lines(csv), 3);
  EXPECT_NE(csv.find("f,xh2_0,50,kv,1100,failed,,,"), std::string::npos) << csv;
  // A ratio over a zero denominator fails too, never gives inf.
  MapOptions zero = o;
  zero.x = {"xh2_0", {0}};
  // The exact b.l. run keeps eo = 0 (docs/model.md §1.4): its eo_sup is exactly 0.
  zero.metric = "eo_sup";
  zero.over = o.run;
  zero.over_fixes_x = true;
  zero.value = MapValue::kRatio;
  const MapResult z = RunMap(zero);
  ASSERT_TRUE(z.ran) << z.reason;
  EXPECT_FALSE(z.points[0].ok);
  EXPECT_NE(z.points[0].reason.find("is 0"), std::string::npos) << z.points[0].reason;
}

TEST(Map, JsonAndCsvShape) {
  const MapOptions o = SmallMap(MapPoints::kEnsemble);
  const MapResult m = RunMap(o);
  MapSpec spec;
  spec.id = "s";
  spec.options = o;
  const nlohmann::json j = reports::MapJson("st", spec, m);
  EXPECT_EQ(j["grid"].size(), 4u);
  EXPECT_EQ(j["x"]["key"], "kp");
  EXPECT_EQ(j["value"], "ratio");
  EXPECT_EQ(j["points"], "ensemble");
  for (const auto& p : j["grid"]) {
    EXPECT_TRUE(p["generic"].is_number());
    EXPECT_TRUE(p["class"].is_string());
    EXPECT_EQ(p["ensemble"]["members"], 6);  // plain: 3, order-b: 3
  }
  const reports::ReportTable t = reports::MapPointsTable({{&spec, &m}});
  EXPECT_EQ(t.header.size(), 13u);
  ASSERT_EQ(t.rows.size(), 4u);
  for (const auto& row : t.rows) EXPECT_EQ(row.size(), t.header.size());
  // Heatmaps: generic and class (no exact map for points = ensemble), one cell per point.
  const auto maps = reports::MapHeatmaps(spec, m);
  ASSERT_EQ(maps.size(), 2u);
  EXPECT_EQ(maps[0].first, "generic");
  EXPECT_EQ(maps[1].first, "class");
}

std::size_t Count(const std::string& s, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t p = s.find(what); p != std::string::npos; p = s.find(what, p + 1)) ++n;
  return n;
}

TEST(SvgHeatmap, OneCellPerPointEscapedAndDeterministic) {
  Heatmap h;
  h.title = "a <b> & 'c'";
  h.xticks = {"1", "2", "3"};
  h.yticks = {"10", "20"};
  h.values = {1, 2, 3, 4, std::nan(""), 6};
  h.log_color = true;
  const std::string svg = reports::HeatmapSvg(h);
  EXPECT_EQ(Count(svg, "<rect class=\"cell\""), 6u);
  EXPECT_EQ(Count(svg, "</rect>"), 6u);  // the cells close; every other rect is empty
  EXPECT_NE(svg.find("a &lt;b&gt; &amp; &#39;c&#39;"), std::string::npos);
  EXPECT_EQ(svg.find("<b>"), std::string::npos);
  EXPECT_NE(svg.find("failed (no value)"), std::string::npos);  // the NaN cell's legend
  EXPECT_EQ(Count(svg, "<svg"), 1u);
  EXPECT_EQ(Count(svg, "</svg>"), 1u);
  EXPECT_EQ(svg, reports::HeatmapSvg(h));
  // Categorical: a swatch per category.
  Heatmap c;
  c.xticks = {"1", "2"};
  c.yticks = {"1"};
  c.category = {0, 1};
  c.category_names = {"robust", "singular"};
  c.category_colors = {"#1b9e77", "#7570b3"};
  const std::string csvg = reports::HeatmapSvg(c);
  EXPECT_EQ(Count(csvg, "<rect class=\"cell\""), 2u);
  EXPECT_EQ(Count(csvg, "<rect class=\"swatch\""), 2u);
  EXPECT_NE(csvg.find("fill=\"#7570b3\""), std::string::npos);
}

TEST(MapCli, RunsAFileQuietlyOnAPipe) {
  const std::string path = Write("m.toml", std::string(kHead) + R"(
[[map]]
id = "a"
scheme = "sta-bl"
x = { key = "kp", values = [1600, 2500] }
y = { key = "kv", values = [100, 1100] }
metric = "ise"
)");
  const std::string csv = test_support::TempPath("map.csv");
  const auto r = test_support::RunCli({"map", path, "--json", "--csv", csv});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.err, "");  // stderr is not a terminal: no progress line
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["maps"][0]["grid"].size(), 4u);
  EXPECT_EQ(test_support::Lines(test_support::Slurp(csv)), 5);
  fs::remove(csv);
  const auto text = test_support::RunCli({"map", path});
  EXPECT_EQ(text.status, 0);
  EXPECT_EQ(text.err, "");
  EXPECT_NE(text.out.find("map a: ise over (kp, kv)"), std::string::npos) << text.out;
  const auto bad = test_support::RunCli({"map", path, "--map", "nope"});
  EXPECT_EQ(bad.status, 2);
  EXPECT_EQ(bad.out, "");
  EXPECT_EQ(test_support::Lines(bad.err), 1);
  EXPECT_NE(bad.err.find("obsverify: error: --map: no [[map]] 'nope'"), std::string::npos);
  const auto io = test_support::RunCli({"map", path, "--csv", "/nonexistent/dir/x.csv"});
  EXPECT_EQ(io.status, 1) << io.err;
}

// The count that bounds a map before it is planned is the plan's: every job, its steps.
TEST(MapLimits, TheCountIsThePlansJobsAndSteps) {
  for (MapPoints points : {MapPoints::kExact, MapPoints::kBoth}) {
    MapOptions o = SmallMap(points);
    o.x = {"T", {1, 2}};  // the steps differ from point to point
    for (bool fixes_x : {false, true}) {
      o.over_fixes_x = fixes_x;
      const MapPlan plan = PlanMap(o);
      double steps = 0;
      for (const MapJob& j : plan.jobs) steps += GridStepsOf(j.options);
      const WorkCount w = MapWork(o);
      EXPECT_EQ(w.runs, static_cast<double>(plan.jobs.size()));
      EXPECT_EQ(w.steps, steps);
    }
  }
}

// 100 x 100 points with 1000 kick sizes (some 1.2e8 simulations) are refused before a job is
// built: no plan, a map that did not run, and the reason names the option that raises the limit.
TEST(MapLimits, AMapBeyondTheLimitIsRefusedBeforeItIsPlanned) {
  MapOptions o = SmallMap(MapPoints::kEnsemble);
  o.x = {"kp", Linspace(1000, 3000, 100)};
  o.y = {"kv", Linspace(100, 1100, 100)};
  o.over.reset();
  o.value = MapValue::kClass;
  o.roundoff = RoundoffOptions{};
  o.roundoff.magnitudes = Linspace(1e-15, 1e-12, 1000);
  ASSERT_TRUE(o.IsValid(nullptr));
  EXPECT_GT(MapWork(o).runs, 1e8);
  std::string why;
  EXPECT_FALSE(o.WithinLimits(&why));
  EXPECT_EQ(why.rfind("the map needs 1.", 0), 0u) << why;
  EXPECT_NE(why.find("e+08 simulations, more than the limit of 2000000 (--max-runs raises it)"),
            std::string::npos)
      << why;
  EXPECT_TRUE(PlanMap(o).jobs.empty());
  const MapResult r = RunMap(o);
  EXPECT_FALSE(r.ran);
  EXPECT_EQ(r.reason, why);
  o.limits.runs = 200'000'000;
  o.limits.total_steps = 1'000'000'000'000L;
  EXPECT_TRUE(o.WithinLimits(&why)) << why;
  o.limits.total_steps = 1'000'000'000L;
  EXPECT_FALSE(o.WithinLimits(&why));
  EXPECT_NE(why.find("(--max-total-steps raises it)"), std::string::npos) << why;
}

// The same map from a file: one line with the file and the entry's line, exit 2, at once.
TEST(MapCli, AMapBeyondTheLimitIsOneErrorLineWithItsFileAndLine) {
  std::string magnitudes;
  for (int k = 0; k < 1000; ++k) {
    if (k > 0) magnitudes += ", ";
    magnitudes += std::to_string(k + 1) + "e-15";
  }
  const std::string path = Write("big.toml", std::string(kHead) + R"(
[[map]]
id = "big"
scheme = "sta-sign"
dt = 1e-3
x = { key = "kp", linspace = [1000, 3000, 100] }
y = { key = "kv", linspace = [100, 1100, 100] }
value = "class"
ensemble = { magnitudes = [)" + magnitudes + "] }\n");
  const auto r = test_support::RunCli({"map", path, "--json"});
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_EQ(r.out, "");
  EXPECT_EQ(test_support::Lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("obsverify: error: " + path + ":8: map 'big' needs 1."), std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("simulations, more than the limit of 2000000 (--max-runs raises it)"),
            std::string::npos)
      << r.err;
  // Raised, the count passes and the steps are the next limit.
  const auto steps =
      test_support::RunCli({"map", path, "--max-runs", "200000000", "--max-total-steps", "1000"});
  EXPECT_EQ(steps.status, 2) << steps.err;
  EXPECT_NE(steps.err.find("more than the limit of 1000 (--max-total-steps raises it)"),
            std::string::npos)
      << steps.err;
  const auto zero = test_support::RunCli({"map", path, "--max-total-steps", "0"});
  EXPECT_EQ(zero.status, 2);
  EXPECT_NE(zero.err.find("--max-total-steps = 0: must be >= 1"), std::string::npos) << zero.err;
}

}  // namespace
}  // namespace obsverify
