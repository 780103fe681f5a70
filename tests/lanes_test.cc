// Batched members (solvers/loop/lane_euler_sta.h, studies/member_batches.h): every lane is bit for
// bit the scalar Simulate() of its configuration, every field of the result (status, message,
// times, metrics, path facts, statistics), for the realisations plain, order-b and order-c on
// the schemes that get round-off ensembles (sta-sign, sta-bl, sta-implicit under euler); and the
// vector realisation is a realisation of its own (docs/model.md §4).
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

#include "solvers/loop/lane_euler_sta.h"
#include "solvers/loop/simulate.h"
#include "solvers/realisations/vector_math.h"
#include "studies/member_batches.h"
#include "studies/roundoff.h"
#include "tests/cli_run.h"

namespace obsverify {
namespace {

bool SameBits(double a, double b) {
  return (std::isnan(a) && std::isnan(b)) ||
         std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

void ExpectSame(const SimulationResult& lane, const SimulationResult& scalar,
                const std::string& what) {
  EXPECT_EQ(lane.status, scalar.status) << what;
  EXPECT_EQ(lane.message, scalar.message) << what;
  EXPECT_EQ(lane.note, scalar.note) << what;
  EXPECT_TRUE(SameBits(lane.t_end, scalar.t_end)) << what;
  EXPECT_TRUE(SameBits(lane.diverged_at, scalar.diverged_at)) << what;
  EXPECT_TRUE(SameBits(lane.metrics.ise, scalar.metrics.ise))
      << what << ": ise " << lane.metrics.ise << " vs " << scalar.metrics.ise;
  EXPECT_TRUE(SameBits(lane.metrics.itae, scalar.metrics.itae))
      << what << ": itae " << lane.metrics.itae << " vs " << scalar.metrics.itae;
  EXPECT_TRUE(SameBits(lane.metrics.isc, scalar.metrics.isc))
      << what << ": isc " << lane.metrics.isc << " vs " << scalar.metrics.isc;
  EXPECT_TRUE(SameBits(lane.path.eo_sup, scalar.path.eo_sup)) << what;
  EXPECT_TRUE(SameBits(lane.path.e2_sup, scalar.path.e2_sup)) << what;
  EXPECT_TRUE(SameBits(lane.path.u_tv, scalar.path.u_tv)) << what;
  EXPECT_EQ(lane.path.on_invariant, scalar.path.on_invariant) << what;
  EXPECT_EQ(lane.path.started_on_invariant, scalar.path.started_on_invariant) << what;
  EXPECT_TRUE(SameBits(lane.path.departed_at, scalar.path.departed_at))
      << what << ": departed_at " << lane.path.departed_at << " vs " << scalar.path.departed_at;
  EXPECT_TRUE(SameBits(lane.path.eo_departed_at, scalar.path.eo_departed_at))
      << what << ": eo_departed_at " << lane.path.eo_departed_at << " vs "
      << scalar.path.eo_departed_at;
  EXPECT_TRUE(SameBits(lane.path.time_off_invariant, scalar.path.time_off_invariant))
      << what << ": time_off_invariant " << lane.path.time_off_invariant << " vs "
      << scalar.path.time_off_invariant;
  EXPECT_EQ(lane.stats.steps, scalar.stats.steps) << what;
  EXPECT_EQ(lane.stats.rhs_evals, scalar.stats.rhs_evals) << what;
  EXPECT_EQ(lane.stats.rejected_steps, scalar.stats.rejected_steps) << what;
  EXPECT_EQ(lane.stats.roots, scalar.stats.roots) << what;
}

LoopConfig PanelA(Scheme s) {
  LoopConfig c;
  c.scheme = s;
  c.gains = {1600, 1100};
  c.L = 15;
  return c;
}

// Panel B of the discretisation study: (6400, 160), L = 40, xh2(0) = 2, prior (0.01, 0.01).
LoopConfig PanelB(Scheme s) {
  LoopConfig c = PanelA(s);
  c.gains = {6400, 160};
  c.L = 40;
  c.xh2_0 = 2;
  c.prior = std::array<double, 2>{0.01, 0.01};
  return c;
}

SimulationOptions Euler(double dt = 1e-3, double T = 60) {
  SimulationOptions o;
  o.solver = "euler";
  o.dt = dt;
  o.T = T;
  return o;
}

struct EnsembleCase {
  const char* name;
  LoopConfig config;
};

void PrintTo(const EnsembleCase& c, std::ostream* os) { *os << c.name; }

class DefaultEnsemble : public testing::TestWithParam<EnsembleCase> {};

// The default ensemble of the run, batched at 8 and 16 lanes, against every member run alone.
TEST_P(DefaultEnsemble, EveryMemberIsTheScalarRunBitForBit) {
  const LoopConfig& base = GetParam().config;
  const SimulationOptions o = Euler();
  const std::vector<RoundoffMember> members = RoundoffMembers(base, o, RoundoffOptions{});
  ASSERT_GE(members.size(), 48u);
  std::vector<SimulationResult> scalar;
  for (const RoundoffMember& m : members) scalar.push_back(Simulate(m.Apply(base), m.Apply(o)));
  for (int lanes : {8, 16}) {
    const std::vector<MemberBatch> batches = BatchMembers(base, o, members, lanes);
    std::vector<SimulationResult> batched(members.size());
    int in_lanes = 0;
    for (const MemberBatch& b : batches) {
      if (b.lanes) in_lanes += static_cast<int>(b.members.size());
      // A departure batch is all of a realisation's departure members (its runner splits it).
      if (!b.departure) {
        EXPECT_LE(static_cast<int>(b.members.size()), lanes);
      }
      const std::vector<SimulationResult> r = RunMemberBatch(base, o, members, b, lanes);
      ASSERT_EQ(r.size(), b.members.size());
      for (std::size_t i = 0; i < r.size(); ++i) batched[b.members[i]] = r[i];
    }
    // The plain, order-b and order-c members always run in lanes, sta-implicit's included.
    EXPECT_GE(in_lanes, 48) << lanes;
    int off_invariant = 0;
    for (std::size_t m = 0; m < members.size(); ++m) {
      ExpectSame(batched[m], scalar[m],
                 std::string(GetParam().name) + " " + members[m].Label() + " at " +
                     std::to_string(lanes) + " lanes");
      off_invariant += scalar[m].ok() && !scalar[m].path.on_invariant;
    }
    EXPECT_GT(off_invariant, 0);  // the kicks leave eo = 0: the test sees generic runs
  }
}

INSTANTIATE_TEST_SUITE_P(Schemes, DefaultEnsemble,
                         testing::Values(EnsembleCase{"sign_a", PanelA(Scheme::kStaSign)},
                                         EnsembleCase{"bl_a", PanelA(Scheme::kStaBoundaryLayer)},
                                         EnsembleCase{"implicit_a", PanelA(Scheme::kStaImplicit)},
                                         EnsembleCase{"sign_b", PanelB(Scheme::kStaSign)},
                                         EnsembleCase{"bl_b", PanelB(Scheme::kStaBoundaryLayer)},
                                         EnsembleCase{"implicit_b", PanelB(Scheme::kStaImplicit)}),
                         [](const testing::TestParamInfo<EnsembleCase>& i) {
                           return std::string(i.param.name);
                         });

// Lanes are independent: they may differ in gains, L, plant and start; one lane on the exact
// invariant, one diverging, one invalid, with a metric window and a sup window.
TEST(Lanes, MixedLanesWindowsDivergenceAndInvalidConfigs) {
  for (Scheme s : {Scheme::kStaSign, Scheme::kStaBoundaryLayer, Scheme::kStaImplicit}) {
    std::vector<LoopConfig> configs;
    configs.push_back(PanelA(s));  // exact: stays on eo = 0
    LoopConfig kicked = PanelA(s);
    kicked.eo_0 = 1e-13;
    configs.push_back(kicked);
    configs.push_back(PanelB(s));
    LoopConfig unstable = PanelA(s);
    unstable.gains.kp = -1600;  // a positive-feedback position loop without saturation
    unstable.plant.u_max = 1e12;
    configs.push_back(unstable);
    LoopConfig invalid = PanelA(s);
    invalid.L = -1;
    configs.push_back(invalid);
    LoopConfig other = PanelB(s);
    other.L = 25;
    other.x0 = {0.1, -0.2};
    other.plant.J = 0.8;
    configs.push_back(other);
    SimulationOptions o = Euler(1e-3, 20);
    o.t_from = 5;
    o.sup_from = 10;
    o.divergence_bound = 1e3;
    const std::vector<SimulationResult> lanes8 = SimulateLanes<8>(configs, o);
    int ok = 0, diverged = 0, failed = 0, invariant = 0;
    for (std::size_t i = 0; i < configs.size(); ++i) {
      const SimulationResult scalar = Simulate(configs[i], o);
      ExpectSame(lanes8[i], scalar, std::string(SchemeName(s)) + " lane " + std::to_string(i));
      ok += scalar.ok();
      diverged += scalar.status == SimulationStatus::kDiverged;
      failed += scalar.status == SimulationStatus::kFailed;
      invariant += scalar.ok() && scalar.path.on_invariant;
    }
    EXPECT_EQ(diverged, 1) << SchemeName(s);
    EXPECT_GT(lanes8[3].diverged_at, 0.01) << "diverges during the run, not at its start";
    EXPECT_EQ(failed, 1) << SchemeName(s);
    EXPECT_EQ(ok, 4) << SchemeName(s);
    EXPECT_GE(invariant, s == Scheme::kStaImplicit ? 0 : 1) << SchemeName(s);
    // More configurations than lanes of one batch at 16: the lanes are the 16-wide kernel's.
    std::vector<LoopConfig> many;
    for (int k = 0; k < 16; ++k) {
      LoopConfig c = configs[k % configs.size()];
      c.xh2_0 += 1e-3 * k;
      many.push_back(c);
    }
    const std::vector<SimulationResult> lanes16 = SimulateLanes<16>(many, o);
    for (std::size_t i = 0; i < many.size(); ++i)
      ExpectSame(lanes16[i], Simulate(many[i], o),
                 std::string(SchemeName(s)) + " 16 lanes, lane " + std::to_string(i));
  }
}

// A lane feeds its recording as the scalar loop does: every sample, same bits.
TEST(Lanes, RecordsLikeTheScalarLoop) {
  for (double every : {0.0, 0.01}) {
    std::vector<std::vector<double>> rows[2];
    Recording rec[2];
    for (int k = 0; k < 2; ++k) {
      rec[k].every = every;
      rec[k].sink = [&rows, k](const TrajectorySample& s) {
        std::vector<double> row{s.t, s.out.e1, s.out.u, s.out.u_raw, s.out.v};
        row.insert(row.end(), s.x.begin(), s.x.end());
        rows[k].push_back(row);
      };
    }
    LoopConfig c = PanelB(Scheme::kStaBoundaryLayer);
    c.eo_0 = 1e-12;
    const SimulationOptions o = Euler(1e-3, 5);
    const Recording* const lane_rec[] = {&rec[0]};
    const std::vector<SimulationResult> lanes = SimulateLanes<8>(std::span(&c, 1), o, lane_rec);
    const SimulationResult scalar = Simulate(c, o, &rec[1]);
    ExpectSame(lanes[0], scalar, "recorded");
    ASSERT_EQ(rows[0].size(), every > 0 ? 501u : 5001u);
    ASSERT_EQ(rows[0].size(), rows[1].size());
    for (std::size_t i = 0; i < rows[0].size(); ++i)
      for (std::size_t j = 0; j < rows[0][i].size(); ++j)
        ASSERT_TRUE(SameBits(rows[0][i][j], rows[1][i][j])) << "sample " << i << " column " << j;
  }
}

// The departure facts of docs/model.md §4 taken from a recording of every sample (t, x1, x2,
// xh1, xh2), independently of the accumulators: the time off the invariant as h times the
// samples k < n with eo != 0.
struct Departure {
  bool started = false;
  double departed = std::nan(""), eo_departed = std::nan(""), off = std::nan("");
};

Departure FromSamples(const std::vector<std::array<double, 5>>& rows, double h) {
  Departure d;
  if (rows.empty()) return d;
  d.started = rows[0][3] == rows[0][1] && rows[0][4] == rows[0][2];
  const bool eo_started = rows[0][3] == rows[0][1];
  long off = 0;
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const auto& r = rows[k];
    const bool eo_off = r[3] != r[1];
    if (d.started && std::isnan(d.departed) && (eo_off || r[4] != r[2])) d.departed = r[0];
    if (eo_started && std::isnan(d.eo_departed) && eo_off) d.eo_departed = r[0];
    off += eo_off && k + 1 < rows.size();
  }
  if (eo_started) d.off = h * static_cast<double>(off);
  return d;
}

// Runs that stay on eo = 0, runs that leave it during the run (the order-b realisation of the
// exact start), runs kicked at t = 0 through eo(0) (never on it) or through xh2(0) (eo = 0 at
// t = 0 only): the lanes give the scalar facts, and those are the recording's.
TEST(Lanes, DepartureFromTheInvariant) {
  const double h = 1e-3, T = 10;
  int stayed = 0, departed = 0, kicked = 0, eo_only = 0, absorbed = 0;
  for (Arithmetic a : {Arithmetic::kPlain, Arithmetic::kObserverOrderB}) {
    for (Scheme s : {Scheme::kStaSign, Scheme::kStaBoundaryLayer, Scheme::kStaImplicit}) {
      std::vector<LoopConfig> configs(3, PanelA(s));
      configs[1].eo_0 = 1e-13;
      configs[2].xh2_0 = 1e-3;
      SimulationOptions o = Euler(h, T);
      o.arithmetic = a;
      o.t_from = 2;  // the facts are the whole run's, not the window's
      const std::vector<SimulationResult> lanes = SimulateLanes<8>(configs, o);
      for (std::size_t i = 0; i < configs.size(); ++i) {
        const std::string what = std::string(ArithmeticName(a)) + " " + std::string(SchemeName(s)) +
                                 " config " + std::to_string(i);
        std::vector<std::array<double, 5>> rows;
        Recording rec;
        rec.sink = [&rows](const TrajectorySample& x) {
          rows.push_back({x.t, x.x[0], x.x[1], x.x[2], x.x[3]});
        };
        const SimulationResult scalar = Simulate(configs[i], o, &rec);
        ASSERT_TRUE(scalar.ok()) << what << ": " << scalar.message;
        ExpectSame(lanes[i], scalar, what);
        ASSERT_EQ(rows.size(), 10001u) << what;
        const Departure d = FromSamples(rows, h);
        const PathMetrics& p = scalar.path;
        EXPECT_EQ(p.started_on_invariant, d.started) << what;
        EXPECT_TRUE(SameBits(p.departed_at, d.departed)) << what << ": " << p.departed_at;
        EXPECT_TRUE(SameBits(p.eo_departed_at, d.eo_departed)) << what << ": " << p.eo_departed_at;
        EXPECT_EQ(std::isnan(p.time_off_invariant), std::isnan(d.off)) << what;
        if (!std::isnan(d.off)) {
          EXPECT_NEAR(p.time_off_invariant, d.off, 1e-9) << what;
        }
        EXPECT_EQ(p.on_invariant, p.time_off_invariant == 0) << what;
        if (i == 1) {  // eo(0) != 0: never on the invariant
          EXPECT_FALSE(p.started_on_invariant) << what;
          EXPECT_TRUE(std::isnan(p.departed_at) && std::isnan(p.eo_departed_at)) << what;
          EXPECT_TRUE(std::isnan(p.time_off_invariant)) << what;
          ++kicked;
        } else if (i == 2) {  // eo(0) = 0, xh2(0) != x2(0): eo leaves 0 at the first step
          EXPECT_FALSE(p.started_on_invariant) << what;
          EXPECT_TRUE(std::isnan(p.departed_at)) << what;
          EXPECT_EQ(p.eo_departed_at, h) << what;
          ++eo_only;
        } else if (std::isnan(p.departed_at)) {
          EXPECT_TRUE(p.started_on_invariant && p.on_invariant) << what;
          EXPECT_TRUE(std::isnan(p.eo_departed_at)) << what;
          EXPECT_EQ(p.time_off_invariant, 0) << what;
          ++stayed;
        } else {
          EXPECT_TRUE(p.started_on_invariant) << what;
          EXPECT_GT(p.departed_at, 0) << what;
          EXPECT_GE(p.eo_departed_at, p.departed_at) << what;
          ++departed;
        }
        if (!std::isnan(p.eo_departed_at)) {
          EXPECT_LE(p.time_off_invariant, T - p.eo_departed_at + 1e-9) << what;
          absorbed += p.time_off_invariant < T - p.eo_departed_at - h / 2;
        }
      }
    }
  }
  EXPECT_EQ(kicked, 6);
  EXPECT_EQ(eo_only, 6);
  EXPECT_GT(stayed, 0);
  EXPECT_GT(departed, 0);
  EXPECT_GT(absorbed, 0);  // eo back at exactly 0 after leaving it: the time off is not T - t_d
}

// `simulate` prints where the run left the invariant on one line, the result's own facts.
TEST(Lanes, SimulatePrintsTheDeparture) {
  using test_support::CliRun;
  using test_support::RunCli;
  const std::string sign = "simulate --scheme sta-sign --kp 1600 --kv 1100 --L 15 --dt 1e-3 --T 5";
  SimulationOptions o = Euler(1e-3, 5);
  o.arithmetic = Arithmetic::kObserverOrderB;
  const PathMetrics p = Simulate(PanelA(Scheme::kStaSign), o).path;
  ASSERT_TRUE(p.started_on_invariant && !std::isnan(p.departed_at));
  const CliRun departs = RunCli(sign + " --arith order-b");
  ASSERT_EQ(departs.status, 0) << departs.err;
  const std::string line =
      fmt::format("  departed the invariant at t = {:.7g} s (eo at {:.7g} s; {:.7g} s off it)\n",
                  p.departed_at, p.eo_departed_at, p.time_off_invariant);
  EXPECT_NE(departs.out.find(line), std::string::npos) << departs.out;
  const CliRun kicked = RunCli(sign + " --eo-0 1e-13");
  ASSERT_EQ(kicked.status, 0) << kicked.err;
  EXPECT_NE(kicked.out.find("  started off the invariant (eo(0) != 0)\n"), std::string::npos)
      << kicked.out;
  const CliRun ii = RunCli("simulate --scheme ii --kp 1600 --kv 400 --dt 1e-3 --T 1");
  ASSERT_EQ(ii.status, 0) << ii.err;
  EXPECT_EQ(ii.out.find("invariant"), std::string::npos) << ii.out;
}

// The vector realisation: libmvec's sin and tanh. Deterministic, independent of the lane it runs
// in and of its neighbours, close to plain on a robust figure but not bit-identical to it.
TEST(VectorRealisation, IsDeterministicLaneIndependentAndNotPlain) {
  if (!vector_abi::Available()) {
    std::string why;
    EXPECT_FALSE(ArithmeticIsValid(Arithmetic::kVector, "euler", &why));
    EXPECT_NE(why.find("--arith vector"), std::string::npos);
    GTEST_SKIP() << "no libmvec or AVX2: --arith vector is refused (" << why << ")";
  }
  LoopConfig c = PanelA(Scheme::kStaBoundaryLayer);
  c.eo_0 = 1e-12;  // off the invariant: the generic plateau, ISC near 2081
  SimulationOptions o = Euler();
  o.arithmetic = Arithmetic::kVector;
  const SimulationResult v1 = Simulate(c, o);
  const SimulationResult v2 = Simulate(c, o);
  ASSERT_TRUE(v1.ok()) << v1.message;
  ExpectSame(v1, v2, "vector, twice");
  // In lane 5 of 8 beside other configurations: the same bits.
  std::vector<LoopConfig> configs(8, PanelB(Scheme::kStaBoundaryLayer));
  for (int l = 0; l < 8; ++l) configs[l].xh2_0 += 0.1 * l;
  configs[5] = c;
  ExpectSame(SimulateLanes<8>(configs, o)[5], v1, "vector in lane 5");
  SimulationOptions plain_o = o;
  plain_o.arithmetic = Arithmetic::kPlain;
  const SimulationResult plain = Simulate(c, plain_o);
  EXPECT_FALSE(SameBits(v1.metrics.isc, plain.metrics.isc) &&
               SameBits(v1.metrics.ise, plain.metrics.ise) &&
               SameBits(v1.metrics.itae, plain.metrics.itae));
  EXPECT_NEAR(v1.metrics.isc, plain.metrics.isc, 1e-2 * plain.metrics.isc);
  EXPECT_NEAR(v1.metrics.ise, plain.metrics.ise, 1e-2 * plain.metrics.ise);
}

TEST(VectorRealisation, IsRefusedWhereItIsNotDefined) {
  LoopConfig ii = PanelA(Scheme::kIi);
  SimulationOptions o = Euler();
  o.arithmetic = Arithmetic::kVector;
  const SimulationResult r = Simulate(ii, o);
  EXPECT_EQ(r.status, SimulationStatus::kFailed);
  EXPECT_NE(r.message.find("--arith vector"), std::string::npos) << r.message;
  SimulationOptions rk4 = o;
  rk4.solver = "rk4";
  std::string why;
  EXPECT_FALSE(rk4.IsValid(&why));
  EXPECT_NE(why.find("--arith vector"), std::string::npos) << why;
  // Not a default ensemble member; an explicit axis value of `roundoff` only.
  const RoundoffOptions defaults;
  for (Arithmetic a : defaults.realisations) EXPECT_NE(a, Arithmetic::kVector);
  RoundoffOptions with_vector;
  with_vector.realisations = {Arithmetic::kVector};
  std::vector<std::string> skipped;
  EXPECT_TRUE(RoundoffMembers(ii, Euler(), with_vector, &skipped).empty());
  ASSERT_EQ(skipped.size(), 1u);
}

// The CLI: `simulate --arith vector` runs where it is defined and is a usage error elsewhere
// (one line on stderr, exit 2, nothing on stdout).
TEST(VectorRealisation, Cli) {
  using test_support::CliRun;
  using test_support::RunCli;
  const CliRun ii = RunCli("simulate --scheme ii --kp 1600 --kv 1100 --dt 1e-3 --arith vector");
  EXPECT_EQ(ii.status, 2);
  EXPECT_TRUE(ii.out.empty());
  EXPECT_EQ(ii.err.rfind("obsverify: error: --arith vector is defined for the STA schemes", 0), 0u)
      << ii.err;
  const CliRun r = RunCli(
      "simulate --scheme sta-bl --kp 1600 --kv 1100 --L 15 --dt 1e-3 --T 5 --eo-0 1e-12 --arith "
      "vector --json");
  if (!vector_abi::Available()) {
    EXPECT_EQ(r.status, 2) << r.err;
    return;
  }
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("\"arithmetic\": \"vector\""), std::string::npos) << r.out;
}

// Independent runs (a map's points and members) batch like an ensemble's members: the runs the
// kernel reproduces share a batch only with the same scheme, reference and options, and every
// job's result is its own Simulate(), bit for bit, whatever the batching.
TEST(JobBatches, ShareLanesOnlyWithEqualOptionsAndAreTheScalarRuns) {
  std::vector<SimulationJob> jobs;
  for (double kp : {1600.0, 2500.0, 6400.0})
    for (double kv : {100.0, 160.0, 1100.0}) {
      LoopConfig c = PanelA(Scheme::kStaSign);
      c.gains = {kp, kv};
      jobs.push_back({c, Euler(1e-3, 3)});  // jobs 0..8: one scheme and grid
    }
  jobs.push_back({PanelB(Scheme::kStaBoundaryLayer), Euler(1e-3, 3)});  // 9: another scheme
  jobs.push_back({PanelA(Scheme::kIi), Euler(1e-3, 3)});                // 10: no lanes (I&I)
  jobs.push_back({PanelA(Scheme::kStaSign), Euler(5e-4, 3)});           // 11: another grid
  SimulationOptions fused = Euler(1e-3, 3);
  fused.arithmetic = Arithmetic::kFused;
  jobs.push_back({PanelA(Scheme::kStaSign), fused});  // 12: its own translation unit
  SimulationOptions order_b = Euler(1e-3, 3);
  order_b.arithmetic = Arithmetic::kObserverOrderB;
  jobs.push_back({PanelB(Scheme::kStaSign), order_b});  // 13: another realisation
  SimulationOptions window = Euler(1e-3, 3);
  window.t_from = 1;
  jobs.push_back({PanelB(Scheme::kStaSign), window});  // 14: another window

  const std::vector<MemberBatch> batches = BatchJobs(jobs, 8);
  std::vector<int> batch_of(jobs.size(), -1);
  for (std::size_t b = 0; b < batches.size(); ++b)
    for (int j : batches[b].members) {
      EXPECT_EQ(batch_of[j], -1) << "job " << j << " in two batches";
      batch_of[j] = static_cast<int>(b);
    }
  for (int b : batch_of) EXPECT_GE(b, 0);
  // Jobs 0..7 fill one batch of 8, job 8 opens the next; every other job is alone.
  EXPECT_EQ(batches[0].members, (std::vector<int>{0, 1, 2, 3, 4, 5, 6, 7}));
  EXPECT_TRUE(batches[0].lanes);
  EXPECT_EQ(batches[1].members, (std::vector<int>{8}));
  for (int j = 9; j < static_cast<int>(jobs.size()); ++j)
    EXPECT_EQ(batches[batch_of[j]].members.size(), 1u) << j;
  EXPECT_FALSE(batches[batch_of[10]].lanes);
  EXPECT_FALSE(batches[batch_of[12]].lanes);
  EXPECT_TRUE(batches[batch_of[13]].lanes);

  for (const MemberBatch& b : batches) {
    const std::vector<SimulationResult> r = RunJobBatch(jobs, b, 8);
    ASSERT_EQ(r.size(), b.members.size());
    for (std::size_t i = 0; i < r.size(); ++i) {
      const int j = b.members[i];
      ExpectSame(r[i], Simulate(jobs[j].config, jobs[j].options), "job " + std::to_string(j));
    }
  }

  // SameOptions tells every field apart, an unset sup_from (NaN) equal to itself.
  const SimulationOptions base = Euler();
  EXPECT_TRUE(SameOptions(base, base));
  SimulationOptions other = base;
  other.divergence_bound = 1e5;
  EXPECT_FALSE(SameOptions(base, other));
  other = base;
  other.plant_solver = "dopri5";
  EXPECT_FALSE(SameOptions(base, other));
  other = base;
  other.sup_from = 0;
  EXPECT_FALSE(SameOptions(base, other));
}

}  // namespace
}  // namespace obsverify
