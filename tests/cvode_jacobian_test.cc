// CVODE's Newton iteration with the loop's analytic Jacobian (models/closed_loop_jacobian.h,
// handed to the dense linear solver as a CVLsJacFn) against CVODE's own difference quotients
// (SimulationOptions::jacobian = kDifferenceQuotient): the same solution to the tolerance, on
// the I&I loop and the sign STA off its invariant (Panel B: roots and a sliding interval, where
// the Jacobian is the held mode's, Filippov rows while sliding).
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "models/loop_config.h"
#include "solvers/loop/simulate.h"

namespace obsverify {
namespace {

struct Case {
  std::string name;
  LoopConfig config;
  double dt;  // sets the boundary layer's width only
};

std::vector<Case> Cases() {
  std::vector<Case> cases;
  LoopConfig ii;
  ii.scheme = Scheme::kIi;
  cases.push_back({"ii", ii, std::nan("")});
  LoopConfig b;  // Panel B of Table 6
  b.scheme = Scheme::kStaSign;
  b.gains = {6400, 160};
  b.L = 40;
  b.xh2_0 = 2;
  b.prior = std::array<double, 2>{0.01, 0.01};
  cases.push_back({"panelB-sta-sign", b, std::nan("")});
  return cases;
}

SimulationResult RunCase(const Case& k, const char* solver, double rtol, JacobianSource jac) {
  SimulationOptions o;
  o.solver = solver;
  o.T = 10;  // the transient, the saturation at the start and (Panel B) the sliding interval
  o.dt = k.dt;
  o.rtol = rtol;
  o.atol = rtol * 1e-2;
  o.jacobian = jac;
  return Simulate(k.config, o);
}

double RelativeError(double x, double ref) { return std::abs(x - ref) / std::abs(ref); }

// Both Newton iterations converge to the same solution: at rtol 1e-9 each run's ISE and ISC are
// as close to a run at rtol 1e-12 as the other's (within a factor 10 and 1e-8 absolute), and
// within 1e-5 of it. (Not the boundary-layer STA: its run at rtol 1e-12 reaches the step limit
// at t = 0.45 s.)
TEST(CvodeJacobian, AnalyticAgreesWithDifferenceQuotients) {
  for (const Case& k : Cases()) {
    const SimulationResult ref = RunCase(k, "cvode-bdf", 1e-12, JacobianSource::kAnalytic);
    ASSERT_TRUE(ref.ok()) << k.name << ": " << ref.message;
    for (const char* solver : {"cvode-bdf", "cvode-adams"}) {
      const SimulationResult an = RunCase(k, solver, 1e-9, JacobianSource::kAnalytic);
      const SimulationResult dq = RunCase(k, solver, 1e-9, JacobianSource::kDifferenceQuotient);
      const std::string what = std::string(solver) + " " + k.name;
      ASSERT_TRUE(an.ok()) << what << ": " << an.message;
      ASSERT_TRUE(dq.ok()) << what << ": " << dq.message;
      for (auto metric : {&Metrics::ise, &Metrics::isc}) {
        const double ea = RelativeError(an.metrics.*metric, ref.metrics.*metric);
        const double ed = RelativeError(dq.metrics.*metric, ref.metrics.*metric);
        EXPECT_LT(ea, 1e-5) << what;
        EXPECT_LT(ed, 1e-5) << what;
        EXPECT_LT(ea, 10 * ed + 1e-8) << what;
        EXPECT_LT(ed, 10 * ea + 1e-8) << what;
      }
      EXPECT_EQ(an.stats.sliding_intervals, dq.stats.sliding_intervals) << what;
      // The option takes effect: another Newton matrix gives other iterates, so the runs differ
      // in their last bits (equal bits would mean both used the same Jacobian source).
      EXPECT_TRUE(an.metrics.ise != dq.metrics.ise || an.metrics.isc != dq.metrics.isc ||
                  an.stats.rhs_evals != dq.stats.rhs_evals)
          << what << ": analytic and difference-quotient runs are identical";
      EXPECT_GT(an.stats.jac_evals, 0) << what;
      EXPECT_GT(dq.stats.jac_evals, 0) << what;
    }
  }
}

TEST(CvodeJacobian, OptionParsesAndNamesBothSources) {
  EXPECT_EQ(ParseJacobianSource("analytic"), JacobianSource::kAnalytic);
  EXPECT_EQ(ParseJacobianSource("dq"), JacobianSource::kDifferenceQuotient);
  EXPECT_FALSE(ParseJacobianSource("numeric").has_value());
  EXPECT_EQ(JacobianSourceName(JacobianSource::kDifferenceQuotient), "dq");
  SimulationOptions o;
  EXPECT_EQ(o.jacobian, JacobianSource::kAnalytic);  // the default where the model has one
}

}  // namespace
}  // namespace obsverify
