// The implicit STA of docs/model.md §1.5 and the sup/variation metrics of §2:
//  - the closed form (M18) solves eo+ + h kps sqrt|eo+| sign(eo+) + h^2 kis s = w with
//    s in Sign(eo+), to round-off, at random w; s lies in [-1, 1]; z = 0 exactly in the band;
//  - the loop's observer step satisfies the implicit equations (M16) at random states;
//  - continuous-time solvers run it as the sign STA, bit for bit, and say so;
//  - eo_sup, e2_sup and u_tv on a fixed grid equal the sup and the variation of the recorded
//    samples of the window.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "models/loop_config.h"
#include "models/sta_implicit_observer.h"
#include "solvers/loop/simulate.h"
#include "solvers/realisations/arithmetic.h"
#include "tests/solver_test_configs.h"

namespace obsverify {
namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();

// Residual of the scalar equation (M17)-(M18) reduces to and a bound for its round-off: the
// solution is formed with a handful of roundings (a square root, a division, a product), each
// relative eps of the largest term, so 16 eps of the sum of the terms' magnitudes bounds it
// with room for the worst case of each.
struct Residual {
  double value, scale;
};
Residual ScalarResidual(double w, double h, double kps, double kis, const ImplicitStaSolution& s) {
  const double sq = h * kps * std::sqrt(std::abs(s.z)) * Sign(s.z);
  const double inj = h * h * kis * s.s;
  return {s.z + sq + inj - w, std::abs(s.z) + std::abs(sq) + std::abs(inj) + std::abs(w)};
}

TEST(ImplicitStaClosedForm, SolvesTheImplicitEquationAtRandomPoints) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> U(-1, 1);
  std::uniform_real_distribution<double> log_h(-5, -2), log_l(0, 3), log_w(-14, 0);
  int inside = 0, outside = 0;
  for (int i = 0; i < 20000; ++i) {
    const double h = std::pow(10.0, log_h(rng));
    const double L = std::pow(10.0, log_l(rng));
    const double kps = StaProportionalGain(L), kis = StaIntegralGain(L);
    const double w = (U(rng) < 0 ? -1 : 1) * std::pow(10.0, log_w(rng));
    const ImplicitStaSolution s = SolveImplicitSta(w, h, kps, kis);
    const Residual r = ScalarResidual(w, h, kps, kis, s);
    EXPECT_LE(std::abs(r.value), 16 * kEps * r.scale) << "w " << w << " h " << h << " L " << L;
    EXPECT_LE(std::abs(s.s), 1.0);
    if (std::abs(w) <= h * h * kis) {
      ++inside;
      EXPECT_EQ(s.z, 0.0);  // exactly: the step lands on eo = 0
      EXPECT_EQ(s.s, w / (h * h * kis));
    } else {
      ++outside;
      // s in Sign(z): off the surface the injection is the sign of the new error, and the
      // new error keeps the sign of w (z sign(w) = r^2 >= 0).
      EXPECT_EQ(s.s, Sign(w));
      EXPECT_GE(s.z * Sign(w), 0.0);
    }
  }
  // Both branches sampled many times (the w range spans the band at every h and L).
  EXPECT_GT(inside, 1000);
  EXPECT_GT(outside, 1000);
}

TEST(ImplicitStaClosedForm, BandEdgesAndZero) {
  const double h = 1e-3, kps = StaProportionalGain(40), kis = StaIntegralGain(40);
  const double band = h * h * kis;
  // On the edge |w| = h^2 kis the injection saturates and the error is still exactly 0.
  for (double sgn : {1.0, -1.0}) {
    const ImplicitStaSolution s = SolveImplicitSta(sgn * band, h, kps, kis);
    EXPECT_EQ(s.z, 0.0);
    EXPECT_EQ(s.s, sgn);
  }
  const ImplicitStaSolution zero = SolveImplicitSta(0.0, h, kps, kis);
  EXPECT_EQ(zero.z, 0.0);
  EXPECT_EQ(zero.s, 0.0);
  // Just outside: d = |w| - band small against (h kps)^2, where r ~ d / (h kps); the stable
  // form keeps its relative accuracy (the textbook form would lose it to cancellation).
  const double d = 1e-6 * band;
  const ImplicitStaSolution just = SolveImplicitSta(band + d, h, kps, kis);
  const double r = d / (h * kps);  // first order in d; the next term is O(d^2 / (h kps)^3)
  EXPECT_NEAR(std::sqrt(just.z), r, 1e-5 * r);
}

