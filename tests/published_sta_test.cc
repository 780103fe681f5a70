// The paper's super-twisting figures recomputed by explicit Euler (docs/model.md §2) and compared
// with the published values: ISE and ISC within 0.5%, ITAE within 1%.
//
// Only the figures that our computation reproduces are asserted here; the ones it does not
// (Table 1 at L = 500; ISC and ITAE of the 1 ms boundary-layer runs at (1600,1100) and the
// ISC at (2500,100); every sign run at (1600,1100), 1 ms; the Panel B sign ITAE/ISC; all I&I
// figures) are measured and reported as "differs" by `obsverify verify`, never loosened here.
//
// Sign rows started on the sliding surface: with the exact prior and start our loop keeps
// eo = 0 exactly (tests/euler_test.cc), so a sign run equals the boundary-layer run. The
// paper's sign figures differ from its b.l. ones, i.e. its runs left the surface through
// round-off. We model that by leaving the surface with a negligible initial observer error
// (1e-12 in eo(0) or in xh2(0), of either sign: a four-member ensemble) and compare the
// ensemble mean: a chattering run's figure is a distribution over how round-off kicks it off
// the surface, not one number. At (2500,100), 1 ms, the members of the ISC spread over
// 5964..6009 (+-0.4%); at 0.1 ms they agree to 0.03%.
#include <gtest/gtest.h>

#include <vector>

#include "solvers/loop/simulate.h"

