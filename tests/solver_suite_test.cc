// Every registered solver on systems with closed-form solutions (tests/solver_test_models.h):
// the fixed-step solvers show their order of accuracy under step halving, the adaptive ones
// meet tolerance-proportional error bounds, and `sampled` reproduces the exact zero-order-hold
// trajectory of a sampled-data loop. The suite is parameterised over Solvers(), so a solver
// added to the registry is tested here or the suite fails.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "solvers/integrators/simulate_system.h"
#include "solvers/solver_registry.h"
#include "tests/solver_test_configs.h"
#include "tests/solver_test_models.h"

namespace obsverify {
namespace {

using testing::ExactMetrics;

template <class Model>
struct Outcome {
  SimulationResult result;
  typename Model::State final_state{};
  int samples = 0;
};

// Runs and records the state at t = 0 and t = T (every = T).
template <class Model>
Outcome<Model> RunModel(const Model& model, const SimulationOptions& o) {
  Outcome<Model> out;
  Recording rec;
  rec.every = o.T;
  rec.sink = [&](const TrajectorySample& s) {
    ++out.samples;
    for (std::size_t i = 0; i < s.x.size(); ++i) out.final_state[i] = s.x[i];
  };
  out.result = SimulateSystem(model, o, &rec);
  return out;
}

double RelError(double value, double exact) {
  return std::abs(value - exact) / std::max(1e-300, std::abs(exact));
}

struct Errors {
  double state = 0;   // max over components, relative to max(1, |exact|)
  double metric = 0;  // max over ISE, ITAE, ISC, relative
};

template <class Model>
Errors ErrorsOf(const Model& model, const Outcome<Model>& o, double T) {
  Errors e;
  const auto exact = model.Exact(T);
  for (int i = 0; i < Model::kSize; ++i) {
    e.state = std::max(e.state,
                       std::abs(o.final_state[i] - exact[i]) / std::max(1.0, std::abs(exact[i])));
  }
  const ExactMetrics m = model.Metrics(T);
  e.metric =
      std::max({RelError(o.result.metrics.ise, m.ise), RelError(o.result.metrics.itae, m.itae),
                RelError(o.result.metrics.isc, m.isc)});
  return e;
}

// Order of accuracy of each fixed-step solver (the trapezoidal metrics are second order, so
// rk4's metrics converge at order 2).
const std::map<std::string, int> kOrder{{"euler", 1}, {"odeint-euler", 1}, {"rk4", 4}};

class SolverSuite : public ::testing::TestWithParam<std::string> {
 protected:
  template <class Model>
  void CheckFixedStep(const Model& model, double h) {
    const std::string& name = GetParam();
    ASSERT_TRUE(kOrder.count(name)) << "no expected order for fixed-step solver " << name;
    const int p = kOrder.at(name);
    const double T = 2;
    SimulationOptions o;
    o.solver = name;
    o.T = T;
    o.dt = h;
    const auto coarse = RunModel(model, o);
    o.dt = h / 2;
    const auto fine = RunModel(model, o);
    ASSERT_TRUE(coarse.result.ok() && fine.result.ok()) << coarse.result.message;
    EXPECT_EQ(fine.samples, 2);
    EXPECT_EQ(fine.result.stats.steps, std::lround(T / (h / 2)));
    const Errors ec = ErrorsOf(model, coarse, T), ef = ErrorsOf(model, fine, T);
    // Halving h divides the error by 2^p (observed order within +-0.3 of p).
    const double state_order = std::log2(ec.state / ef.state);
    EXPECT_NEAR(state_order, p, 0.3) << name << " state errors " << ec.state << " " << ef.state;
    const double metric_order = std::log2(ec.metric / ef.metric);
    EXPECT_NEAR(metric_order, std::min(p, 2), 0.3)
        << name << " metric errors " << ec.metric << " " << ef.metric;
  }

