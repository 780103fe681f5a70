// The sampled-data mode and its primitive, SystemAdvancer:
//  - SystemAdvancer integrates a system under a piecewise-constant input exactly as the
//    closed form says, with every plant solver, restarting at each input jump;
//  - `sampled` on the real I&I loop agrees with an independent computation: the controller
//    stepped by Euler at the samples, the plant (written out here from docs/model.md §1.1, not
//    taken from models/) integrated by classical RK4 on 512 sub-steps per period under the held
//    input, the metrics by Simpson's rule on the sub-steps. (RK4 needs them: the friction
//    tanh(330 x2) turns over in ~2e-5 s whenever x2 crosses 0; measured, the ISE of this
//    computation changes by 2e-7 from 64 to 128 sub-steps and by 6e-10 from 256 to 512.)
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "models/held_input_plant.h"
#include "models/loop_config.h"
#include "solvers/integrators/system_advancer.h"
#include "solvers/loop/simulate.h"

namespace obsverify {
namespace {

// x' = -x + u with u held: over a period h, x_{k+1} = u_k + (x_k - u_k) e^{-h}.
struct FirstOrderLag {
  using State = std::array<double, 1>;
  double u = 0;
  void operator()(const State& x, State& d, double) const { d[0] = -x[0] + u; }
};

class Advancer : public ::testing::TestWithParam<std::string> {};

TEST_P(Advancer, HeldInputMatchesTheClosedForm) {
  FirstOrderLag lag;
  SystemAdvancer<FirstOrderLag> advancer(lag, {.solver = GetParam(), .rtol = 1e-10, .atol = 1e-12});
  ASSERT_TRUE(advancer.ok()) << advancer.error();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(-5, 5);
  FirstOrderLag::State x{0.3};
  double exact = 0.3;
  const double h = 0.05;
  for (int k = 0; k < 100; ++k) {
    lag.u = U(rng);  // jumps at every period: the advancer restarts at t_k
    ASSERT_TRUE(advancer.Advance(x, k * h, (k + 1) * h)) << advancer.error();
    exact = lag.u + (exact - lag.u) * std::exp(-h);
    // The suite-wide tolerance-proportional bound: 1000 rtol (measured: ~1e-9 after 100
    // restarts for CVODE-BDF, ~1e-12 for dopri5).
    EXPECT_NEAR(x[0], exact, 1e3 * 1e-10 * std::max(1.0, std::abs(exact))) << "k = " << k;
  }
  const SolverStatistics s = advancer.statistics();
  EXPECT_GE(s.steps, 100);
  EXPECT_GT(s.rhs_evals, s.steps);
}

INSTANTIATE_TEST_SUITE_P(PlantSolvers, Advancer,
                         ::testing::Values("cvode-bdf", "cvode-adams", "dopri5", "cash-karp54"),
                         [](const auto& p) {
                           std::string n = p.param;
                           std::replace(n.begin(), n.end(), '-', '_');
                           return n;
                         });

TEST(AdvancerErrors, BadSolverAndIntervalAreReported) {
  FirstOrderLag lag;
  SystemAdvancer<FirstOrderLag> bad(lag, {.solver = "magic"});
  EXPECT_FALSE(bad.ok());
  FirstOrderLag::State x{0};
  EXPECT_FALSE(bad.Advance(x, 0, 1));
  EXPECT_NE(bad.error().find("magic"), std::string::npos);
  SystemAdvancer<FirstOrderLag> good(lag, {});
  EXPECT_FALSE(good.Advance(x, 1, 1));  // empty interval
  EXPECT_NE(good.error().find("t1 > t0"), std::string::npos);
}

// The rig plant driven by a held duty, as rig replay uses it: the CVODE and dopri5 plant
// solvers agree, and the one-shot AdvanceSystem() gives the same as the advancer.
TEST(AdvancerRig, RigPlantUnderHeldDuty) {
  HeldInputPlant a(PlantParams::Rig(), Reference(ReferenceKind::kMultisine), {0, 0});
  HeldInputPlant b = a;
  SystemAdvancer<HeldInputPlant> bdf(a, {.solver = "cvode-bdf", .rtol = 1e-11, .atol = 1e-13});
  SystemAdvancer<HeldInputPlant> rk(b, {.solver = "dopri5", .rtol = 1e-11, .atol = 1e-13});
  HeldInputPlant::State xa{0, 0}, xb{0, 0};
  const double period = 2e-3;
  for (int k = 0; k < 500; ++k) {
    const double duty = 0.6 * std::sin(0.02 * k) + 0.3 * ((k / 50) % 2 == 0 ? 1 : -1);
    a.set_input(duty);
    b.set_input(duty);
    ASSERT_TRUE(bdf.Advance(xa, k * period, (k + 1) * period)) << bdf.error();
    ASSERT_TRUE(rk.Advance(xb, k * period, (k + 1) * period)) << rk.error();
  }
  EXPECT_NEAR(xa[0], xb[0], 1e-8 * std::abs(xb[0]));
  EXPECT_NEAR(xa[1], xb[1], 1e-8 * std::max(1.0, std::abs(xb[1])));
  HeldInputPlant c(PlantParams::Rig(), Reference(ReferenceKind::kMultisine), {0, 0});
  c.set_input(0.5);
  HeldInputPlant::State x1{0, 0}, x2{0, 0};
  SystemAdvancer<HeldInputPlant> one(c, {.solver = "dopri5", .rtol = 1e-11, .atol = 1e-13});
  ASSERT_TRUE(one.Advance(x1, 0, 0.5));
  SolverStatistics stats;
  std::string error;
  ASSERT_TRUE(AdvanceSystem(c, {.solver = "dopri5", .rtol = 1e-11, .atol = 1e-13}, x2, 0, 0.5,
                            &stats, &error))
      << error;
  EXPECT_EQ(x1, x2);
  EXPECT_GT(stats.steps, 0);
}

// ----- sampled vs an independent sampled-data computation -----

struct Independent {
  double ise = 0, itae = 0, isc = 0;
  std::array<double, 5> x{};
};

// Plant of docs/model.md §1.1, written out: x1' = x2, x2' = (u - th1 x2 - th2 tanh(vt x2) - mlg sin
// x1)/J.
std::array<double, 2> Plant(const std::array<double, 2>& x, double u) {
  const double J = 0.7013, th1 = 5.317, th2 = 11.6403, mlg = 14.11, vt = 330;
  return {x[1], (u - th1 * x[1] - th2 * std::tanh(vt * x[1]) - mlg * std::sin(x[0])) / J};
}

double Xd(double t) { return 0.3 * (1 - std::exp(-2 * t * t * t) * std::sin(7 * t)); }

Independent RunIndependent(const ClosedLoop<IiObserver>& loop, double h, double T, int sub) {
  Independent r;
  auto x = loop.initial_state();
  const long n = std::lround(T / h);
  for (long k = 0; k < n; ++k) {
    const double tk = k * h;
    ClosedLoop<IiObserver>::State d;
    const double u = loop.Evaluate(tk, x, &d).u;  // the controller at t_k (observer rows only)
    for (int i = 2; i < 5; ++i) x[i] += h * d[i];
    std::array<double, 2> p{x[0], x[1]};
    const double dt = h / sub;
    // Simpson on the sub-step grid: weights 1, 4, 2, 4, ..., 4, 1 times dt / 3.
    auto add = [&](double t, const std::array<double, 2>& q, double w) {
      const double e = q[0] - Xd(t);
      r.ise += w * e * e;
      r.itae += w * t * std::abs(e);
    };
    add(tk, p, dt / 3);
    for (int j = 0; j < sub; ++j) {
      const auto k1 = Plant(p, u);
      const auto k2 = Plant({p[0] + dt / 2 * k1[0], p[1] + dt / 2 * k1[1]}, u);
      const auto k3 = Plant({p[0] + dt / 2 * k2[0], p[1] + dt / 2 * k2[1]}, u);
      const auto k4 = Plant({p[0] + dt * k3[0], p[1] + dt * k3[1]}, u);
      for (int i = 0; i < 2; ++i) p[i] += dt / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
      add(tk + (j + 1) * dt, p, (j + 1 == sub ? 1.0 : (j % 2 == 0 ? 4.0 : 2.0)) * dt / 3);
    }
    r.isc += h * u * u;
    x[0] = p[0];
    x[1] = p[1];
  }
  r.x = x;
  return r;
}

TEST(Sampled, AgreesWithAnAccuratePlantIntegrationUnderHeldInput) {
  LoopConfig c;
  c.scheme = Scheme::kIi;
  c.gains = {1600, 1100};
  const auto loop = MakeIiLoop(c);
  const double h = 1e-3, T = 2;
  const Independent fine = RunIndependent(loop, h, T, 512);
  const Independent coarse = RunIndependent(loop, h, T, 256);
  // The independent computation is itself converged far below the tolerance used below.
  ASSERT_LT(std::abs(fine.ise - coarse.ise) / fine.ise, 3e-9);
  for (const char* plant_solver : {"cvode-bdf", "dopri5"}) {
    SimulationOptions o;
    o.solver = "sampled";
    o.plant_solver = plant_solver;
    o.dt = h;
    o.T = T;
    o.rtol = 1e-10;
    o.atol = 1e-12;
    double x_end[5] = {};
    Recording rec;
    rec.every = T;
    rec.sink = [&](const TrajectorySample& s) {
      for (int i = 0; i < 5; ++i) x_end[i] = s.x[i];
    };
    const SimulationResult r = Simulate(c, o, &rec);
    ASSERT_TRUE(r.ok()) << r.message;
    EXPECT_NEAR(r.metrics.ise, fine.ise, 1e-7 * fine.ise) << plant_solver;
    EXPECT_NEAR(r.metrics.itae, fine.itae, 1e-7 * fine.itae) << plant_solver;
    EXPECT_NEAR(r.metrics.isc, fine.isc, 1e-9 * fine.isc) << plant_solver;
    for (int i = 0; i < 5; ++i) {
      EXPECT_NEAR(x_end[i], fine.x[i], 1e-7 * std::max(1.0, std::abs(fine.x[i])))
          << plant_solver << " state " << i;
    }
  }
}

}  // namespace
}  // namespace obsverify
