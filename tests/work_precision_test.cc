// Work-precision study: on the smooth I&I loop, Euler's error against the reference falls
// with h (first order: halving h roughly halves it) and the cost in RHS evaluations doubles.
#include "studies/work_precision.h"

#include <gtest/gtest.h>

namespace obsverify {
namespace {

TEST(WorkPrecisionTest, EulerErrorFallsWithStep) {
  WorkPrecisionOptions o;
  o.config.scheme = Scheme::kIi;
  o.T = 2;
  o.solvers = {"euler"};
  o.dts = {4e-4, 2e-4, 1e-4};
  o.repeats = 1;
  // An unavailable reference solver falls back to Euler at a fine step: this keeps the test
  // independent of which solvers are built, and exercises the documented fallback.
  o.reference_solver = "none";
  o.fallback_reference_dt = 1e-6;
  std::string error;
  ASSERT_TRUE(o.IsValid(&error)) << error;
  const WorkPrecisionResult r = RunWorkPrecision(o);
  ASSERT_EQ(r.points.size(), 3u);
  for (std::size_t i = 1; i < r.points.size(); ++i) {
    const auto &coarse = r.points[i - 1], &fine = r.points[i];
    EXPECT_EQ(fine.stats.rhs_evals, 2 * coarse.stats.rhs_evals);
    const double ratio = coarse.ise_error / fine.ise_error;
    EXPECT_GT(ratio, 1.6) << "h = " << fine.dt;  // first order: ~2
    EXPECT_LT(ratio, 2.6) << "h = " << fine.dt;
  }
  WorkPrecisionOptions bad = o;
  bad.solvers = {"magic"};
  EXPECT_FALSE(bad.IsValid(&error));
}

// A point is timed again only while its runs so far took less than the budget: with a budget of
// 0 every point is run once, with an unbounded one `repeats` times; the figures do not depend on
// how often a point was timed.
TEST(WorkPrecisionTest, RepeatBudgetBoundsTheTimingRuns) {
  WorkPrecisionOptions o;
  o.config.scheme = Scheme::kIi;
  o.T = 1;
  o.solvers = {"euler"};
  o.dts = {1e-3, 5e-4};
  o.repeats = 3;
  o.reference_solver = "none";
  o.fallback_reference_dt = 1e-5;
  o.repeat_budget_seconds = 0;
  const WorkPrecisionResult once = RunWorkPrecision(o);
  o.repeat_budget_seconds = 1e9;
  const WorkPrecisionResult thrice = RunWorkPrecision(o);
  ASSERT_EQ(once.points.size(), 2u);
  ASSERT_EQ(thrice.points.size(), 2u);
  for (std::size_t i = 0; i < once.points.size(); ++i) {
    EXPECT_EQ(once.points[i].timed_runs, 1);
    EXPECT_EQ(thrice.points[i].timed_runs, 3);
    EXPECT_EQ(once.points[i].metrics.ise, thrice.points[i].metrics.ise);
  }
  std::string error;
  o.repeat_budget_seconds = -1;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("repeat_budget_seconds"), std::string::npos) << error;
}

}  // namespace
}  // namespace obsverify