  template <class Model>
  void CheckAdaptive(const Model& model) {
    const std::string& name = GetParam();
    const double T = 2;
    SimulationOptions o;
    o.solver = name;
    o.T = T;
    // Global errors are tolerance-proportional; 1000 x rtol bounds the amplification over
    // [0, 2] with a wide margin, and a solver of the wrong order misses it by orders of
    // magnitude.
    for (double rtol : {1e-6, 1e-10}) {
      o.rtol = rtol;
      o.atol = rtol * 1e-2;
      const auto out = RunModel(model, o);
      ASSERT_TRUE(out.result.ok()) << name << ": " << out.result.message;
      EXPECT_EQ(out.samples, 2);
      const Errors e = ErrorsOf(model, out, T);
      EXPECT_LT(e.state, 1e3 * rtol) << name << " rtol " << rtol;
      EXPECT_LT(e.metric, 1e3 * rtol) << name << " rtol " << rtol;
      EXPECT_GT(out.result.stats.steps, 0);
      EXPECT_GT(out.result.stats.rhs_evals, out.result.stats.steps);
      if (name == "rosenbrock4") {
        EXPECT_GT(out.result.stats.jac_evals, 0);
      }
    }
  }
};

void CheckZeroOrderHold();

TEST_P(SolverSuite, ClosedFormSolutions) {
  const std::string& name = GetParam();
  const SolverInfo* info = FindSolver(name);
  ASSERT_NE(info, nullptr);
  if (name == "sampled") {
    CheckZeroOrderHold();  // a sampled-data scheme needs a sampled-data loop
  } else if (info->fixed_step) {
    const double h = name == "rk4" ? 1e-2 : 1e-3;  // rk4 at 1e-3 would reach round-off
    CheckFixedStep(testing::ExponentialDecay{}, h);
    CheckFixedStep(testing::HarmonicOscillator{}, h);
    CheckFixedStep(testing::ForcedDecay{}, h);
  } else {
    CheckAdaptive(testing::ExponentialDecay{});
    CheckAdaptive(testing::HarmonicOscillator{});
    CheckAdaptive(testing::ForcedDecay{});
  }
}

// int_a^b |f|, f smooth: split at the sign changes of f (found on a fine grid, refined by
// bisection) so that Gauss–Legendre integrates smooth pieces only.
template <class F>
double IntegrateAbs(F f, double a, double b) {
  std::vector<double> cuts{a};
  const int n = 64;
  for (int i = 0; i < n; ++i) {
    double lo = a + (b - a) * i / n, hi = a + (b - a) * (i + 1) / n;
    if ((f(lo) > 0) == (f(hi) > 0)) continue;
    for (int k = 0; k < 80; ++k) {
      const double mid = 0.5 * (lo + hi);
      ((f(mid) > 0) == (f(lo) > 0) ? lo : hi) = mid;
    }
    cuts.push_back(0.5 * (lo + hi));
  }
  cuts.push_back(b);
  double sum = 0;
  for (std::size_t i = 1; i < cuts.size(); ++i) {
    sum += testing::Integrate([&](double t) { return std::abs(f(t)); }, cuts[i - 1], cuts[i], 4);
  }
  return sum;
}

// `sampled` on the double-integrator loop against its exact zero-order-hold solution:
//   u_k = -kp e1(t_k) - ki z_k,  z_{k+1} = z_k + h e1(t_k)           (controller, Euler)
//   x1_{k+1} = x1_k + h x2_k + h^2 u_k / 2,  x2_{k+1} = x2_k + h u_k  (plant, exact)
// and metrics integrated exactly on each period (ISC = h sum u_k^2).
// The plant solver's error accumulates over the n restarts: the same 1000 rtol bound as for
// the adaptive solvers, relative.
void CheckZeroOrderHold() {
  const testing::ZohLoop loop;
  const double h = 1e-2, T = 2;
  const long n = std::lround(T / h);
  double x1 = 0, x2 = 0, z = 0;
  ExactMetrics exact{0, 0, 0};
  for (long k = 0; k < n; ++k) {
    const double tk = k * h;
    const double e1 = x1 - loop.ref.At(tk).xd;
    const double u = -loop.kp * e1 - loop.ki * z;
    auto err = [&](double t) {
      const double s = t - tk;
      return x1 + x2 * s + u * s * s / 2 - loop.ref.At(t).xd;
    };
    exact.ise += testing::Integrate([&](double t) { return err(t) * err(t); }, tk, tk + h, 4);
    exact.itae += IntegrateAbs([&](double t) { return t * err(t); }, tk, tk + h);
    exact.isc += h * u * u;
    z += h * e1;
    x1 += h * x2 + h * h * u / 2;
    x2 += h * u;
  }
  for (const char* plant_solver : {"cvode-bdf", "dopri5"}) {
    SimulationOptions o;
    o.solver = "sampled";
    o.plant_solver = plant_solver;
    o.dt = h;
    o.T = T;
    o.rtol = 1e-10;
    o.atol = 1e-12;
    const auto out = RunModel(loop, o);
    ASSERT_TRUE(out.result.ok()) << out.result.message;
    EXPECT_EQ(out.result.stats.steps, n);
    const double bound = 1e3 * o.rtol;
    EXPECT_LT(std::abs(out.final_state[0] - x1), bound * std::max(1.0, std::abs(x1)));
    EXPECT_LT(std::abs(out.final_state[1] - x2), bound * std::max(1.0, std::abs(x2)));
    EXPECT_LT(std::abs(out.final_state[2] - z), bound * std::max(1.0, std::abs(z)));
    EXPECT_LT(RelError(out.result.metrics.ise, exact.ise), bound) << plant_solver;
    EXPECT_LT(RelError(out.result.metrics.itae, exact.itae), bound) << plant_solver;
    EXPECT_LT(RelError(out.result.metrics.isc, exact.isc), bound) << plant_solver;
  }
}

INSTANTIATE_TEST_SUITE_P(Registered, SolverSuite,
                         ::testing::ValuesIn(testing::RegisteredSolverNames()),
                         testing::SolverParamName());

}  // namespace
}  // namespace obsverify
