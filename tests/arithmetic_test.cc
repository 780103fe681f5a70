// The pinned arithmetic and its realisations (docs/model.md §4).
//
// Golden values: produced by this pinned build (gcc 12, x86-64, -O3 Release, -ffp-contract=off,
// no -march) with `build/obsverify simulate ... --json`, each metric printed as a hex float
// (Python float.hex() of the JSON number, which nlohmann writes to round-trip precision). They
// are compared to the last bit: a change of compiler, flags or operation order that moves a
// figure of the default build fails here, in CI, before it moves a verdict. If such a change
// is intended, regenerate them the same way and say why in the commit.
#include "solvers/realisations/arithmetic.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "solvers/loop/simulate.h"

namespace obsverify {
namespace {

struct Golden {
  const char* name;
  Scheme scheme;
  double kp, kv, L, eo_0;
  Metrics metrics;
};

// All at h = 1 ms, T = 60 s, the default priors and starts.
const std::vector<Golden>& Goldens() {
  static const std::vector<Golden> g{
      // Panel A, boundary-layer STA (on its invariant: the nominal response of (M8)).
      {"sta-bl panel A",
       Scheme::kStaBoundaryLayer,
       1600,
       1100,
       15,
       0,
       {0x1.e9279eaf28781p-6, 0x1.1c6706cc5a75dp-3, 0x1.0b60eaccf00b9p+11}},
      // Sign STA knocked off eo = 0 by 1e-12 (the round-off study's kind of member).
      {"sta-sign eo kick",
       Scheme::kStaSign,
       1600,
       1100,
       20,
       1e-12,
       {0x1.425aadb2996b7p-5, 0x1.6fbe7f3533c0cp+4, 0x1.29fec269ded39p+13}},
      // I&I, Table 1's kv = 400.
      {"ii",
       Scheme::kIi,
       1600,
       400,
       15,
       0,
       {0x1.b9027b019344cp-1, 0x1.f4b4c18bb8ccep+3, 0x1.0efdd6f030eb1p+11}},
  };
  return g;
}

LoopConfig Config(const Golden& g) {
  LoopConfig c;
  c.scheme = g.scheme;
  c.gains = {g.kp, g.kv};
  c.L = g.L;
  c.eo_0 = g.eo_0;
  return c;
}

bool SameBits(double a, double b) {
  return (std::isnan(a) && std::isnan(b)) ||
         std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

SimulationOptions Options(Arithmetic a) {
  SimulationOptions o;
  o.dt = 1e-3;
  o.arithmetic = a;
  return o;
}

// The sign STA of the audit: (1600, 1100), L = 20, exact prior and start.
LoopConfig SignStaExact() {
  LoopConfig c;
  c.scheme = Scheme::kStaSign;
  c.gains = {1600, 1100};
  c.L = 20;
  return c;
}

TEST(PinnedArithmetic, GoldenFiguresToTheLastBit) {
  for (const Golden& g : Goldens()) {
    const SimulationResult r = Simulate(Config(g), Options(Arithmetic::kPlain));
    ASSERT_TRUE(r.ok()) << g.name << ": " << r.message;
    // EXPECT_EQ on doubles: bit equality is the point (the values are neither NaN nor -0).
    EXPECT_EQ(r.metrics.ise, g.metrics.ise) << g.name;
    EXPECT_EQ(r.metrics.itae, g.metrics.itae) << g.name;
    EXPECT_EQ(r.metrics.isc, g.metrics.isc) << g.name;
  }
}

// With an exact start the plain sign STA stays on eo = 0 and e2 = 0 bit for bit (§1.4), and its
// figures are the boundary layer's nominal ones; another operation order of the observer's
// model leaves the set by round-off.
TEST(PinnedArithmetic, ExactStartStaysOnTheInvariantOnlyInThePlantOrder) {
  for (Arithmetic a :
       {Arithmetic::kPlain, Arithmetic::kObserverOrderB, Arithmetic::kObserverOrderC}) {
    long samples = 0, off = 0;
    Recording rec;
    rec.sink = [&](const TrajectorySample& s) {
      ++samples;
      off += (s.x[2] != s.x[0]) || (s.x[3] != s.x[1]);
    };
    const SimulationResult r = Simulate(SignStaExact(), Options(a), &rec);
    ASSERT_TRUE(r.ok()) << r.message;
    EXPECT_EQ(samples, 60001);
    if (a == Arithmetic::kPlain) {
      EXPECT_EQ(off, 0);
    } else {
      EXPECT_GT(off, 0) << ArithmeticName(a);
    }
  }
}

TEST(Realisations, AreDeterministicAndDifferFromPlain) {
  std::vector<Arithmetic> variants{Arithmetic::kObserverOrderB, Arithmetic::kObserverOrderC};
  if (CpuHasFma()) variants.push_back(Arithmetic::kFused);
  const SimulationResult plain = Simulate(SignStaExact(), Options(Arithmetic::kPlain));
  ASSERT_TRUE(plain.ok());
  for (Arithmetic a : variants) {
    const SimulationResult r1 = Simulate(SignStaExact(), Options(a));
    const SimulationResult r2 = Simulate(SignStaExact(), Options(a));
    ASSERT_TRUE(r1.ok()) << ArithmeticName(a) << ": " << r1.message;
    EXPECT_EQ(r1.metrics.ise, r2.metrics.ise) << ArithmeticName(a);
    EXPECT_EQ(r1.metrics.itae, r2.metrics.itae) << ArithmeticName(a);
    EXPECT_EQ(r1.metrics.isc, r2.metrics.isc) << ArithmeticName(a);
    // Another rounding: some figure moves, at least in its last bits (whether the run also
    // leaves eo = 0 depends on how the compiler contracted plant and observer).
    EXPECT_TRUE(r1.metrics.ise != plain.metrics.ise || r1.metrics.itae != plain.metrics.itae ||
                r1.metrics.isc != plain.metrics.isc)
        << ArithmeticName(a);
    EXPECT_EQ(r1.stats.steps, plain.stats.steps);
  }
}

// Fused differs from plain in the low bits even where no invariant is involved (the I&I loop),
// and the fused path records like the plain one.
TEST(Realisations, FusedIsCloseToPlainOnASmoothLoopAndRecords) {
  if (!CpuHasFma()) GTEST_SKIP() << "no FMA on this CPU: --arith fused is refused";
  const Golden& ii = Goldens()[2];
  long samples = 0;
  Recording rec;
  rec.every = 0.01;
  rec.sink = [&](const TrajectorySample& s) {
    ++samples;
    EXPECT_EQ(s.x.size(), 5u);
  };
  const SimulationResult r = Simulate(Config(ii), Options(Arithmetic::kFused), &rec);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_EQ(samples, 6001);
  EXPECT_NE(r.metrics.ise, ii.metrics.ise);
  EXPECT_NEAR(r.metrics.ise, ii.metrics.ise, 1e-3 * ii.metrics.ise);
  EXPECT_NEAR(r.metrics.isc, ii.metrics.isc, 1e-3 * ii.metrics.isc);
}

// Without a recording the fused unit takes the path facts itself
// (solvers/realisations/fused_realisation.h); with one, Simulate() takes them from the recorded
// samples. Both are the same bits, windows and schemes alike, and the other fields do not depend on
// the route.
TEST(Realisations, FusedPathFactsTakenInsideAreTheRecordedOnes) {
  if (!CpuHasFma()) GTEST_SKIP() << "no FMA on this CPU: --arith fused is refused";
  const auto bits = [](double v) { return std::bit_cast<std::uint64_t>(v); };
  int generic = 0;
  for (Scheme scheme :
       {Scheme::kStaSign, Scheme::kStaBoundaryLayer, Scheme::kStaImplicit, Scheme::kIi}) {
    for (double sup_from : {std::numeric_limits<double>::quiet_NaN(), 3.0}) {
      LoopConfig c;
      c.scheme = scheme;
      c.gains = {6400, 160};
      c.L = 40;
      c.xh2_0 = 2;
      SimulationOptions o;
      o.dt = 1e-3;
      o.T = 6;
      o.t_from = 1;
      o.sup_from = sup_from;
      o.arithmetic = Arithmetic::kFused;
      Recording rec;
      rec.every = 0;
      rec.sink = [](const TrajectorySample&) {};
      const SimulationResult inside = Simulate(c, o), recorded = Simulate(c, o, &rec);
      const std::string what =
          std::string(SchemeName(scheme)) + " sup_from " + std::to_string(sup_from);
      ASSERT_TRUE(inside.ok() && recorded.ok()) << what << ": " << inside.message;
      EXPECT_EQ(bits(inside.path.eo_sup), bits(recorded.path.eo_sup)) << what;
      EXPECT_EQ(bits(inside.path.e2_sup), bits(recorded.path.e2_sup)) << what;
      EXPECT_EQ(bits(inside.path.u_tv), bits(recorded.path.u_tv)) << what;
      EXPECT_EQ(inside.path.on_invariant, recorded.path.on_invariant) << what;
      EXPECT_EQ(inside.path.started_on_invariant, recorded.path.started_on_invariant) << what;
      EXPECT_TRUE(SameBits(inside.path.departed_at, recorded.path.departed_at)) << what;
      EXPECT_TRUE(SameBits(inside.path.eo_departed_at, recorded.path.eo_departed_at)) << what;
      EXPECT_TRUE(SameBits(inside.path.time_off_invariant, recorded.path.time_off_invariant))
          << what;
      EXPECT_EQ(bits(inside.metrics.ise), bits(recorded.metrics.ise)) << what;
      EXPECT_EQ(bits(inside.metrics.isc), bits(recorded.metrics.isc)) << what;
      EXPECT_EQ(inside.stats.steps, recorded.stats.steps) << what;
      EXPECT_FALSE(std::isnan(inside.path.u_tv)) << what;
      generic += !inside.path.on_invariant;
    }
  }
  EXPECT_GT(generic, 0);  // fused leaves the invariant: the sups are not all zero
}

// The exact start under the fused realisation leaves the invariant during the run: the facts
// the fused unit takes itself are the ones read off the recording of every sample (the first
// sample off xh = x, the first with eo != 0, h times the samples k < n with eo != 0), and the
// recorded route gives the same bits.
TEST(Realisations, FusedExactRunDepartsWhereTheRecordingSaysSo) {
  if (!CpuHasFma()) GTEST_SKIP() << "no FMA on this CPU: --arith fused is refused";
#if defined(__SANITIZE_ADDRESS__)
  // The sanitizer build contracts the plant and the observer alike: its fused run stays on
  // eo = 0 (tests/cli_studies_test.cc says the same), so there is no departure to compare.
  GTEST_SKIP() << "the sanitizer build's fused run does not leave eo = 0";
#endif
  const double h = 1e-3;
  SimulationOptions o = Options(Arithmetic::kFused);
  o.T = 20;
  double departed = std::nan(""), eo_departed = std::nan("");
  long samples = 0, off = 0;
  bool started = false;
  Recording rec;
  rec.sink = [&](const TrajectorySample& s) {
    const bool eo_off = s.x[2] != s.x[0];
    if (samples++ == 0) started = !eo_off && s.x[3] == s.x[1];
    if (std::isnan(departed) && (eo_off || s.x[3] != s.x[1])) departed = s.t;
    if (std::isnan(eo_departed) && eo_off) eo_departed = s.t;
    off += eo_off && s.t < o.T - h / 2;
  };
  const SimulationResult inside = Simulate(SignStaExact(), o);
  const SimulationResult recorded = Simulate(SignStaExact(), o, &rec);
  ASSERT_TRUE(inside.ok() && recorded.ok()) << inside.message;
  ASSERT_EQ(samples, 20001);
  const PathMetrics& p = inside.path;
  EXPECT_TRUE(started);
  EXPECT_TRUE(p.started_on_invariant);
  EXPECT_FALSE(p.on_invariant);
  ASSERT_FALSE(std::isnan(departed));
  EXPECT_GT(departed, 0);
  EXPECT_EQ(p.departed_at, departed);
  EXPECT_EQ(p.eo_departed_at, eo_departed);
  EXPECT_NEAR(p.time_off_invariant, h * static_cast<double>(off), 1e-9);
  EXPECT_GT(p.time_off_invariant, 0);
  EXPECT_EQ(recorded.path.started_on_invariant, p.started_on_invariant);
  EXPECT_TRUE(SameBits(recorded.path.departed_at, p.departed_at));
  EXPECT_TRUE(SameBits(recorded.path.eo_departed_at, p.eo_departed_at));
  EXPECT_TRUE(SameBits(recorded.path.time_off_invariant, p.time_off_invariant));
  // The plain exact run never leaves: started, never departed, no time off.
  const SimulationResult plain = Simulate(SignStaExact(), Options(Arithmetic::kPlain));
  ASSERT_TRUE(plain.ok()) << plain.message;
  EXPECT_TRUE(plain.path.started_on_invariant && plain.path.on_invariant);
  EXPECT_TRUE(std::isnan(plain.path.departed_at));
  EXPECT_TRUE(std::isnan(plain.path.eo_departed_at));
  EXPECT_EQ(plain.path.time_off_invariant, 0);
  // The I&I has no eo: every fact is NaN or false.
  LoopConfig ii = SignStaExact();
  ii.scheme = Scheme::kIi;
  const SimulationResult r = Simulate(ii, Options(Arithmetic::kPlain));
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_FALSE(r.path.started_on_invariant);
  EXPECT_TRUE(std::isnan(r.path.departed_at) && std::isnan(r.path.eo_departed_at) &&
              std::isnan(r.path.time_off_invariant));
}

TEST(Realisations, NamesRoundTrip) {
  for (Arithmetic a : {Arithmetic::kPlain, Arithmetic::kFused, Arithmetic::kObserverOrderB,
                       Arithmetic::kObserverOrderC}) {
    EXPECT_EQ(ParseArithmetic(ArithmeticName(a)), a);
  }
  EXPECT_FALSE(ParseArithmetic("fma").has_value());
  EXPECT_EQ(ArithmeticNames(), "plain, fused, order-b, order-c, vector");
}

// Realisations are Euler-only; anything else is refused with the option named, never run
// silently in the plain arithmetic.
TEST(Realisations, OtherSolversAreRefused) {
  for (const char* solver : {"rk4", "dopri5", "cvode-bdf", "sampled"}) {
    SimulationOptions o = Options(Arithmetic::kObserverOrderB);
    o.solver = solver;
    std::string error;
    EXPECT_FALSE(o.IsValid(&error)) << solver;
    EXPECT_NE(error.find("--arith order-b"), std::string::npos) << error;
    const SimulationResult r = Simulate(SignStaExact(), o);
    EXPECT_EQ(r.status, SimulationStatus::kFailed);
    EXPECT_NE(r.message.find("--arith"), std::string::npos) << r.message;
  }
  SimulationOptions o = Options(Arithmetic::kPlain);
  o.solver = "rk4";
  EXPECT_TRUE(o.IsValid(nullptr));
}

}  // namespace
}  // namespace obsverify
