// CVODE's Newton iteration with the loop's analytic Jacobian (models/closed_loop_jacobian.h,
// handed to the dense linear solver as a CVLsJacFn) against CVODE's own difference quotients
// (SimulationOptions::jacobian = kDifferenceQuotient): the same solution to the tolerance, on
// the I&I loop, the boundary-layer STA and the sign STA off its invariant (Panel B: roots and
// a sliding interval, where the Jacobian is the held mode's, Filippov rows while sliding). The
// difference quotients cost kSize right-hand sides per Jacobian, so the analytic run needs
// fewer: that it does shows the callback is the one in use.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "models/loop_config.h"
#include "solvers/simulate.h"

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
  LoopConfig bl;
  bl.scheme = Scheme::kStaBoundaryLayer;
  cases.push_back({"sta-bl", bl, 1e-3});
  LoopConfig b;  // Panel B of Table 6
  b.scheme = Scheme::kStaSign;
  b.gains = {6400, 160};
  b.L = 40;
  b.xh2_0 = 2;
  b.prior = std::array<double, 2>{0.01, 0.01};
  cases.push_back({"panelB-sta-sign", b, std::nan("")});
  return cases;
}

TEST(CvodeJacobian, AnalyticAgreesWithDifferenceQuotients) {
  for (const char* solver : {"cvode-bdf", "cvode-adams"}) {
    for (const Case& k : Cases()) {
      SimulationOptions o;
      o.solver = solver;
      o.T = 20;
      o.dt = k.dt;
      o.rtol = 1e-9;
      o.atol = 1e-11;
      o.jacobian = JacobianSource::kAnalytic;
      const SimulationResult an = Simulate(k.config, o);
      o.jacobian = JacobianSource::kDifferenceQuotient;
      const SimulationResult dq = Simulate(k.config, o);
      const std::string what = std::string(solver) + " " + k.name;
      ASSERT_TRUE(an.ok()) << what << ": " << an.message;
      ASSERT_TRUE(dq.ok()) << what << ": " << dq.message;
      // Both are within the tolerance of the exact solution; the metrics are integrals of
      // squares, 1e-6 relative is ~1000 rtol.
      EXPECT_NEAR(an.metrics.ise, dq.metrics.ise, 1e-6 * dq.metrics.ise) << what;
      EXPECT_NEAR(an.metrics.isc, dq.metrics.isc, 1e-6 * dq.metrics.isc) << what;
      EXPECT_NEAR(an.metrics.itae, dq.metrics.itae, 1e-6 * dq.metrics.itae) << what;
      EXPECT_EQ(an.stats.sliding_intervals, dq.stats.sliding_intervals) << what;
      EXPECT_GT(an.stats.jac_evals, 0) << what;
      EXPECT_GT(dq.stats.jac_evals, 0) << what;
      EXPECT_LT(an.stats.rhs_evals, dq.stats.rhs_evals) << what;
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
