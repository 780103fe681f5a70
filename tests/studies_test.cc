// Pole analysis (paper section 3, eq. isenom) and the gain table (paper Table 4) against
// closed forms.
#include <gtest/gtest.h>

#include <cmath>

#include "models/sta_observer.h"
#include "studies/gain_ratio.h"
#include "studies/pole_analysis.h"

namespace obsverify {
namespace {

TEST(PoleAnalysisTest, PublishedGains) {
  PoleAnalysisInput in;  // kp = 1600, kv = 1100
  const PoleAnalysis a = AnalysePoles(in);
  ASSERT_TRUE(a.real);
  // Vieta: p1 p2 = kp, p1 + p2 = -kv.
  EXPECT_NEAR(a.p1.real() * a.p2.real(), 1600, 1e-9);
  EXPECT_NEAR(a.p1.real() + a.p2.real(), -1100, 1e-9);
  // p = (-1100 +- sqrt(1100^2 - 6400)) / 2.
  EXPECT_NEAR(a.p1.real(), (-1100 + std::sqrt(1100.0 * 1100 - 6400)) / 2, 1e-12);
  // The paper prints -1.455 for -1.45647: within 1%, but 1.5 units of its last digit off (the
  // claim s3.p1 differs).
  EXPECT_NEAR(a.p1.real(), -1.45647, 5e-6);
  EXPECT_NEAR(a.p1.real() / -1.455, 1.0, 0.01);
  EXPECT_NEAR(a.p2.real(), -1098.5, 0.05 + 1e-9);
  EXPECT_NEAR(a.zeta, 1100 / (2 * 40.0), 1e-12);
  EXPECT_NEAR(a.spread, a.p2.real() / a.p1.real(), 1e-12);
  ASSERT_TRUE(a.ise_nom_modal.has_value());
  // The paper's modal formula and the Lyapunov closed form are the same number.
  EXPECT_NEAR(*a.ise_nom_modal, a.ise_nom, 1e-14);
  EXPECT_NEAR(a.ise_nom, 0.0306, 0.00005);
  EXPECT_NEAR(a.ise_dominant, 0.09 / (2 * -a.p1.real()), 1e-15);
  EXPECT_NEAR(a.ise_dominant, 0.031, 0.0005);
  EXPECT_NEAR(a.euler_h_max_p2, 2 / -a.p2.real(), 1e-15);
  EXPECT_NEAR(a.friction_stiffness, 11.6403 * 330 / 0.7013, 1e-9);
}

// ISE_nom against the nominal response integrated numerically (RK4 at a step far inside
// stability, e1'' = -kv e1' - kp e1), for real, repeated and complex poles.
TEST(PoleAnalysisTest, NominalIseMatchesNumericalIntegral) {
  for (auto [kp, kv] :
       {std::pair{1600.0, 1100.0}, {400.0, 40.0}, {4000.0, 10.0}, {6400.0, 160.0}}) {
    PoleAnalysisInput in;
    in.kp = kp;
    in.kv = kv;
    const PoleAnalysis a = AnalysePoles(in);
    double e = -0.3, de = 2.1, ise = 0;
    const double h = 2e-5;
    auto f = [&](double x, double dx) { return -kv * dx - kp * x; };
    for (int k = 0; k < 40 / h; ++k) {
      // RK4 on (e, de) with ISE as a quadrature state.
      const double k1x = de, k1v = f(e, de), k1q = e * e;
      const double k2x = de + 0.5 * h * k1v, k2v = f(e + 0.5 * h * k1x, k2x),
                   k2q = std::pow(e + 0.5 * h * k1x, 2);
      const double k3x = de + 0.5 * h * k2v, k3v = f(e + 0.5 * h * k2x, k3x),
                   k3q = std::pow(e + 0.5 * h * k2x, 2);
      const double k4x = de + h * k3v, k4v = f(e + h * k3x, k4x), k4q = std::pow(e + h * k3x, 2);
      e += h / 6 * (k1x + 2 * k2x + 2 * k3x + k4x);
      de += h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
      ise += h / 6 * (k1q + 2 * k2q + 2 * k3q + k4q);
    }
    EXPECT_NEAR(a.ise_nom, ise, 1e-9 * ise) << "kp=" << kp << " kv=" << kv;
  }
}

TEST(PoleAnalysisTest, HardwareSweepDamping) {
  // Paper Table 8: kp = 4000, zeta = kv / (2 sqrt 4000) = 1.58, 0.47, 0.20, 0.08.
  const double published[] = {1.58, 0.47, 0.20, 0.08};
  const double kvs[] = {200, 60, 25, 10};
  for (int i = 0; i < 4; ++i) {
    PoleAnalysisInput in;
    in.kp = 4000;
    in.kv = kvs[i];
    EXPECT_NEAR(AnalysePoles(in).zeta, published[i], 0.005 + 1e-12) << "kv=" << kvs[i];
  }
  PoleAnalysisInput crit;
  crit.kp = 400;
  crit.kv = 40;
  const PoleAnalysis c = AnalysePoles(crit);
  EXPECT_DOUBLE_EQ(c.zeta, 1.0);
  EXPECT_DOUBLE_EQ(c.omega_n, 20.0);
}

TEST(GainRatioTest, InvariantHoldsForEveryL) {
  for (double L : {0.1, 1.0, 15.0, 40.0, 1e4}) {
    EXPECT_NEAR(StaProportionalGain(L) / std::sqrt(StaIntegralGain(L)), kLevantRatio, 1e-14);
  }
  EXPECT_NEAR(kLevantRatio, 1.430, 0.0005);
  EXPECT_NEAR(StaProportionalGain(40), 9.49, 0.005);  // hardware: kps = 9.49, kis = 44.0
  EXPECT_NEAR(StaIntegralGain(40), 44.0, 1e-12);
}

TEST(GainRatioTest, PublishedTable4) {
  struct Row {
    double a1, a2, L, kps, ratio, excess;
  };
  // Paper Table 4, as printed.
  const Row rows[] = {{10, 100, 9.1, 4.5, 31.6, 22},
                      {100, 1000, 90.9, 14.3, 100.0, 70},
                      {200, 2000, 181.8, 20.2, 141.4, 99},
                      {100, 1500, 90.9, 14.3, 150.0, 105}};
  for (const Row& r : rows) {
    const GainRatioCheck g = CheckGainPair(r.a1, r.a2);
    // One unit in the last printed digit.
    EXPECT_NEAR(g.implied_L, r.L, 0.05 + 1e-9);
    EXPECT_NEAR(g.required_kp, r.kps, 0.05 + 1e-9);
    EXPECT_NEAR(g.ratio, r.ratio, 0.05 + 1e-9);
    EXPECT_NEAR(g.excess, r.excess, 0.5 + 1e-9);
  }
  std::string error;
  EXPECT_FALSE(ValidGainPair(0, 1, &error));
  EXPECT_TRUE(ValidGainPair(1, 1, &error));
}

}  // namespace
}  // namespace obsverify