// The loop's step against (M16) at random states: recover s from the velocity update and
// check the position update and s in Sign(eo+).
TEST(ImplicitStaStep, SatisfiesTheImplicitEquationsAtRandomStates) {
  LoopConfig c = testing::PanelBSign();
  c.scheme = Scheme::kStaImplicit;
  const StaImplicitLoop loop = MakeStaImplicitLoop(c);
  const double kps = loop.observer().kps(), kis = loop.observer().kis();
  const auto prior = c.EffectivePrior();
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> U(-1, 1);
  int on_surface = 0;
  for (int i = 0; i < 5000; ++i) {
    const double h = i % 2 == 0 ? 1e-3 : 5e-4;
    // Errors from far outside the band down to inside it.
    const double scale = std::pow(10.0, -8 + 7 * (0.5 + 0.5 * U(rng)));
    const StaImplicitLoop::State x{0.5 * U(rng), 3 * U(rng), 0, 0};
    StaImplicitLoop::State xs = x;
    xs[2] = x[0] + scale * U(rng);
    xs[3] = x[1] + 100 * scale * U(rng);
    const double u = 200 * U(rng);
    const double x1_next = xs[0] + h * xs[1];
    double z[2];
    loop.ObserverStep(h, xs, u, x1_next, z);
    const double f = Acceleration(c.plant, std::sin(xs[0]), xs[3], u, prior[0], prior[1]);
    const double eo_next = z[0] - x1_next;
    const double s = (xs[3] + h * f - z[1]) / (h * kis);
    // s is recovered through a difference of O(|xh2|) terms: its error is ~eps |xh2| / (h kis).
    const double s_tol = 8 * kEps * (std::abs(xs[3]) + h * std::abs(f)) / (h * kis);
    EXPECT_LE(std::abs(s), 1.0 + s_tol);
    if (eo_next == 0.0) {
      ++on_surface;
      EXPECT_EQ(z[0], x1_next);  // exactly on the measurement
    } else {
      EXPECT_NEAR(s, Sign(eo_next), s_tol);
    }
    // xh1+ = xh1 + h xh2+ - h kps sqrt|eo+| s. Round-off: 16 eps of the largest terms, plus
    // two amplified ones. The stored eo+ = (x1+ + z) - x1+ differs from the solved z by the
    // rounding of xh1+, at most eps |x1+|, and |sqrt a - sqrt b| <= sqrt|a - b| turns that into
    // h kps sqrt(eps |x1+|) in the square-root term; the recovered s carries s_tol.
    const double rhs = xs[2] + h * z[1] - h * kps * std::sqrt(std::abs(eo_next)) * s;
    const double tol =
        16 * kEps * (std::abs(xs[2]) + std::abs(x1_next) + h * std::abs(z[1])) +
        h * kps * (s_tol * std::sqrt(std::abs(eo_next)) + std::sqrt(kEps * std::abs(x1_next)));
    EXPECT_LE(std::abs(z[0] - rhs), tol);
  }
  EXPECT_GT(on_surface, 100);
}

// The observer's step in another operation order (models/observer_order.h) is the same step
// up to rounding: the order reaches the implicit update's model acceleration.
TEST(ImplicitStaStep, OtherOrdersAreTheSameStepUpToRounding) {
  LoopConfig c = testing::PanelBSign();
  c.scheme = Scheme::kStaImplicit;
  const StaImplicitLoop plain = MakeStaImplicitLoop(c);
  const StaObserverT<ObserverOrderB> obs_b(plain.plant(), plain.observer().params());
  const StaObserverT<ObserverOrderC> obs_c(plain.plant(), plain.observer().params());
  const StaImplicitLoopT<ObserverOrderB> b(plain.plant(), plain.gains(), plain.reference(), obs_b,
                                           plain.initial_state());
  const StaImplicitLoopT<ObserverOrderC> cc(plain.plant(), plain.gains(), plain.reference(), obs_c,
                                            plain.initial_state());
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> U(-1, 1);
  int moved = 0;
  for (int i = 0; i < 2000; ++i) {
    const double h = 1e-3;
    const StaImplicitLoop::State x{0.5 * U(rng), 3 * U(rng), 0.5 * U(rng), 3 * U(rng)};
    const double u = 200 * U(rng);
    const double x1_next = x[0] + h * x[1];
    double zp[2], zb[2], zc[2];
    plain.ObserverStep(h, x, u, x1_next, zp);
    b.ObserverStep(h, x, u, x1_next, zb);
    cc.ObserverStep(h, x, u, x1_next, zc);
    for (int j = 0; j < 2; ++j) {
      const double tol = 1e-12 * (1 + std::abs(zp[j]));
      EXPECT_NEAR(zb[j], zp[j], tol);
      EXPECT_NEAR(zc[j], zp[j], tol);
      moved += (zb[j] != zp[j]) + (zc[j] != zp[j]);
    }
  }
  EXPECT_GT(moved, 100);
}

