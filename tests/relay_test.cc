// The relay model (docs/model.md, "The relay model") against its closed forms: the explicit
// Euler 2-cycle of amplitude k h, the implicit Euler's exact arrival at x = 0 after
// ceil(|x0| / (k h)) steps, the boundary layer's first-order error, and CVODE's root and
// Filippov sliding.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "solvers/systems/model_registry.h"
#include "solvers/systems/relay_model.h"

namespace obsverify {
namespace {

struct Setting {
  std::string scheme = "sign";
  double k = 1, x0 = 1, d_amp = 0, d_freq = 1, nu = 5;
};

std::unique_ptr<ModelConfig> Make(const Setting& s) {
  const Model* m = FindModel("relay");
  EXPECT_NE(m, nullptr);
  std::unique_ptr<ModelConfig> c = m->make();
  EXPECT_TRUE(c->SetText(m->ParameterIndex("scheme"), s.scheme));
  c->SetReal(m->ParameterIndex("k"), s.k);
  c->SetReal(m->ParameterIndex("x0"), s.x0);
  c->SetReal(m->ParameterIndex("d_amp"), s.d_amp);
  c->SetReal(m->ParameterIndex("d_freq"), s.d_freq);
  c->SetReal(m->ParameterIndex("nu"), s.nu);
  return c;
}

SimulationOptions Options(std::string solver, double dt, double T, double from = 0) {
  SimulationOptions o;
  o.solver = std::move(solver);
  o.dt = dt;
  o.T = T;
  o.t_from = from;
  return o;
}

double Metric(const ModelRunResult& r, std::string_view name) {
  const int i = RelayModel().MetricIndex(name);
  EXPECT_GE(i, 0) << name;
  return r.metrics.at(i);
}

// Every sample's (t, x) of a run.
std::vector<std::pair<double, double>> Trajectory(const ModelConfig& c, const SimulationOptions& o,
                                                  ModelRunResult* r) {
  std::vector<std::pair<double, double>> samples;
  ModelRecording rec;
  rec.sink = [&](const ModelSample& s) { samples.emplace_back(s.t, s.x[0]); };
  *r = c.Simulate(o, &rec);
  return samples;
}

TEST(Relay, IsRegisteredWithItsNames) {
  const Model* m = FindModel("relay");
  ASSERT_NE(m, nullptr);
  EXPECT_EQ(m->schemes, (std::vector<std::string_view>{"sign", "bl", "implicit"}));
  ASSERT_EQ(m->states.size(), 1u);
  EXPECT_EQ(m->states[0].name, "x");
  for (const char* p : {"scheme", "k", "x0", "nu", "d_amp", "d_freq", "d-amp", "d-freq"})
    EXPECT_GE(m->ParameterIndex(p), 0) << p;
  for (const char* p : {"k", "x0", "nu", "d_amp", "d_freq"})
    EXPECT_TRUE(m->parameters[m->ParameterIndex(p)].axis) << p;
  ASSERT_TRUE(m->invariant.has_value());
  EXPECT_EQ(m->invariant->text, "x = 0");
}

TEST(Relay, RowsValidate) {
  for (auto [name, bad] : std::vector<std::pair<std::string, double>>{
           {"k", 0}, {"nu", -1}, {"d_amp", -0.5}, {"d_freq", -1}, {"x0", NAN}}) {
    std::unique_ptr<ModelConfig> c = Make({});
    c->SetReal(RelayModel().ParameterIndex(name), bad);
    std::string error;
    EXPECT_FALSE(c->IsValid(&error)) << name;
    EXPECT_NE(error.find(name), std::string::npos) << error;
  }
  std::string error;
  EXPECT_TRUE(Make({})->IsValid(&error)) << error;
}

// x_{n+1} = x_n - k h sign(x_n): once |x| < k h it alternates between a and a - k h.
TEST(Relay, ExplicitEulerEndsInAPeriodTwoOrbitOfAmplitudeKh) {
  for (auto [k, h, x0] : std::vector<std::array<double, 3>>{
           {1, 0.01, 1.0037}, {2.5, 0.004, -0.71}, {0.3, 0.05, 2.2}, {7, 1e-3, 0.123}}) {
    Setting s;
    s.k = k;
    s.x0 = x0;
    const double T = 2 * std::abs(x0) / k + 1;
    const double steps = std::round(T / h);
    const ModelRunResult r =
        Make(s)->Simulate(Options("euler", h, steps * h, std::round(steps / 2) * h));
    ASSERT_TRUE(r.ok()) << r.message;
    const double kh = k * h;
    EXPECT_NEAR(Metric(r, "x_pp"), kh, 8 * std::numeric_limits<double>::epsilon() * kh)
        << k << " " << h << " " << x0;
    EXPECT_LE(Metric(r, "x_sup"), kh * (1 + 1e-12));
    EXPECT_TRUE(std::isnan(Metric(r, "zero_time")));  // never exactly 0
  }
}

// z = x_n + h d_n; x_{n+1} = 0 if |z| <= k h: from x0 it steps down by k h and lands on 0.
TEST(Relay, ImplicitEulerReachesZeroExactlyAtCeilStepAndStays) {
  for (auto [k, h, x0] :
       std::vector<std::array<double, 3>>{{1, 0.03, 1}, {2, 0.01, -0.4567}, {0.5, 0.02, 0.3333}}) {
    for (double d_ratio : {0.0, 0.5}) {
      Setting s;
      s.scheme = "implicit";
      s.k = k;
      s.x0 = x0;
      s.d_amp = d_ratio * k;
      s.d_freq = 3;
      const double n = std::ceil(std::abs(x0) / (k * h));
      ASSERT_GT(std::abs(std::abs(x0) / (k * h) - std::round(std::abs(x0) / (k * h))), 0.05);
      const double steps = std::round((2 * n + 50));
      const ModelRunResult r = Make(s)->Simulate(Options("euler", h, steps * h));
      ASSERT_TRUE(r.ok()) << r.message;
      if (d_ratio == 0) {
        EXPECT_EQ(Metric(r, "zero_step"), n) << k << " " << h << " " << x0;
      } else {
        // Before the arrival x_j = x0 - sign(x0) j k h + h sum_{i<j} d(t_i); the step lands on
        // 0 at the first j with |x_j + h d(t_j)| <= k h.
        double sum = 0;
        long arrival = -1;
        for (long j = 0; arrival < 0 && j < 10 * n; ++j) {
          sum += h * s.d_amp * std::sin(s.d_freq * static_cast<double>(j) * h);
          const double z = x0 - std::copysign(static_cast<double>(j) * k * h, x0) + sum;
          if (std::abs(z) <= k * h) arrival = j + 1;
        }
        EXPECT_EQ(Metric(r, "zero_step"), arrival) << k << " " << h << " " << x0;
        EXPECT_NE(arrival, n);  // the disturbance moves it
      }
      EXPECT_DOUBLE_EQ(Metric(r, "zero_time"), Metric(r, "zero_step") * h);
      EXPECT_TRUE(r.on_invariant);
      EXPECT_TRUE(std::isnan(r.departed_at));
      EXPECT_EQ(Metric(r, "x_end"), 0.0);
    }
  }
}

// The implicit map leaves x = 0 exactly when |d| > k somewhere on the run.
TEST(Relay, ImplicitEulerLeavesZeroWhenTheDisturbanceExceedsK) {
  Setting s;
  s.scheme = "implicit";
  s.d_amp = 1.5;
  const ModelRunResult r = Make(s)->Simulate(Options("euler", 0.01, 8));
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_FALSE(std::isnan(Metric(r, "zero_time")));
  EXPECT_FALSE(r.on_invariant);
  EXPECT_FALSE(std::isnan(r.departed_at));
}

// The layer's error against the exact (sliding) solution, x_sup after the transient, under
// d = d_amp sin(t): inside the layer x ~ phi d / k = nu h d / k, so it halves with h.
TEST(Relay, BoundaryLayerErrorIsFirstOrder) {
  Setting s;
  s.scheme = "bl";
  s.d_amp = 0.5;
  s.nu = 5;
  std::vector<double> err;
  for (double h : {4e-3, 2e-3, 1e-3, 5e-4}) {
    const ModelRunResult r = Make(s)->Simulate(Options("euler", h, 10, 3));
    ASSERT_TRUE(r.ok()) << r.message;
    err.push_back(Metric(r, "x_sup"));
  }
  for (std::size_t i = 1; i < err.size(); ++i) {
    const double p = std::log2(err[i - 1] / err[i]);
    EXPECT_NEAR(p, 1.0, 0.05) << i;
  }
  // And the size itself: sup |x| = phi sup|d| / k to first order.
  EXPECT_NEAR(err.back(), 5 * 5e-4 * 0.5, 0.1 * 5 * 5e-4 * 0.5);
}

TEST(Relay, BoundaryLayerUnderAContinuousSolverNeedsTheStep) {
  Setting s;
  s.scheme = "bl";
  const ModelRunResult r = Make(s)->Simulate(Options("cvode-bdf", NAN, 2));
  EXPECT_EQ(r.status, SimulationStatus::kFailed);
  EXPECT_NE(r.message.find("SimulationOptions::dt"), std::string::npos) << r.message;
  const ModelRunResult with_dt = Make(s)->Simulate(Options("cvode-bdf", 1e-3, 2));
  EXPECT_TRUE(with_dt.ok()) << with_dt.message;
}

// Exact solution with d = 0: x = x0 - k t until t = x0 / k, then 0; ise = x0^3 / (3 k).
TEST(Relay, CvodeReachesZeroAtX0OverKAndSlides) {
  for (auto [k, x0] : std::vector<std::array<double, 2>>{{1, 1}, {2, 0.7}, {0.5, -1.2}}) {
    Setting s;
    s.k = k;
    s.x0 = x0;
    SimulationOptions o = Options("cvode-bdf", NAN, 2 * std::abs(x0) / k + 1);
    o.rtol = 1e-9;
    o.atol = 1e-12;
    ModelRunResult r;
    const auto samples = Trajectory(*Make(s), o, &r);
    ASSERT_TRUE(r.ok()) << r.message;
    EXPECT_GE(r.stats.roots, 1);
    EXPECT_GE(r.stats.sliding_intervals, 1);
    const double t_hit = std::abs(x0) / k;
    const double ise = std::pow(std::abs(x0), 3) / (3 * k);
    EXPECT_NEAR(Metric(r, "ise"), ise, 1e-8 * ise);
    // The root is a sample: the first within the tolerance of 0 is at t_hit.
    double t_root = NAN;
    for (const auto& [t, x] : samples) {
      if (std::abs(x) <= 1e-10) {
        t_root = t;
        break;
      }
    }
    EXPECT_NEAR(t_root, t_hit, 1e-8);
    EXPECT_GE(Metric(r, "zero_time"), t_root);
    EXPECT_TRUE(r.on_invariant);
    EXPECT_EQ(Metric(r, "x_end"), 0.0);
    EXPECT_TRUE(std::isnan(Metric(r, "zero_step")));
  }
}

// Under |d| < k CVODE stays on the sliding set; x(T) = 0 exactly.
TEST(Relay, CvodeSlidesUnderABoundedDisturbance) {
  Setting s;
  s.d_amp = 0.5;
  s.d_freq = 2;
  ModelRunResult r = Make(s)->Simulate(Options("cvode-bdf", NAN, 10));
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_EQ(r.stats.sliding_intervals, 1);
  EXPECT_EQ(Metric(r, "x_end"), 0.0);
}

TEST(Relay, EverySolverRunsAndAgreesOnIse) {
  const double exact = 1.0 / 3.0;
  for (const char* solver : {"euler", "odeint-euler", "rk4", "dopri5", "cash-karp54", "rosenbrock4",
                             "cvode-bdf", "cvode-adams"}) {
    Setting s;
    s.scheme = "bl";
    SimulationOptions o = Options(solver, 1e-3, 2);
    const ModelRunResult r = Make(s)->Simulate(o);
    ASSERT_TRUE(r.ok()) << solver << ": " << r.message;
    EXPECT_NEAR(Metric(r, "ise"), exact, 1e-2) << solver;
  }
}

// The discontinuous scheme, d = 0 and d = 0.5 sin(t): the fixed-step solvers and CVODE finish,
// near the exact ise x0^3 / (3 k) for d = 0; the error-controlled solvers without event
// location are refused with the reason.
TEST(Relay, SignSchemeRunsOnTheSolversThatCanTakeIt) {
  for (double d_amp : {0.0, 0.5}) {
    for (const char* solver : {"euler", "odeint-euler", "rk4", "cvode-bdf", "cvode-adams"}) {
      Setting s;
      s.d_amp = d_amp;
      const ModelRunResult r = Make(s)->Simulate(Options(solver, 1e-3, 2));
      ASSERT_TRUE(r.ok()) << solver << ": " << r.message;
      if (d_amp == 0) {
        EXPECT_NEAR(Metric(r, "ise"), 1.0 / 3.0, 2e-3) << solver;
      }
      EXPECT_LE(Metric(r, "x_sup"), 1.0 + 1e-9) << solver;
    }
    for (const char* solver : {"dopri5", "cash-karp54", "rosenbrock4"}) {
      Setting s;
      s.d_amp = d_amp;
      const ModelRunResult r = Make(s)->Simulate(Options(solver, NAN, 2));
      EXPECT_EQ(r.status, SimulationStatus::kFailed) << solver;
      EXPECT_NE(r.message.find("cvode-bdf"), std::string::npos) << r.message;
      EXPECT_EQ(r.stats.steps, 0) << solver;
    }
  }
}

TEST(Relay, ImplicitUnderAContinuousSolverIsTheSignSystemWithANote) {
  Setting s;
  s.scheme = "implicit";
  const ModelRunResult r = Make(s)->Simulate(Options("cvode-bdf", NAN, 2));
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_NE(r.note.find("sign"), std::string::npos) << r.note;
  Setting sign = s;
  sign.scheme = "sign";
  EXPECT_EQ(Metric(Make(sign)->Simulate(Options("cvode-bdf", NAN, 2)), "ise"), Metric(r, "ise"));
  EXPECT_TRUE(Make(s)->Simulate(Options("euler", 0.01, 2)).note.empty());
}

// A kick of x once it sits on 0: the implicit map returns to 0 at the next step, the explicit
// sign scheme (sign(0) = 0 keeps it at 0 until then) chatters from there on.
TEST(Relay, KickAfterSlidingIsAbsorbedByImplicitOnly) {
  const double h = 1.0 / 64, t_kick = 1.5;
  for (const char* scheme : {"implicit", "sign"}) {
    Setting s;
    s.scheme = scheme;
    s.x0 = 1;  // 64 k h in binary: explicit Euler lands on 0 exactly as well
    std::unique_ptr<ModelConfig> c = Make(s);
    c->SetKick(KickAt(t_kick, 0, 1e-3, 1));
    ModelRunResult r;
    const auto samples = Trajectory(*c, Options("euler", h, 3), &r);
    ASSERT_TRUE(r.ok()) << r.message;
    ASSERT_LE(Metric(r, "zero_time"), 1.0 + 1e-9) << scheme;
    EXPECT_NEAR(r.departed_at, t_kick, 1e-12) << scheme;
    EXPECT_FALSE(r.on_invariant);
    const long k = std::lround(t_kick / h);
    ASSERT_GT(samples.size(), static_cast<std::size_t>(k + 2));
    EXPECT_EQ(samples[k].second, 1e-3);
    if (std::string(scheme) == "implicit") {
      for (std::size_t i = k + 1; i < samples.size(); ++i) EXPECT_EQ(samples[i].second, 0.0);
    } else {
      EXPECT_NE(samples[k + 1].second, 0.0);
      EXPECT_NE(Metric(r, "x_end"), 0.0);
    }
  }
}

// What Simulate() refuses is refused before the run as well, in the same words.
TEST(Relay, FitsOptionsNamesWhatARunCannotTake) {
  Setting bl;
  bl.scheme = "bl";
  std::string error;
  EXPECT_FALSE(Make(bl)->FitsOptions(Options("cvode-bdf", NAN, 2), &error));
  EXPECT_NE(error.find("SimulationOptions::dt"), std::string::npos) << error;
  EXPECT_TRUE(Make(bl)->FitsOptions(Options("dopri5", 1e-3, 2), &error)) << error;
  EXPECT_FALSE(Make({})->FitsOptions(Options("dopri5", NAN, 2), &error));
  EXPECT_FALSE(Make({})->FitsOptions(Options("sampled", 1e-3, 2), &error));
  EXPECT_NE(error.find("model 'relay' has no plant/controller split"), std::string::npos) << error;
  EXPECT_TRUE(Make({})->FitsOptions(Options("cvode-adams", NAN, 2), &error)) << error;
  std::unique_ptr<ModelConfig> kicked = Make({});
  kicked->SetKick(KickAt(5, 0, 1e-3, 1));
  EXPECT_FALSE(kicked->FitsOptions(Options("euler", 1e-2, 2), &error));  // after T
  const ModelRunResult r = kicked->Simulate(Options("euler", 1e-2, 2));
  EXPECT_EQ(r.status, SimulationStatus::kFailed);
  EXPECT_EQ(r.message, error);
}

TEST(Relay, KickNeedsAFixedStepSolver) {
  std::unique_ptr<ModelConfig> c = Make({});
  c->SetKick(KickAt(1, 0, 1e-3, 1));
  EXPECT_EQ(c->Simulate(Options("cvode-bdf", NAN, 2)).status, SimulationStatus::kFailed);
}

TEST(Relay, RecordingHasTheOutputs) {
  Setting s;
  s.d_amp = 0.25;
  std::unique_ptr<ModelConfig> c = Make(s);
  ModelRecording rec;
  rec.every = 0.1;
  int n = 0;
  rec.sink = [&](const ModelSample& smp) {
    ASSERT_EQ(smp.outputs.size(), 2u);
    EXPECT_DOUBLE_EQ(smp.outputs[1], 0.25 * std::sin(smp.t));
    ++n;
  };
  ASSERT_TRUE(c->Simulate(Options("euler", 0.01, 1), &rec).ok());
  EXPECT_EQ(n, 11);
}

}  // namespace
}  // namespace obsverify
