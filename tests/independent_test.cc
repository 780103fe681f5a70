// Cross-check of the project's closed loop against the independent plain implementation of
// docs/model.md §1–2 (tests/independent/plain_closed_loop.h, written separately from models/ and
// solvers/), on configurations that are not in the paper.
#include <gtest/gtest.h>

#include "solvers/loop/simulate.h"
#include "tests/independent/plain_closed_loop.h"

namespace obsverify {
namespace {

using independent::PlainConfig;
using independent::PlainScheme;

struct Case {
  const char* name;
  Scheme scheme;
  double kp, kv, h, L, xh2_0;
  std::array<double, 2> prior, thh_0;
  double t_from;
};
// The test's name in ctest (otherwise gtest prints the object's bytes, pointers included).
void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }

class IndependentTest : public ::testing::TestWithParam<Case> {};

TEST_P(IndependentTest, MetricsAgree) {
  const Case& k = GetParam();
  LoopConfig c;
  c.scheme = k.scheme;
  c.gains = {k.kp, k.kv};
  c.L = k.L;
  c.xh2_0 = k.xh2_0;
  c.prior = k.prior;
  c.thh_0 = k.thh_0;
  SimulationOptions o;
  o.dt = k.h;
  o.T = 20;
  o.t_from = k.t_from;
  const SimulationResult r = Simulate(c, o);
  ASSERT_TRUE(r.ok()) << r.message;

  PlainConfig p;
  p.scheme = k.scheme == Scheme::kIi                 ? PlainScheme::kIi
             : k.scheme == Scheme::kStaBoundaryLayer ? PlainScheme::kStaBoundaryLayer
                                                     : PlainScheme::kStaSign;
  p.kp = k.kp;
  p.kv = k.kv;
  p.h = k.h;
  p.T = 20;
  p.t_from = k.t_from;
  p.L = k.L;
  p.xh2_0 = k.xh2_0;
  p.prior1 = k.prior[0];
  p.prior2 = k.prior[1];
  p.thh0_1 = k.thh_0[0];
  p.thh0_2 = k.thh_0[1];
  const auto q = independent::RunPlain(p);
  ASSERT_FALSE(q.diverged);
  // Same equations, same order of steps: only the floating-point grouping of the two codes
  // may differ. The sign STA amplifies round-off, so it gets a looser (still tight) bound.
  const double tol = k.scheme == Scheme::kStaSign ? 1e-6 : 1e-10;
  EXPECT_NEAR(r.metrics.ise, q.ise, tol * q.ise);
  EXPECT_NEAR(r.metrics.itae, q.itae, tol * q.itae);
  EXPECT_NEAR(r.metrics.isc, q.isc, tol * q.isc);
  EXPECT_EQ(r.stats.steps, q.steps);
}

const std::array<double, 2> kTrue{5.317, 11.6403};

INSTANTIATE_TEST_SUITE_P(
    NotInThePaper, IndependentTest,
    ::testing::Values(
        Case{"ii_900_60", Scheme::kIi, 900, 60, 2e-4, 0, 0, kTrue, {1.0, 2.0}, 0},
        Case{"ii_3000_250_window", Scheme::kIi, 3000, 250, 1e-4, 0, 0, kTrue, {0, 0}, 1.5},
        Case{"bl_wrong_start",
             Scheme::kStaBoundaryLayer,
             2000,
             90,
             2e-4,
             30,
             1.0,
             {1, 2},
             {0, 0},
             0},
        Case{"bl_window",
             Scheme::kStaBoundaryLayer,
             5000,
             140,
             1e-4,
             25,
             -0.5,
             {0.1, 0.1},
             {0, 0},
             3.0},
        Case{"sign_wrong_start", Scheme::kStaSign, 3600, 120, 2e-4, 50, 1.5, {3, 6}, {0, 0}, 0}),
    [](const auto& test_info) { return std::string(test_info.param.name); });

}  // namespace
}  // namespace obsverify