// Regression (round-off ensembles): order-b, order-c and fused of sta-implicit ran
// the explicit sign STA (its base loop, sliced, under the plain Euler integrator), so they gave
// sta-sign's figures bit for bit. Each realisation of sta-implicit is its implicit scheme in
// that arithmetic: not sta-sign's run in the same arithmetic, and the plain implicit run up to
// rounding, yet not the same bits.
TEST(ImplicitStaRealisations, RunTheImplicitSchemeInTheirArithmetic) {
  LoopConfig sign = testing::PanelBSign();
  LoopConfig implicit = sign;
  implicit.scheme = Scheme::kStaImplicit;
  std::vector<Arithmetic> variants{Arithmetic::kObserverOrderB, Arithmetic::kObserverOrderC};
  if (CpuHasFma()) variants.push_back(Arithmetic::kFused);
  SimulationOptions o;
  o.solver = "euler";
  o.dt = 1e-3;
  // The whole run (T = 60 s): another scheme than the sign STA.
  for (Arithmetic a : variants) {
    o.arithmetic = a;
    const std::string name(ArithmeticName(a));
    const SimulationResult ri = Simulate(implicit, o);
    const SimulationResult rs = Simulate(sign, o);
    ASSERT_TRUE(ri.ok()) << name << ": " << ri.message;
    ASSERT_TRUE(rs.ok()) << name << ": " << rs.message;
    EXPECT_NE(ri.metrics.ise, rs.metrics.ise) << name;
    EXPECT_NE(ri.metrics.isc, rs.metrics.isc) << name;
  }
  // The same scheme as plain up to rounding. Over the first second: later the all-Euler
  // implicit loop of Panel B amplifies round-off to ~1e-5 relative in ISE (a kick of 1e-14 to
  // eo(0) alone moves it by 2.5e-6), which is the ensemble's business, not this comparison's.
  o.T = 1;
  o.arithmetic = Arithmetic::kPlain;
  std::vector<std::array<double, 4>> plain_x;
  Recording rec_plain;
  rec_plain.sink = [&](const TrajectorySample& s) {
    plain_x.push_back({s.x[0], s.x[1], s.x[2], s.x[3]});
  };
  const SimulationResult plain = Simulate(implicit, o, &rec_plain);
  ASSERT_TRUE(plain.ok()) << plain.message;
  ASSERT_EQ(plain_x.size(), 1001u);
  for (Arithmetic a : variants) {
    o.arithmetic = a;
    const std::string name(ArithmeticName(a));
    std::size_t k = 0;
    long differ = 0;
    Recording rec;
    rec.sink = [&](const TrajectorySample& s) {
      ASSERT_LT(k, plain_x.size());
      for (int j = 0; j < 4; ++j) differ += s.x[j] != plain_x[k][j];
      ++k;
    };
    const SimulationResult r = Simulate(implicit, o, &rec);
    ASSERT_TRUE(r.ok()) << name << ": " << r.message;
    EXPECT_EQ(k, plain_x.size()) << name;
    EXPECT_NEAR(r.metrics.ise, plain.metrics.ise, 1e-9 * plain.metrics.ise) << name;
    EXPECT_NEAR(r.metrics.isc, plain.metrics.isc, 1e-9 * plain.metrics.isc) << name;
    EXPECT_GT(differ, 0) << name << ": the same bits as plain at every sample";
    EXPECT_EQ(r.stats.steps, plain.stats.steps) << name;
  }
}

