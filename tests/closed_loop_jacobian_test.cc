// The hand-derived closed-loop Jacobian (models/closed_loop_jacobian.h) against central finite
// differences of the very right-hand side the solvers integrate, in every mode; the reference's
// third derivative against differences of its second; and the held-mode evaluation against
// the free one.
#include "models/closed_loop_jacobian.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "models/loop_config.h"

namespace obsverify {
namespace {

// Central difference of f along e_j, with a step scaled to the component. Truncation error
// h^2 f''' / 6 and rounding eps |f| / h are both far below the tolerance used below.
template <class Loop>
typename Loop::State Column(const Loop& loop, const SwitchingMode& m, double t,
                            const typename Loop::State& x, int j) {
  const double h = 1e-6 * std::max(1.0, std::abs(x[j]));
  typename Loop::State xp = x, xm = x, fp, fm, col;
  xp[j] += h;
  xm[j] -= h;
  loop.EvaluateInMode(m, t, xp, &fp);
  loop.EvaluateInMode(m, t, xm, &fm);
  for (int i = 0; i < Loop::kSize; ++i) col[i] = (fp[i] - fm[i]) / (2 * h);
  return col;
}

// Checks every entry of df/dx, df/dt and du/dx, du/dt. An error in any term of the
// derivation is O(1) relative to the entry, far above this tolerance.
template <class Loop>
void ExpectJacobianMatches(const Loop& loop, const SwitchingMode& m, double t,
                           const typename Loop::State& x) {
  constexpr int N = Loop::kSize;
  Linearization<N> lin;
  Linearize(loop, m, t, x, &lin);
  auto tol = [](double a) { return 2e-6 * (1.0 + std::abs(a)); };
  for (int j = 0; j < N; ++j) {
    const auto col = Column(loop, m, t, x, j);
    for (int i = 0; i < N; ++i) {
      EXPECT_NEAR(lin.dfdx[i][j], col[i], tol(col[i])) << "df" << i << "/dx" << j << " t=" << t;
    }
    const double h = 1e-6 * std::max(1.0, std::abs(x[j]));
    auto xp = x, xm = x;
    xp[j] += h;
    xm[j] -= h;
    const double du =
        (loop.EvaluateInMode(m, t, xp, nullptr).u - loop.EvaluateInMode(m, t, xm, nullptr).u) /
        (2 * h);
    EXPECT_NEAR(lin.dudx[j], du, tol(du)) << "du/dx" << j;
  }
  const double ht = 1e-6;
  typename Loop::State fp, fm;
  loop.EvaluateInMode(m, t + ht, x, &fp);
  loop.EvaluateInMode(m, t - ht, x, &fm);
  for (int i = 0; i < N; ++i) {
    const double d = (fp[i] - fm[i]) / (2 * ht);
    EXPECT_NEAR(lin.dfdt[i], d, tol(d)) << "df" << i << "/dt";
  }
  const double dudt = (loop.EvaluateInMode(m, t + ht, x, nullptr).u -
                       loop.EvaluateInMode(m, t - ht, x, nullptr).u) /
                      (2 * ht);
  EXPECT_NEAR(lin.dudt, dudt, tol(dudt));
  const double de1dt = (loop.EvaluateInMode(m, t + ht, x, nullptr).e1 -
                        loop.EvaluateInMode(m, t - ht, x, nullptr).e1) /
                       (2 * ht);
  EXPECT_NEAR(lin.de1dt, de1dt, tol(de1dt));
  EXPECT_EQ(lin.de1dx[0], 1.0);
}

LoopConfig IiConfig() {
  LoopConfig c;
  c.scheme = Scheme::kIi;
  c.gains = {1600, 1100};
  c.thh_0 = {1.0, 3.0};
  return c;
}

LoopConfig StaConfig(Scheme scheme) {
  LoopConfig c;
  c.scheme = scheme;
  c.gains = {6400, 160};
  c.L = 40;
  c.prior = std::array<double, 2>{0.01, 0.01};
  c.layer_h = 1e-3;  // a wide layer, so that sigma' is exercised away from its saturation
  return c;
}

// Random states in the region the loop visits; vt x2 is kept moderate so that tanh(vt x2) is
// not flat (that would make the friction entries trivially zero).
TEST(ClosedLoopJacobian, IiMatchesFiniteDifferences) {
  const auto loop = MakeIiLoop(IiConfig());
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> U(-1, 1);
  for (int k = 0; k < 40; ++k) {
    const double t = 0.05 + 0.1 * k;
    ClosedLoop<IiObserver>::State x{0.3 * U(rng), 0.005 * U(rng), 0.004 * U(rng), 3.0 * U(rng),
                                    5.0 * U(rng)};
    SwitchingMode m;  // unsaturated: u = u_raw
    ExpectJacobianMatches(loop, m, t, x);
    m.saturation = k % 2 == 0 ? 1 : -1;
    ExpectJacobianMatches(loop, m, t, x);
  }
}

TEST(ClosedLoopJacobian, StaSignMatchesFiniteDifferencesInEveryMode) {
  const auto loop = MakeStaLoop(StaConfig(Scheme::kStaSign));
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> U(-1, 1);
  for (int k = 0; k < 40; ++k) {
    const double t = 0.03 + 0.07 * k;
    ClosedLoop<StaObserver>::State x{0.3 * U(rng), 0.006 * U(rng), 0, 0.006 * U(rng)};
    // |eo| >= 1e-3: the square-root term's derivative is finite and resolved by the step.
    x[2] = x[0] + (k % 2 == 0 ? 1 : -1) * (1e-3 + 0.01 * std::abs(U(rng)));
    for (int sat = -1; sat <= 1; ++sat) {
      SwitchingMode m;
      m.saturation = sat;
      m.branch = k % 3 == 0 ? 1 : -1;
      ExpectJacobianMatches(loop, m, t, x);
      m.sliding = true;
      m.branch = 0;
      ExpectJacobianMatches(loop, m, t, x);
    }
  }
}

TEST(ClosedLoopJacobian, StaBoundaryLayerMatchesFiniteDifferences) {
  const auto loop = MakeStaLoop(StaConfig(Scheme::kStaBoundaryLayer));
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> U(-1, 1);
  for (int k = 0; k < 40; ++k) {
    const double t = 0.02 + 0.09 * k;
    ClosedLoop<StaObserver>::State x{0.3 * U(rng), 0.006 * U(rng), 0, 0.006 * U(rng)};
    x[2] = x[0] + (k % 2 == 0 ? 1 : -1) * (1e-3 + 0.01 * std::abs(U(rng)));
    ExpectJacobianMatches(loop, SwitchingMode{}, t, x);
  }
}

// The mode ModeAt() reports reproduces the free right-hand side exactly.
TEST(ClosedLoopModes, HeldEvaluationEqualsFreeEvaluationInItsOwnMode) {
  const auto sta = MakeStaLoop(StaConfig(Scheme::kStaSign));
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> U(-1, 1);
  for (int k = 0; k < 200; ++k) {
    const double t = 0.01 * k;
    ClosedLoop<StaObserver>::State x{0.5 * U(rng), 3 * U(rng), 0.5 * U(rng), 3 * U(rng)};
    const SwitchingMode m = sta.ModeAt(t, x);
    ClosedLoop<StaObserver>::State f, fm;
    const LoopOutputs a = sta.Evaluate(t, x, &f);
    const LoopOutputs b = sta.EvaluateInMode(m, t, x, &fm);
    EXPECT_EQ(a.u, b.u);
    for (int i = 0; i < 4; ++i) EXPECT_EQ(f[i], fm[i]);
  }
  // Saturated states too (large errors drive u_raw far beyond +-200).
  int saturated = 0;
  for (int k = 0; k < 200; ++k) {
    ClosedLoop<StaObserver>::State x{0.5 * U(rng), 3 * U(rng), 0.5 * U(rng), 3 * U(rng)};
    const SwitchingMode m = sta.ModeAt(0.0, x);
    saturated += m.saturation != 0;
    EXPECT_EQ(sta.Evaluate(0.0, x, nullptr).u, sta.EvaluateInMode(m, 0.0, x, nullptr).u);
  }
  EXPECT_GT(saturated, 10);
}

// Witness values and mode transitions of the table in models/switching_mode.h.
TEST(ClosedLoopModes, WitnessesAndTransitions) {
  const auto sta = MakeStaLoop(StaConfig(Scheme::kStaSign));
  ClosedLoop<StaObserver>::State x{0.1, 0.2, 0.13, 0.25};
  SwitchingMode m = sta.ModeAt(0.5, x);
  EXPECT_EQ(m.branch, 1);  // eo = 0.03 > 0
  std::array<double, 4> g;
  sta.CalcWitnesses(m, 0.5, x, g);
  const LoopOutputs out = sta.EvaluateInMode(m, 0.5, x, nullptr);
  EXPECT_DOUBLE_EQ(g[kWitnessSaturationHigh], out.u_raw - 200);
  EXPECT_DOUBLE_EQ(g[kWitnessSaturationLow], out.u_raw + 200);
  EXPECT_DOUBLE_EQ(g[kWitnessSurface], 0.03);
  EXPECT_EQ(g[kWitnessSlidingLow], 1.0);
  EXPECT_EQ(sta.ModeAfterWitness(m, kWitnessSurface, -1).branch, -1);
  EXPECT_EQ(sta.ModeAfterWitness(m, kWitnessSaturationHigh, +1).saturation, 1);
  EXPECT_EQ(sta.ModeAfterWitness(m, kWitnessSaturationLow, -1).saturation, -1);
  // On eo = 0 the branch is the side eo moves to: sign(e2).
  x[2] = x[0];
  EXPECT_EQ(sta.ModeAt(0.5, x).branch, 1);  // e2 = 0.05
  x[3] = x[1];
  EXPECT_EQ(sta.ModeAt(0.5, x).branch, 0);  // on the sliding set
  // Sliding: the witnesses are 1 -+ sigma_eq and the state stays on the set.
  m.sliding = true;
  m.branch = 0;
  sta.CalcWitnesses(m, 0.5, x, g);
  const double s = sta.EquivalentSigma(0.5, x);
  EXPECT_NEAR(g[kWitnessSurface], 1 - s, 1e-15);
  EXPECT_NEAR(g[kWitnessSlidingLow], 1 + s, 1e-15);
  // (5.307 * 0.2 + 11.6303 * tanh(66)) / (0.7013 * 44), hand-evaluated.
  EXPECT_NEAR(s, (5.307 * 0.2 + 11.6303 * std::tanh(66.0)) / (0.7013 * 44.0), 1e-12);
  ClosedLoop<StaObserver>::State d;
  sta.EvaluateInMode(m, 0.5, x, &d);
  EXPECT_EQ(d[2], d[0]);
  EXPECT_EQ(d[3], d[1]);
  EXPECT_EQ(sta.ModeAfterWitness(m, kWitnessSurface, -1), (SwitchingMode{m.saturation, 1, false}));
  EXPECT_EQ(sta.ModeAfterWitness(m, kWitnessSlidingLow, -1),
            (SwitchingMode{m.saturation, -1, false}));
  EXPECT_TRUE(sta.SlidingAdmissible(0.5, x));
  x[1] = x[3] = 5.0;  // |sigma_eq| = (26.5 + 11.6) / 30.9 > 1: the injection cannot hold it
  EXPECT_FALSE(sta.SlidingAdmissible(0.5, x));
}

TEST(Reference, JerkMatchesDifferencesOfTheSecondDerivative) {
  for (ReferenceKind kind : {ReferenceKind::kPaper, ReferenceKind::kMultisine}) {
    const Reference r(kind);
    for (double t = 0.0; t < 3.0; t += 0.137) {
      const double h = 1e-5;
      const double fd = (r.At(t + h).xd_ddot - r.At(t - h).xd_ddot) / (2 * h);
      EXPECT_NEAR(r.Jerk(t), fd, 1e-6 * (1 + std::abs(fd))) << "t=" << t;
    }
  }
  EXPECT_NEAR(Reference().Jerk(0.0), 102.9, 1e-12);  // -0.3 * -343
}

}  // namespace
}  // namespace obsverify