namespace obsverify {
namespace {

enum class Metric { kIse, kItae, kIsc };

struct Published {
  const char* where;
  Scheme scheme;
  double kp, kv, L, h;
  double xh2_0;
  bool wrong_prior;
  bool ensemble;  // leave the sliding surface (see above) and average four members
  Metric metric;
  double value;
};
// The test's name in ctest (otherwise gtest prints the object's bytes, pointers included).
void PrintTo(const Published& p, std::ostream* os) { *os << p.where; }

double Get(const Metrics& m, Metric k) {
  return k == Metric::kIse ? m.ise : (k == Metric::kItae ? m.itae : m.isc);
}

class PublishedStaTest : public ::testing::TestWithParam<Published> {};

TEST_P(PublishedStaTest, WithinTolerance) {
  const Published& p = GetParam();
  LoopConfig c;
  c.scheme = p.scheme;
  c.gains = {p.kp, p.kv};
  c.L = p.L;
  c.xh2_0 = p.xh2_0;
  if (p.wrong_prior) c.prior = std::array<double, 2>{0.01, 0.01};
  SimulationOptions o;
  o.dt = p.h;
  std::vector<std::array<double, 2>> kicks{{0.0, 0.0}};  // (eo(0), xh2(0) offset)
  if (p.ensemble) kicks = {{1e-12, 0.0}, {-1e-12, 0.0}, {0.0, 1e-12}, {0.0, -1e-12}};
  double measured = 0;
  for (const auto& kick : kicks) {
    LoopConfig member = c;
    member.eo_0 = kick[0];
    member.xh2_0 += kick[1];
    const SimulationResult r = Simulate(member, o);
    ASSERT_TRUE(r.ok()) << r.message;
    measured += Get(r.metrics, p.metric) / static_cast<double>(kicks.size());
  }
  const double tol = p.metric == Metric::kItae ? 0.01 : 0.005;
  EXPECT_NEAR(measured / p.value, 1.0, tol) << p.where << ": measured " << measured;
}

constexpr Scheme kBl = Scheme::kStaBoundaryLayer;
constexpr Scheme kSg = Scheme::kStaSign;
constexpr Metric kIse = Metric::kIse, kItae = Metric::kItae, kIsc = Metric::kIsc;

INSTANTIATE_TEST_SUITE_P(
    Paper, PublishedStaTest,
    ::testing::Values(
        // Table 1: STA ISE against L, (1600, 1100), 1 ms.
        Published{"T1 L=10", kBl, 1600, 1100, 10, 1e-3, 0, false, false, kIse, 0.02985},
        Published{"T1 L=20", kBl, 1600, 1100, 20, 1e-3, 0, false, false, kIse, 0.02985},
        Published{"T1 L=50", kBl, 1600, 1100, 50, 1e-3, 0, false, false, kIse, 0.02984},
        Published{"T1 L=100", kBl, 1600, 1100, 100, 1e-3, 0, false, false, kIse, 0.02981},
        Published{"T1 L=200", kBl, 1600, 1100, 200, 1e-3, 0, false, false, kIse, 0.02981},
        // Table 2: STA + b.l. column, kp = 1600, 1 ms.
        Published{"T2 kv=1100", kBl, 1600, 1100, 15, 1e-3, 0, false, false, kIse, 0.02985},
        Published{"T2 kv=600", kBl, 1600, 600, 15, 1e-3, 0, false, false, kIse, 0.01644},
        Published{"T2 kv=300", kBl, 1600, 300, 15, 1e-3, 0, false, false, kIse, 0.00821},
        Published{"T2 kv=160", kBl, 1600, 160, 15, 1e-3, 0, false, false, kIse, 0.00439},
        Published{"T2 kv=100", kBl, 1600, 100, 15, 1e-3, 0, false, false, kIse, 0.00287},
        // Table 3 (L = 20 as in Table 5): boundary-layer rows.
        Published{"T3 b.l. (1600,1100) 1ms ISE", kBl, 1600, 1100, 20, 1e-3, 0, false, false, kIse,
                  0.02985},
        Published{"T3 b.l. (1600,1100) 0.1ms ISE", kBl, 1600, 1100, 20, 1e-4, 0, false, false, kIse,
                  0.02981},
        Published{"T3/T5 b.l. (1600,1100) 0.1ms ISC", kBl, 1600, 1100, 20, 1e-4, 0, false, false,
                  kIsc, 2153},
        Published{"T3 b.l. (2500,100) 1ms ISE", kBl, 2500, 100, 20, 1e-3, 0, false, false, kIse,
                  0.00213},
        Published{"T3 b.l. (2500,100) 0.1ms ISE", kBl, 2500, 100, 20, 1e-4, 0, false, false, kIse,
                  0.00213},
        Published{"T3/T5 b.l. (2500,100) 0.1ms ISC", kBl, 2500, 100, 20, 1e-4, 0, false, false,
                  kIsc, 1942},
        // Table 3 / Table 5: sign rows at 0.1 ms and at (2500, 100), left the surface.
        Published{"T3 sign (1600,1100) 0.1ms ISE", kSg, 1600, 1100, 20, 1e-4, 0, false, true, kIse,
                  0.02981},
        Published{"T3/T5 sign (1600,1100) 0.1ms ISC", kSg, 1600, 1100, 20, 1e-4, 0, false, true,
                  kIsc, 3092},
        Published{"T3 sign (2500,100) 1ms ISE", kSg, 2500, 100, 20, 1e-3, 0, false, true, kIse,
                  0.00213},
        Published{"T3/T5 sign (2500,100) 1ms ISC", kSg, 2500, 100, 20, 1e-3, 0, false, true, kIsc,
                  5995},
        Published{"T3 sign (2500,100) 0.1ms ISE", kSg, 2500, 100, 20, 1e-4, 0, false, true, kIse,
                  0.00213},
        Published{"T3/T5 sign (2500,100) 0.1ms ISC", kSg, 2500, 100, 20, 1e-4, 0, false, true, kIsc,
                  3418},
        // Table 6, Panel A (published gains, exact prior and start, L = 15).
        Published{"T6A b.l. ISE", kBl, 1600, 1100, 15, 1e-3, 0, false, false, kIse, 0.02985},
        // Table 6, Panel B (kp = 6400, kv = 160, L = 40, xh2(0) = 2, prior (0.01, 0.01)).
        Published{"T6B b.l. ISE", kBl, 6400, 160, 40, 1e-3, 2, true, false, kIse, 0.00249},
        Published{"T6B b.l. ITAE", kBl, 6400, 160, 40, 1e-3, 2, true, false, kItae, 0.0676},
        Published{"T6B b.l. ISC", kBl, 6400, 160, 40, 1e-3, 2, true, false, kIsc, 2361},
        Published{"T6B sign ISE", kSg, 6400, 160, 40, 1e-3, 2, true, false, kIse, 0.00209}),
    [](const auto& test_info) {
      std::string name = test_info.param.where;
      for (char& ch : name)
        if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
      return name;
    });

}  // namespace
}  // namespace obsverify
