// Right-hand sides of docs/model.md §1 against values derived by hand, the reference's analytic
// derivatives against finite differences, and the I&I derivation of §1.6.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "models/loop_config.h"

namespace obsverify {
namespace {

constexpr double kJ = 0.7013, kTh1 = 5.317, kTh2 = 11.6403, kMlg = 14.11, kVt = 330;

TEST(ReferenceTest, InitialConditionsOfTheErrorDynamics) {
  // xd(0) = 0.3 (1 - 1 * sin 0) = 0.3, xd'(0) = -0.3 * 7 cos 0 = -2.1,
  // xd''(0) = -0.3 (-49 sin 0 - 0) = 0; with x(0) = 0 this is paper eq. (ic):
  // e1(0) = -0.3, e1'(0) = 2.1.
  const ReferenceSample r = Reference(ReferenceKind::kPaper).At(0.0);
  EXPECT_DOUBLE_EQ(r.xd, 0.3);
  EXPECT_DOUBLE_EQ(r.xd_dot, -2.1);
  EXPECT_DOUBLE_EQ(r.xd_ddot, 0.0);
}

TEST(ReferenceTest, DerivativesMatchCentralDifferences) {
  for (ReferenceKind kind : {ReferenceKind::kPaper, ReferenceKind::kMultisine}) {
    const Reference ref(kind);
    for (double t : {0.05, 0.3, 0.77, 1.2, 2.5, 7.0}) {
      const double d = 1e-5;
      const ReferenceSample a = ref.At(t - d), b = ref.At(t + d), r = ref.At(t);
      // Central differences are O(d^2) accurate: ~1e-10 * |f'''| here.
      EXPECT_NEAR(r.xd_dot, (b.xd - a.xd) / (2 * d), 1e-7) << "t = " << t;
      EXPECT_NEAR(r.xd_ddot, (b.xd_dot - a.xd_dot) / (2 * d), 1e-6) << "t = " << t;
    }
  }
}

TEST(ReferenceTest, MultisineClosedForm) {
  const ReferenceSample r = Reference(ReferenceKind::kMultisine).At(0.0);
  EXPECT_DOUBLE_EQ(r.xd, 0.0);
  EXPECT_DOUBLE_EQ(r.xd_dot, 3.0);  // cos 0 + cos 0 + cos 0
  EXPECT_DOUBLE_EQ(r.xd_ddot, 0.0);
}

TEST(PlantTest, AccelerationByHand) {
  // x1 = 0.2, x2 = 0.1, u = 10: tanh(33) = 1 to double precision.
  const double expected = (10 - kTh1 * 0.1 - kTh2 * std::tanh(33.0) - kMlg * std::sin(0.2)) / kJ;
  EXPECT_DOUBLE_EQ(Acceleration(PlantParams::Pendulum(), std::sin(0.2), 0.1, 10, kTh1, kTh2),
                   expected);
  EXPECT_NEAR(expected, (10 - 0.5317 - 11.6403 - 14.11 * 0.19866933079506122) / 0.7013, 1e-12);
}

TEST(ControlLawTest, CertaintyEquivalentByHand) {
  // At t = 0, x = 0, v = 0, thh = th: u = 0 + 0 + 0 + J (0 - kp(-0.3) - kv(0 + 2.1))
  //   = 0.7013 (480 - 2310) = -1283.379 for (kp, kv) = (1600, 1100): saturated to -200.
  const ReferenceSample r = Reference().At(0.0);
  const double u = CertaintyEquivalentControl(PlantParams::Pendulum(), {1600, 1100}, 0.0, 0.0,
                                              {0.0, kTh1, kTh2}, r);
  EXPECT_NEAR(u, 0.7013 * (1600 * 0.3 - 1100 * 2.1), 1e-9);
  EXPECT_EQ(Saturate(u, 200), -200);
  EXPECT_EQ(Saturate(150, 200), 150);
  EXPECT_EQ(Saturate(250, 200), 200);
}

TEST(StaObserverTest, DerivativesByHand) {
  StaObserver::Params p;
  p.L = 16;  // kps = 6, kis = 17.6
  p.prior = {1.0, 2.0};
  const StaObserver sign(PlantParams::Pendulum(), p);
  EXPECT_DOUBLE_EQ(sign.kps(), 6.0);
  EXPECT_DOUBLE_EQ(sign.kis(), 17.6);
  const std::array<double, 2> z{0.29, 0.5};  // eo = 0.29 - 0.25 = 0.04, sqrt = 0.2
  std::array<double, 2> dz{};
  sign.Derivatives(0.25, std::sin(0.25), 3.0, z, sign.Estimate(0.25, z), dz);
  EXPECT_NEAR(dz[0], 0.5 - 6 * 0.2, 1e-15);
  const double acc = (3.0 - kMlg * std::sin(0.25) - 1.0 * 0.5 - 2.0 * std::tanh(kVt * 0.5)) / kJ;
  EXPECT_NEAR(dz[1], acc - 17.6, 1e-12);

  p.switching = Switching::kBoundaryLayer;
  p.layer_width = 0.08;  // sigma = tanh(0.04 / 0.08) = tanh(0.5)
  const StaObserver bl(PlantParams::Pendulum(), p);
  bl.Derivatives(0.25, std::sin(0.25), 3.0, z, bl.Estimate(0.25, z), dz);
  EXPECT_NEAR(dz[0], 0.5 - 6 * 0.2, 1e-15);  // the root term keeps sign(eo)
  EXPECT_NEAR(dz[1], acc - 17.6 * std::tanh(0.5), 1e-12);
  EXPECT_EQ(Sign(0.0), 0.0);
  EXPECT_EQ(Sign(-0.0), 0.0);
  EXPECT_EQ(Sign(-3.0), -1.0);
}

TEST(IiObserverTest, LogCoshIsStable) {
  EXPECT_NEAR(LogCosh(0.5), std::log(std::cosh(0.5)), 1e-15);
  EXPECT_NEAR(LogCosh(-3.0), std::log(std::cosh(3.0)), 1e-14);
  EXPECT_DOUBLE_EQ(LogCosh(0.0), 0.0);
  // cosh(1000) overflows; log cosh(z) = |z| - log 2 + O(e^{-2|z|}).
  EXPECT_DOUBLE_EQ(LogCosh(1000.0), 1000.0 - std::log(2.0));
}

// The I&I observer implements docs/model.md §1.6 as derived: along the closed-loop vector field f,
// the velocity estimate and the parameter estimate evolve as
//   xt2' = -(th1 + k1)/J xt2 - phi(xh2)' tht / J - th2/J (tanh(vt xh2) - tanh(vt x2))  (iierr)
//   thh' = Gamma phi(xh2) xt2.
// xh2 and thh are functions of the state (xh2 = x2I + k1/J x1, thh = thI + beta(x1, x2I)), so
// their time derivatives are directional derivatives along f, taken here by central finite
// differences of the observer's own Estimate(): independent of the analytic dbeta terms.
TEST(IiObserverTest, RealisesTheErrorEquationAndTheGradientLaw) {
  LoopConfig c;
  c.scheme = Scheme::kIi;
  c.gamma = {0.7, 1.3};  // not the defaults, so that a swapped gain would show
  c.k1 = 2.0;
  const auto loop = MakeIiLoop(c);
  const IiObserver& obs = loop.observer();
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> pos(-1.0, 1.0), vel(-0.02, 0.02), th(-5.0, 15.0);
  for (int trial = 0; trial < 50; ++trial) {
    // Velocities near zero make the tanh(vt .) terms active.
    ClosedLoop<IiObserver>::State x{pos(rng), vel(rng), vel(rng), th(rng), th(rng)};
    const double t = 0.1 * trial;
    ClosedLoop<IiObserver>::State f{};
    const LoopOutputs out = loop.Evaluate(t, x, &f);
    auto estimate = [&](double s) {
      ClosedLoop<IiObserver>::State y = x;
      for (int i = 0; i < 5; ++i) y[i] += s * f[i];
      return obs.Estimate(y[0], std::span<const double, 3>(y.data() + 2, 3));
    };
    // Five-point stencil, O(d^4): tanh(vt .) with vt = 330 is too curved for O(d^2) at any d
    // that round-off leaves usable.
    const double d = 1e-8;
    const ObserverEstimate p1 = estimate(d), m1 = estimate(-d), p2 = estimate(2 * d),
                           m2 = estimate(-2 * d), e0 = estimate(0);
    auto diff = [&](double ObserverEstimate::*field) {
      return (8 * (p1.*field - m1.*field) - (p2.*field - m2.*field)) / (12 * d);
    };
    const double xh2_dot = diff(&ObserverEstimate::v);
    const double thh1_dot = diff(&ObserverEstimate::thh1);
    const double thh2_dot = diff(&ObserverEstimate::thh2);

    const double xh2 = e0.v, x2 = x[1], xt2 = xh2 - x2;
    const double tht1 = e0.thh1 - kTh1, tht2 = e0.thh2 - kTh2;
    const double phi1 = xh2, phi2 = std::tanh(kVt * xh2);
    const double x2_dot = f[1];
    const double xt2_dot_iierr = -(kTh1 + c.k1) / kJ * xt2 - (phi1 * tht1 + phi2 * tht2) / kJ -
                                 kTh2 / kJ * (std::tanh(kVt * xh2) - std::tanh(kVt * x2));
    const double scale = 1.0 + std::abs(xt2_dot_iierr);
    EXPECT_NEAR(xh2_dot - x2_dot, xt2_dot_iierr, 1e-5 * scale) << "trial " << trial;
    const double thh1_law = c.gamma[0] * phi1 * xt2, thh2_law = c.gamma[1] * phi2 * xt2;
    EXPECT_NEAR(thh1_dot, thh1_law, 1e-6 * (1 + std::abs(thh1_law))) << "trial " << trial;
    EXPECT_NEAR(thh2_dot, thh2_law, 1e-6 * (1 + std::abs(thh2_law))) << "trial " << trial;
    EXPECT_EQ(out.v, xh2);
  }
}

TEST(IiObserverTest, StartsAtTheConfiguredEstimate) {
  LoopConfig c;
  c.scheme = Scheme::kIi;
  c.thh_0 = {1.5, -2.5};
  c.x0 = {0.4, 0.0};
  c.xh2_0 = 0.25;
  const auto loop = MakeIiLoop(c);
  const auto& x = loop.initial_state();
  const ObserverEstimate e =
      loop.observer().Estimate(x[0], std::span<const double, 3>(x.data() + 2, 3));
  EXPECT_NEAR(e.v, 0.25, 1e-15);
  EXPECT_NEAR(e.thh1, 1.5, 1e-15);
  EXPECT_NEAR(e.thh2, -2.5, 1e-15);
}

TEST(ClosedLoopTest, PlantRowsAreThePendulum) {
  LoopConfig c;
  c.scheme = Scheme::kStaSign;
  const auto loop = MakeStaLoop(c);
  const ClosedLoop<StaObserver>::State x{0.1, -0.2, 0.1, -0.2};
  ClosedLoop<StaObserver>::State f{};
  const LoopOutputs out = loop.Evaluate(0.5, x, &f);
  EXPECT_EQ(f[0], -0.2);
  EXPECT_EQ(f[1], Acceleration(PlantParams::Pendulum(), std::sin(0.1), -0.2, out.u, kTh1, kTh2));
  // Exact prior, eo = 0, xh2 = x2: the observer rows equal the plant rows bit for bit.
  EXPECT_EQ(f[2], f[0]);
  EXPECT_EQ(f[3], f[1]);
  EXPECT_EQ(out.e1, 0.1 - Reference().At(0.5).xd);
}

TEST(LoopConfigTest, RejectsImpossibleParameters) {
  std::string error;
  LoopConfig c;
  c.L = -1;
  EXPECT_FALSE(c.IsValid(&error));
  // The message names the field, not a command-line flag (the struct is also filled from
  // study files and tests).
  EXPECT_EQ(error, "LoopConfig::L = -1: must be > 0");
  c = LoopConfig{};
  c.scheme = Scheme::kStaBoundaryLayer;  // layer_h unset
  EXPECT_FALSE(c.IsValid(&error));
  EXPECT_EQ(error, "LoopConfig::layer_h: the boundary layer needs a sampling step h > 0");
  c.layer_h = 1e-3;
  EXPECT_TRUE(c.IsValid(&error)) << error;
  c = LoopConfig{};
  c.scheme = Scheme::kIi;
  c.k1 = 0;
  EXPECT_FALSE(c.IsValid(&error));
  EXPECT_EQ(error, "LoopConfig::k1 = 0: must be > 0");
  c = LoopConfig{};
  c.gains.kp = std::nan("");
  EXPECT_FALSE(c.IsValid(&error));
  EXPECT_EQ(error, "LoopConfig::gains.kp = nan: must be finite");
  EXPECT_EQ(ParseScheme("sta-bl"), Scheme::kStaBoundaryLayer);
  EXPECT_FALSE(ParseScheme("sta"));
}

}  // namespace
}  // namespace obsverify