// Every solver but euler and sampled integrates the continuous-time system, the sign STA.
TEST(ImplicitStaSolvers, ContinuousTimeSolversRunTheSignSta) {
  for (const char* solver : {"rk4", "cvode-bdf"}) {
    LoopConfig c = testing::PanelBSign();
    SimulationOptions o;
    o.solver = solver;
    o.dt = 1e-3;
    o.T = 0.5;
    const SimulationResult sign = Simulate(c, o);
    c.scheme = Scheme::kStaImplicit;
    const SimulationResult implicit = Simulate(c, o);
    ASSERT_TRUE(sign.ok()) << sign.message;
    ASSERT_TRUE(implicit.ok()) << implicit.message;
    EXPECT_EQ(implicit.metrics.ise, sign.metrics.ise) << solver;
    EXPECT_EQ(implicit.metrics.isc, sign.metrics.isc) << solver;
    EXPECT_EQ(implicit.path.eo_sup, sign.path.eo_sup) << solver;
    EXPECT_TRUE(sign.note.empty());
    EXPECT_NE(implicit.note.find("sign STA"), std::string::npos) << implicit.note;
  }
}

// sup and TV (docs/model.md §2, (M31b)) on the Euler grid: the points k0..N of the window.
TEST(PathMetrics, FixedGridSupAndVariationOfTheWindow) {
  for (Scheme scheme : {Scheme::kStaSign, Scheme::kStaImplicit, Scheme::kIi}) {
    LoopConfig c = testing::PanelBSign();
    c.scheme = scheme;
    SimulationOptions o;
    o.dt = 1e-3;
    o.T = 1.0;
    o.t_from = 0.25;
    std::vector<TrajectorySample> all;
    std::vector<std::vector<double>> states;
    double eo = 0, e2 = 0, tv = 0, u_prev = 0;
    long n = 0;
    Recording rec;
    rec.sink = [&](const TrajectorySample& s) {
      if (s.t < o.t_from - 1e-12) return;
      if (scheme != Scheme::kIi) eo = std::max(eo, std::abs(s.x[2] - s.x[0]));
      e2 = std::max(e2, std::abs(s.out.v - s.x[1]));
      if (n++ > 0) tv += std::abs(s.out.u - u_prev);
      u_prev = s.out.u;
    };
    const SimulationResult r = Simulate(c, o, &rec);
    ASSERT_TRUE(r.ok()) << r.message;
    EXPECT_EQ(n, 751);  // k = 250..1000
    if (scheme == Scheme::kIi) {
      EXPECT_TRUE(std::isnan(r.path.eo_sup));
    } else {
      EXPECT_EQ(r.path.eo_sup, eo);
    }
    EXPECT_EQ(r.path.e2_sup, e2);
    EXPECT_EQ(r.path.u_tv, tv / (o.T - o.t_from));
  }
}

// sup_from moves the window of the sups only: the integrals and the variation stay those of
// [t_from, T], and the sups equal the maxima over the grid points k h >= sup_from.
TEST(PathMetrics, SupWindowOfItsOwn) {
  const LoopConfig c = testing::PanelBSign();
  SimulationOptions o;
  o.dt = 1e-3;
  o.T = 1.0;
  const SimulationResult whole = Simulate(c, o);
  double eo = 0, e2 = 0;
  Recording rec;
  rec.sink = [&](const TrajectorySample& s) {
    if (s.t < 0.5 - 1e-12) return;
    eo = std::max(eo, std::abs(s.x[2] - s.x[0]));
    e2 = std::max(e2, std::abs(s.out.v - s.x[1]));
  };
  o.sup_from = 0.5;
  const SimulationResult late = Simulate(c, o, &rec);
  ASSERT_TRUE(whole.ok() && late.ok());
  EXPECT_EQ(late.metrics.ise, whole.metrics.ise);
  EXPECT_EQ(late.metrics.isc, whole.metrics.isc);
  EXPECT_EQ(late.path.u_tv, whole.path.u_tv);
  EXPECT_EQ(late.path.eo_sup, eo);
  EXPECT_EQ(late.path.e2_sup, e2);
  EXPECT_LT(late.path.e2_sup, whole.path.e2_sup);  // the xh2(0) = 2 transient is left out
  o.sup_from = 1.0;                                // not < T
  std::string error;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_EQ(error, "SimulationOptions::sup_from = 1: must be >= 0 and < SimulationOptions::T = 1");
}

}  // namespace
}  // namespace obsverify
