// The departure-time analysis (studies/departure.h): sweeps against Simulate() with the same
// kick, the inverse problem against a brute-force scan of every grid step, the chattering fit
// on data of known slope, the departure members of an ensemble, and the study and CLI front ends.
#include "studies/departure.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <fstream>
#include <string>
#include <vector>

#include "solvers/loop/simulate.h"
#include "studies/member_batches.h"
#include "studies/roundoff.h"
#include "studies/spec/study_file.h"
#include "tests/cli_run.h"

namespace obsverify {
namespace {

using test_support::RunCli;

// Panel A's sign STA on a short horizon (the search is exercised, not the paper's numbers).
LoopConfig PanelA() {
  LoopConfig c;
  c.scheme = Scheme::kStaSign;
  c.gains = {1600, 1100};
  c.L = 15;
  return c;
}

SimulationOptions Short(double T = 4) {
  SimulationOptions o;
  o.dt = 1e-3;
  o.T = T;
  return o;
}

bool Same(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

SimulationResult Direct(const LoopConfig& base, const SimulationOptions& o, const TimedKick& k) {
  LoopConfig c = base;
  c.kick = k;
  return Simulate(c, o);
}

TEST(DepartureSweep, EachPointIsTheRunWithThatKick) {
  const LoopConfig c = PanelA();
  const SimulationOptions o = Short();
  const std::vector<KickShape> shapes{{3, 1e-15, 1}, {2, 0, -1}};
  const std::vector<double> times = UniformTimes(0, o.T, 7);
  const std::vector<DepartureSweepResult> s = DepartureSweep(c, o, shapes, times, 2);
  ASSERT_EQ(s.size(), 2u);
  for (std::size_t k = 0; k < shapes.size(); ++k) {
    ASSERT_EQ(s[k].runs.size(), times.size());
    for (std::size_t i = 0; i < times.size(); ++i) {
      const SimulationResult d = Direct(c, o, shapes[k].At(times[i]));
      EXPECT_TRUE(Same(s[k].runs[i].metrics.isc, d.metrics.isc)) << k << " " << i;
      EXPECT_TRUE(Same(s[k].runs[i].metrics.itae, d.metrics.itae)) << k << " " << i;
      EXPECT_NEAR(s[k].t[i], times[i], 1e-3);
    }
  }
}

TEST(FitChattering, RecoversTheSlopeOfALine) {
  DepartureSweepResult s;
  for (int i = 0; i < 10; ++i) {
    s.t.push_back(i);
    SimulationResult r;
    r.status = SimulationStatus::kOk;
    r.metrics.isc = 3000 - 16.5 * i;
    s.runs.push_back(r);
  }
  const ChatteringFit f = FitChattering(s, 2);
  EXPECT_EQ(f.points, 8);
  EXPECT_NEAR(f.power, 16.5, 1e-9);
  EXPECT_NEAR(f.residual, 0, 1e-12);
  s.runs[5].metrics.isc += 10;  // a misfit shows in the residual
  EXPECT_GT(FitChattering(s, 2).residual, 1e-4);
}

// Every grid step's figures by brute force, to check the windows the search reports.
struct Scan {
  std::vector<long> k;
  std::vector<double> isc, itae;
};

Scan ScanAll(const LoopConfig& c, const SimulationOptions& o, const KickShape& shape, long k0,
             long k1) {
  std::vector<double> t;
  for (long k = k0; k <= k1; ++k) t.push_back(static_cast<double>(k) * o.dt);
  const DepartureSweepResult s = DepartureSweep(c, o, {shape}, t, 2).front();
  Scan out;
  for (std::size_t i = 0; i < t.size(); ++i) {
    out.k.push_back(k0 + static_cast<long>(i));
    out.isc.push_back(s.runs[i].metrics.isc);
    out.itae.push_back(s.runs[i].metrics.itae);
  }
  return out;
}

// v printed to `digits` significant digits, as the paper would print it: (value, unit).
std::pair<double, double> Printed(double v, int digits) {
  const double unit = std::pow(10.0, std::floor(std::log10(std::abs(v))) - digits + 1);
  return {std::round(v / unit) * unit, unit};
}

ExplainFigure Figure(const char* metric, std::pair<double, double> p) {
  return {metric, metric, p.first, p.second};
}

TEST(ExplainByDeparture, WindowsAreExactlyTheStepsThatAgreeToThePrintedDigits) {
  const LoopConfig c = PanelA();
  const SimulationOptions o = Short(3);
  const KickShape shape{3, 1e-15, 1};
  // The figures of a departure at 1.7 s, printed to 4 digits: the target the search must find.
  const SimulationResult target = Direct(c, o, shape.At(1.7));
  ExplainRun run{"a",
                 c,
                 o,
                 {Figure("isc", Printed(target.metrics.isc, 4)),
                  Figure("itae", Printed(target.metrics.itae, 4))}};
  ExplainOptions eo;
  eo.shapes.states = {3};
  eo.shapes.sizes = {1e-15};
  eo.shapes.signs = {1};
  eo.coarse_step = 0.25;
  eo.threads = 2;
  const Explanation ex = ExplainByDeparture({run}, eo);
  ASSERT_TRUE(ex.Explained()) << ex.Describe();
  const ShapeExplanation& s = ex.shapes.front();
  bool holds = false;
  for (const Window& w : s.windows) holds |= w.lo <= 1.7 + 1e-9 && 1.7 - 1e-9 <= w.hi;
  EXPECT_TRUE(holds) << ex.Describe();
  // Every window step agrees; the step on either side of each window does not.
  for (const Window& w : s.windows) {
    const long lo = std::lround(w.lo / o.dt), hi = std::lround(w.hi / o.dt);
    const Scan scan = ScanAll(c, o, shape, std::max(0L, lo - 1), hi + 1);
    for (std::size_t i = 0; i < scan.k.size(); ++i) {
      const ExplainFigure& a = run.figures[0];
      const ExplainFigure& b = run.figures[1];
      const bool agree = AgreeingDigits(a.printed, a.unit, scan.isc[i])->all() &&
                         AgreeingDigits(b.printed, b.unit, scan.itae[i])->all();
      const bool inside = scan.k[i] >= lo && scan.k[i] <= hi;
      if (inside) {
        EXPECT_TRUE(agree) << "step " << scan.k[i] << " inside " << ex.Describe();
      } else {
        EXPECT_FALSE(agree) << "step " << scan.k[i] << " outside " << ex.Describe();
      }
    }
  }
  EXPECT_GT(ex.members, 0);
  EXPECT_EQ(ex.resolution, o.dt);
}

TEST(ExplainByDeparture, NoWindowGivesTheBestJointMissWithItsDigits) {
  const LoopConfig c = PanelA();
  const SimulationOptions o = Short(2);
  ExplainRun run{"a", c, o, {Figure("isc", {1.234, 0.001})}};
  ExplainOptions eo;
  eo.shapes.sizes = {1e-15};
  eo.shapes.signs = {1};
  eo.coarse_step = 0.5;
  const Explanation ex = ExplainByDeparture({run}, eo);
  EXPECT_FALSE(ex.Explained());
  ASSERT_NE(ex.Best(), nullptr);
  ASSERT_EQ(ex.Best()->best.size(), 1u);
  EXPECT_LT(ex.Best()->best[0].agreeing, ex.Best()->best[0].printed);
  EXPECT_NE(ex.Describe().find("no single departure"), std::string::npos) << ex.Describe();
}

TEST(ExplainByDeparture, RefusesARunOffTheInvariant) {
  LoopConfig c = PanelA();
  c.xh2_0 = 2;
  ExplainRun run{"b", c, Short(1), {Figure("isc", {2179, 1})}};
  EXPECT_THROW(ExplainByDeparture({run}, ExplainOptions{}), std::invalid_argument);
}

TEST(RoundoffMembers, TheDepartureDesignJoinsRunsOnTheInvariantOnly) {
  RoundoffOptions ro;
  ro.realisations = {Arithmetic::kPlain};
  ro.departure_points = 5;
  const SimulationOptions o = Short();
  const std::vector<RoundoffMember> on = RoundoffMembers(PanelA(), o, ro);
  int kicked = 0;
  for (const RoundoffMember& m : on) kicked += m.kick.active();
  EXPECT_EQ(kicked, 5 * 2);  // 5 times, xh2 +-1e-15
  EXPECT_EQ(static_cast<double>(on.size()), RoundoffMemberCount(PanelA(), o, ro));
  LoopConfig off = PanelA();
  off.xh2_0 = 2;
  for (const RoundoffMember& m : RoundoffMembers(off, o, ro)) EXPECT_FALSE(m.kick.active());
  EXPECT_EQ(static_cast<double>(RoundoffMembers(off, o, ro).size()),
            RoundoffMemberCount(off, o, ro));
}

TEST(RoundoffMembers, DepartureBatchIsEachMemberRunAlone) {
  RoundoffOptions ro;
  ro.realisations = {Arithmetic::kPlain, Arithmetic::kObserverOrderB};
  ro.magnitudes = {1e-15};
  ro.departure_points = 4;
  const SimulationOptions o = Short(2);
  const LoopConfig c = PanelA();
  const std::vector<RoundoffMember> members = RoundoffMembers(c, o, ro);
  const std::vector<MemberBatch> batches = BatchMembers(c, o, members);
  std::vector<int> seen(members.size(), 0);
  int departure_batches = 0;
  for (const MemberBatch& b : batches) {
    departure_batches += b.departure;
    const std::vector<SimulationResult> r = RunMemberBatch(c, o, members, b);
    ASSERT_EQ(r.size(), b.members.size());
    for (std::size_t i = 0; i < r.size(); ++i) {
      const RoundoffMember& m = members[b.members[i]];
      ++seen[b.members[i]];
      const SimulationResult d = Simulate(m.Apply(c), m.Apply(o));
      EXPECT_TRUE(Same(r[i].metrics.isc, d.metrics.isc)) << m.Label();
      EXPECT_TRUE(Same(r[i].metrics.ise, d.metrics.ise)) << m.Label();
    }
  }
  EXPECT_EQ(departure_batches, 1);
  for (int s : seen) EXPECT_EQ(s, 1);
}

std::string WriteStudy(const std::string& body) {
  const std::string path = test_support::TempPath(".toml");
  std::ofstream(path) << "[study]\nid = \"d\"\n[defaults]\nkp = 1600\nkv = 1100\nT = 2\n"
                         "roundoff = false\n"
                      << body;
  return path;
}

TEST(DepartureSweepSpec, StudyFileErrorsNameTheEntry) {
  const struct {
    std::string body, message;
  } cases[] = {
      {"[[run]]\nid = \"a\"\n[[departure_sweep]]\nid = \"s\"\nrun = \"b\"\n", "no [[run]] 'b'"},
      {"[[run]]\nid = \"a\"\nxh2_0 = 2\n[[departure_sweep]]\nid = \"s\"\nrun = \"a\"\n",
       "does not start on the invariant"},
      {"[[run]]\nid = \"a\"\n[[departure_sweep]]\nid = \"s\"\nrun = \"a\"\npoints = 1\n",
       "'points' must be in [2, 100000]"},
      {"[[run]]\nid = \"a\"\n[[departure_sweep]]\nid = \"s\"\nrun = \"a\"\nstates = [\"u\"]\n",
       "every entry of 'states'"},
      {"[[run]]\nid = \"a\"\n[[departure_sweep]]\nid = \"s\"\nrun = \"a\"\nsigns = [2]\n",
       "every entry of 'signs'"},
      {"[[run]]\nid = \"a\"\nsolver = \"cvode-bdf\"\n[[departure_sweep]]\nid = \"s\"\nrun = "
       "\"a\"\n",
       "needs a fixed-step solver"},
  };
  for (const auto& c : cases) {
    const std::string path = WriteStudy(c.body);
    try {
      LoadStudy(path);
      ADD_FAILURE() << "accepted: " << c.body;
    } catch (const DataFileError& e) {
      EXPECT_NE(std::string(e.what()).find(c.message), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    }
    std::remove(path.c_str());
  }
}

TEST(DepartureCli, KickTimesReachTheMembersAndExplainNeedsMatch) {
  const test_support::CliRun r = RunCli({"roundoff", "--scheme",       "sta-sign", "--kp",
                                         "1600",     "--kv",           "1100",     "--L",
                                         "15",       "--dt",           "1e-3",     "--T",
                                         "2",        "--realisations", "plain",    "--kicks",
                                         "xh2",      "--magnitudes",   "1e-15",    "--kick-times",
                                         "0.5,1.5",  "--json"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("\"kick_time\": 0.5"), std::string::npos) << r.out.substr(0, 400);
  EXPECT_NE(r.out.find("\"kick_time\": 1.5"), std::string::npos);
  const test_support::CliRun e =
      RunCli({"roundoff", "--scheme", "sta-sign", "--kp", "1600", "--kv", "1100", "--L", "15",
              "--dt", "1e-3", "--T", "2", "--explain"});
  EXPECT_EQ(e.status, 2);
  EXPECT_NE(e.err.find("--explain needs --match"), std::string::npos) << e.err;
  const test_support::CliRun k =
      RunCli({"roundoff", "--scheme", "sta-sign", "--kp", "1600", "--kv", "1100", "--L", "15",
              "--dt", "1e-3", "--T", "2", "--kick-states", "u"});
  EXPECT_EQ(k.status, 2);
  EXPECT_NE(k.err.find("--kick-states: unknown state 'u'"), std::string::npos) << k.err;
}

}  // namespace
}  // namespace obsverify
