// The reference's speed-ups are exact: the skip of exp(-2t^3) where it is +0
// (models/reference.h) and the shared tables of samples (models/reference_samples.h,
// solvers/loop/reference_sample_cache.h) give the same bits as the evaluation they replace, on
// every grid point of the studies' grids; and a run with the table gives the same bits as one
// without.
#include "models/reference_samples.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <string>
#include <thread>
#include <vector>

#include "models/loop_config.h"
#include "models/reference.h"
#include "solvers/loop/reference_sample_cache.h"
#include "solvers/loop/simulate.h"

namespace obsverify {
namespace {

std::uint64_t Bits(double x) { return std::bit_cast<std::uint64_t>(x); }

// Bit for bit, so that +0 and -0 differ.
bool SameBits(const ReferenceSample& a, const ReferenceSample& b) {
  return Bits(a.xd) == Bits(b.xd) && Bits(a.xd_dot) == Bits(b.xd_dot) &&
         Bits(a.xd_ddot) == Bits(b.xd_ddot);
}

// Every grid of the shipped studies and verify (h down to 1e-5, T up to 120 s).
TEST(ReferenceSkipTest, BitIdenticalOnEveryGridPoint) {
  const Reference ref(ReferenceKind::kPaper);
  for (double h : {1e-2, 5e-3, 2e-3, 1e-3, 5e-4, 2e-4, 1e-4, 5e-5, 2e-5, 1e-5}) {
    const double T = h < 1e-4 ? 60.0 : 120.0;
    const long n = GridSteps(T, h);
    ASSERT_GT(n, 0);
    long mismatches = 0, skipped = 0;
    for (long k = 0; k <= n; ++k) {
      const double t = static_cast<double>(k) * h;
      skipped += t >= reference_internal::kPaperExpZero;
      mismatches += !SameBits(ref.Evaluate(t), reference_internal::PaperReference<false>(t));
      mismatches += Bits(ref.Jerk(t)) != Bits(reference_internal::PaperJerk<false>(t));
    }
    EXPECT_EQ(mismatches, 0) << "h = " << h;
    EXPECT_GT(skipped, n / 2) << "h = " << h;  // the skip is taken, not vacuous
  }
}

// Off the grids: ulp by ulp across the threshold, and spread out to 1e4 s.
TEST(ReferenceSkipTest, BitIdenticalAroundTheThresholdAndBeyond) {
  const Reference ref(ReferenceKind::kPaper);
  std::vector<double> ts;
  double up = reference_internal::kPaperExpZero, down = up;
  for (int i = 0; i < 20000; ++i) {
    ts.push_back(up);
    ts.push_back(down);
    up = std::nextafter(up, 1e9);
    down = std::nextafter(down, 0.0);
  }
  std::uint64_t state = 12345;  // a fixed linear congruential sequence
  for (int i = 0; i < 200000; ++i) {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    ts.push_back(7.0 + 1e4 * static_cast<double>(state >> 11) * 0x1p-53);
  }
  for (double t : ts) {
    ASSERT_TRUE(SameBits(ref.Evaluate(t), reference_internal::PaperReference<false>(t)))
        << "t = " << t;
    ASSERT_EQ(Bits(ref.Jerk(t)), Bits(reference_internal::PaperJerk<false>(t))) << "t = " << t;
    if (t >= reference_internal::kPaperExpZero) {
      // What the skip stands for: exp returns exactly +0 (not -0, not a subnormal).
      ASSERT_EQ(Bits(std::exp(-2.0 * (t * t) * t)), Bits(0.0)) << "t = " << t;
    }
  }
}

// The table is lossless, including the signs of the zeros it stores as bits (both signs
// occur, so the sign bits are exercised), and answers only the grid's own times.
TEST(ReferenceSamplesTest, LosslessOnTheGridAndNotFoundOffIt) {
  for (ReferenceKind kind : {ReferenceKind::kPaper, ReferenceKind::kMultisine}) {
    const Reference ref(kind);
    for (double h : {1e-3, 2e-4, 1e-4}) {
      const long n = GridSteps(60.0, h);
      const auto table = ReferenceSamples::Build(ref, h, n);
      ASSERT_TRUE(table.has_value());
      long mismatches = 0, missing = 0, negative_zeros = 0, positive_zeros = 0, off_found = 0;
      for (long k = 0; k <= n; ++k) {
        const double t = static_cast<double>(k) * h;
        ReferenceSample r;
        if (!table->Find(t, &r)) {
          ++missing;
          continue;
        }
        const ReferenceSample e = ref.Evaluate(t);
        mismatches += !SameBits(r, e);
        if (k >= table->head_size()) {
          negative_zeros += std::signbit(e.xd_dot) + std::signbit(e.xd_ddot);
          positive_zeros += !std::signbit(e.xd_dot) + !std::signbit(e.xd_ddot);
        }
        off_found += table->Find(t + 0.5 * h, &r);  // a stage time, not a grid point
      }
      EXPECT_EQ(missing, 0);
      EXPECT_EQ(mismatches, 0);
      EXPECT_EQ(off_found, 0);
      ReferenceSample r;
      EXPECT_FALSE(table->Find(static_cast<double>(n + 1) * h, &r));
      EXPECT_FALSE(table->Find(-0.0, &r));  // -0 is not the grid's t_0 = +0
      EXPECT_FALSE(table->Find(std::nan(""), &r));
      if (kind == ReferenceKind::kPaper) {
        EXPECT_GT(negative_zeros, 0);
        EXPECT_GT(positive_zeros, 0);
        // Full samples only before kPaperExpZero.
        EXPECT_LE(table->head_size(), static_cast<long>(reference_internal::kPaperExpZero / h) + 2);
        EXPECT_LE(table->Bytes(), ReferenceSampleCache::PredictedBytes(kind, h, n));
      } else {
        EXPECT_EQ(table->head_size(), n + 1);
      }
    }
  }
}

TEST(ReferenceSampleCacheTest, OneTablePerGridSharedAcrossThreads) {
  ReferenceSampleCache cache;
  std::vector<std::shared_ptr<const ReferenceSamples>> got(4);
  std::vector<std::thread> threads;
  for (int i = 0; i < 4; ++i) {
    threads.emplace_back([&, i] { got[i] = cache.Get(ReferenceKind::kPaper, 1e-4, 600000); });
  }
  for (auto& t : threads) t.join();
  ASSERT_NE(got[0], nullptr);
  for (const auto& g : got) EXPECT_EQ(g.get(), got[0].get());
  EXPECT_EQ(cache.counters().builds, 1);
  EXPECT_EQ(cache.counters().hits, 3);
  // Another grid or kind is another table.
  EXPECT_NE(cache.Get(ReferenceKind::kPaper, 2e-4, 300000).get(), got[0].get());
  EXPECT_NE(cache.Get(ReferenceKind::kMultisine, 1e-4, 600000).get(), got[0].get());
}

TEST(ReferenceSampleCacheTest, OnSecondRequestTheFirstRunGoesWithoutATable) {
  using Build = ReferenceSampleCache::Build;
  ReferenceSampleCache cache;
  EXPECT_EQ(cache.Get(ReferenceKind::kPaper, 1e-3, 60000, Build::kOnSecondRequest), nullptr);
  EXPECT_EQ(cache.counters().deferred, 1);
  EXPECT_EQ(cache.counters().builds, 0);
  const auto second = cache.Get(ReferenceKind::kPaper, 1e-3, 60000, Build::kOnSecondRequest);
  ASSERT_NE(second, nullptr);
  EXPECT_EQ(cache.counters().builds, 1);
  EXPECT_EQ(cache.Get(ReferenceKind::kPaper, 1e-3, 60000, Build::kOnSecondRequest), second);
  EXPECT_EQ(cache.counters().hits, 2);
  EXPECT_EQ(cache.counters().deferred, 1);
  // A grid asked for first with kOnFirstRequest is built at once.
  EXPECT_NE(cache.Get(ReferenceKind::kPaper, 2e-3, 30000), nullptr);
  EXPECT_EQ(cache.counters().builds, 2);
}

TEST(ReferenceSampleCacheTest, BudgetRefusesAndEvicts) {
  const std::size_t one =
      ReferenceSampleCache::PredictedBytes(ReferenceKind::kMultisine, 1e-3, 60000);
  ReferenceSampleCache cache(one + one / 2);
  EXPECT_EQ(cache.Get(ReferenceKind::kMultisine, 1e-4, 600000), nullptr);  // alone too big
  EXPECT_EQ(cache.counters().refused, 1);
  const auto a = cache.Get(ReferenceKind::kMultisine, 1e-3, 60000);
  const auto b = cache.Get(ReferenceKind::kMultisine, 1e-3, 60001);
  ASSERT_NE(a, nullptr);
  ASSERT_NE(b, nullptr);
  EXPECT_LE(cache.counters().bytes, one + one / 2);  // a was dropped, and lives on in `a`
  ReferenceSample r;
  EXPECT_TRUE(a->Find(1.0, &r));
  EXPECT_NE(cache.Get(ReferenceKind::kMultisine, 1e-3, 60000).get(), a.get());  // rebuilt
}

// A whole run reads its reference from the shared table (Simulate() under euler) or evaluates
// it (the cache's budget set to 0): the same bits in every figure, with and without a recording.
TEST(ReferenceSamplesTest, RunWithTableIsBitIdenticalToRunWithout) {
  ReferenceSampleCache& cache = ReferenceSampleCache::Shared();
  for (Scheme scheme :
       {Scheme::kIi, Scheme::kStaSign, Scheme::kStaBoundaryLayer, Scheme::kStaImplicit}) {
    LoopConfig c;
    c.scheme = scheme;
    c.reference = scheme == Scheme::kIi ? ReferenceKind::kMultisine : ReferenceKind::kPaper;
    SimulationOptions o;
    o.dt = 1e-4;
    o.T = 12;  // past kPaperExpZero
    o.t_from = 1;
    std::vector<double> with_u, without_u;
    Recording rec;
    rec.every = 0.01;
    rec.sink = [&](const TrajectorySample& s) { with_u.push_back(s.out.u); };
    // The grid's table exists (Simulate() alone builds it from its second run on).
    ASSERT_NE(cache.Get(c.reference, o.dt, GridSteps(o.T, o.dt)), nullptr);
    const long hits = cache.counters().hits;
    const SimulationResult with = Simulate(c, o, &rec);
    EXPECT_EQ(cache.counters().hits, hits + 1);
    cache.SetBudget(0);
    rec.sink = [&](const TrajectorySample& s) { without_u.push_back(s.out.u); };
    const SimulationResult without = Simulate(c, o, &rec);
    cache.SetBudget(ReferenceSampleCache::kDefaultBudget);
    ASSERT_TRUE(with.ok()) << with.message;
    ASSERT_TRUE(without.ok()) << without.message;
    const std::string name(SchemeName(scheme));
    EXPECT_EQ(Bits(with.metrics.ise), Bits(without.metrics.ise)) << name;
    EXPECT_EQ(Bits(with.metrics.itae), Bits(without.metrics.itae)) << name;
    EXPECT_EQ(Bits(with.metrics.isc), Bits(without.metrics.isc)) << name;
    EXPECT_EQ(Bits(with.path.u_tv), Bits(without.path.u_tv)) << name;
    EXPECT_EQ(Bits(with.path.e2_sup), Bits(without.path.e2_sup)) << name;
    EXPECT_EQ(with.path.on_invariant, without.path.on_invariant) << name;
    ASSERT_EQ(with_u.size(), without_u.size());
    for (std::size_t i = 0; i < with_u.size(); ++i) {
      ASSERT_EQ(Bits(with_u[i]), Bits(without_u[i])) << name << " sample " << i;
    }
  }
}

}  // namespace
}  // namespace obsverify
