// The shared pieces of the solvers: the solver registry's rows, the one path-metrics definition
// for scalar runs and lanes (solvers/integrators/path_metrics.h), the CVODE right-hand-side adapter
// (solvers/integrators/cvode_callbacks.h) and the validation helpers of the configuration structs
// (models/field_message.h).
#include <gtest/gtest.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>

#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "models/field_message.h"
#include "solvers/integrators.h"
#include "solvers/integrators/cvode_callbacks.h"
#include "solvers/integrators/path_metrics.h"
#include "solvers/loop.h"
#include "solvers/realisations.h"
#include "solvers/solver_registry.h"
#include "solvers/systems.h"

namespace obsverify {
namespace {

// Written out independently of the table: a row that gets a capability wrong fails here.
struct ExpectedRow {
  const char* name;
  SolverKind kind;
  bool fixed_step, uses_tolerances, advances_intervals, one_step_per_interval;
};
constexpr ExpectedRow kExpected[] = {
    {"euler", SolverKind::kFixedStep, true, false, false, true},
    {"odeint-euler", SolverKind::kFixedStep, true, false, false, false},
    {"rk4", SolverKind::kFixedStep, true, false, false, true},
    {"dopri5", SolverKind::kAdaptive, false, true, true, false},
    {"cash-karp54", SolverKind::kAdaptive, false, true, true, false},
    {"rosenbrock4", SolverKind::kAdaptive, false, true, false, false},
    {"cvode-bdf", SolverKind::kAdaptive, false, true, true, false},
    {"cvode-adams", SolverKind::kAdaptive, false, true, true, false},
    {"sampled", SolverKind::kSampled, true, true, false, false},
};

TEST(SolverRegistry, EveryRowHasItsCapabilities) {
  ASSERT_EQ(Solvers().size(), std::size(kExpected));
  for (std::size_t i = 0; i < std::size(kExpected); ++i) {
    const ExpectedRow& e = kExpected[i];
    const SolverInfo& s = Solvers()[i];
    SCOPED_TRACE(e.name);
    EXPECT_EQ(s.name, e.name);
    EXPECT_EQ(static_cast<std::size_t>(s.id), i);
    EXPECT_EQ(s.kind, e.kind);
    EXPECT_EQ(s.fixed_step, e.fixed_step);
    EXPECT_EQ(s.uses_tolerances, e.uses_tolerances);
    EXPECT_EQ(s.advances_intervals, e.advances_intervals);
    EXPECT_EQ(s.one_step_per_interval, e.one_step_per_interval);
    EXPECT_FALSE(s.description.empty());
  }
}

bool SameBits(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

void ExpectSamePath(const PathMetrics& a, const PathMetrics& b) {
  EXPECT_TRUE(SameBits(a.eo_sup, b.eo_sup)) << a.eo_sup << " " << b.eo_sup;
  EXPECT_TRUE(SameBits(a.e2_sup, b.e2_sup)) << a.e2_sup << " " << b.e2_sup;
  EXPECT_TRUE(SameBits(a.u_tv, b.u_tv)) << a.u_tv << " " << b.u_tv;
  EXPECT_EQ(a.on_invariant, b.on_invariant);
  EXPECT_EQ(a.started_on_invariant, b.started_on_invariant);
  EXPECT_TRUE(SameBits(a.departed_at, b.departed_at)) << a.departed_at << " " << b.departed_at;
  EXPECT_TRUE(SameBits(a.eo_departed_at, b.eo_departed_at));
  EXPECT_TRUE(SameBits(a.time_off_invariant, b.time_off_invariant));
}

// Lane l's samples: lane 0 stays on the invariant, lane 1 leaves it at step 7 and comes back at
// step 12, lane 2 starts off it, lane 3 leaves only through xh2.
std::array<double, 4> LaneState(int l, int k) {
  const double x1 = std::sin(0.1 * k + l), x2 = std::cos(0.3 * k - l);
  double xh1 = x1, xh2 = x2;
  if (l == 1 && k >= 7 && k < 12) xh1 = x1 + 1e-9 * k;
  if (l == 2) xh1 = x1 + 1e-3 / (k + 1);
  if (l == 3 && k >= 5) xh2 = x2 - 1e-7;
  return {x1, x2, xh1, xh2};
}

TEST(PathMetricsLanes, EveryLaneIsTheScalarAccumulator) {
  constexpr int W = 4;
  const double t_from = 0.5, sup_from = 0.8, T = 2.0, h = 0.1;
  PathMetricsLanes<W> lanes(t_from, sup_from, T, true);
  std::vector<PathMetricsAccumulator> scalar(W, PathMetricsAccumulator(t_from, sup_from, T, true));
  for (int k = 0; k <= 20; ++k) {
    const double t = k * h;
    double x1[W], x2[W], xh1[W], xh2[W], v[W], u[W];
    for (int l = 0; l < W; ++l) {
      const std::array<double, 4> x = LaneState(l, k);
      x1[l] = x[0];
      x2[l] = x[1];
      xh1[l] = x[2];
      xh2[l] = x[3];
      v[l] = x[3];
      u[l] = std::tanh(3.0 * x[0] - l);
      scalar[l].Add({t, {x[0], u[l], u[l], v[l]}, x});
    }
    lanes.Add(t, x1, x2, xh1, xh2, v, u);
  }
  for (int l = 0; l < W; ++l) {
    SCOPED_TRACE(l);
    ExpectSamePath(lanes.Result(l), scalar[l].Result());
  }
  EXPECT_TRUE(lanes.Result(0).on_invariant);
  EXPECT_FALSE(lanes.Result(1).on_invariant);
  EXPECT_DOUBLE_EQ(lanes.Result(1).time_off_invariant, 5 * h);
  EXPECT_TRUE(std::isnan(lanes.Result(2).time_off_invariant));
  EXPECT_DOUBLE_EQ(lanes.Result(3).departed_at, 5 * h);
}

TEST(PathMetricsLanes, WithoutEoOnlyTheVariationAndTheVelocitySup) {
  PathMetricsAccumulator path(0, 0, 1, false);
  const std::array<double, 5> x0{0, 1, 7, 7, 7}, x1{0, 2, 9, 9, 9};
  path.Add({0.0, {0, 1.0, 1.0, 1.5}, x0});
  path.Add({1.0, {0, -1.0, -1.0, 2.5}, x1});
  const PathMetrics m = path.Result();
  EXPECT_TRUE(std::isnan(m.eo_sup));
  EXPECT_EQ(m.e2_sup, 0.5);
  EXPECT_EQ(m.u_tv, 2.0);
  EXPECT_FALSE(m.on_invariant);
  EXPECT_FALSE(m.started_on_invariant);
  EXPECT_TRUE(std::isnan(m.departed_at));
}

// A system with a right-hand side of its own, as CvodeSimulator and SystemAdvancer have.
class Doubler {
 public:
  using State = std::array<double, 3>;
  int Call(N_Vector y, N_Vector ydot) {
    return internal::CvodeRhs<&Doubler::Derivatives>(0.25, y, ydot, this);
  }
  double last_t = 0;
  int calls = 0;

 private:
  void Derivatives(double t, const State& x, State* d) {
    last_t = t;
    ++calls;
    for (std::size_t i = 0; i < x.size(); ++i) (*d)[i] = 2 * x[i];
  }
};

TEST(CvodeRhs, CopiesTheDerivativeAndRefusesANonFiniteOne) {
  SUNContext ctx = nullptr;
  ASSERT_EQ(SUNContext_Create(nullptr, &ctx), 0);
  N_Vector y = N_VNew_Serial(3, ctx), ydot = N_VNew_Serial(3, ctx);
  double* py = N_VGetArrayPointer(y);
  py[0] = 1;
  py[1] = -2;
  py[2] = 0.5;
  Doubler sys;
  EXPECT_EQ(sys.Call(y, ydot), 0);
  const double* pd = N_VGetArrayPointer(ydot);
  EXPECT_EQ(pd[0], 2);
  EXPECT_EQ(pd[1], -4);
  EXPECT_EQ(pd[2], 1);
  EXPECT_EQ(sys.last_t, 0.25);
  EXPECT_EQ(internal::LoadCvodeState<Doubler::State>(y), (Doubler::State{1, -2, 0.5}));
  py[1] = std::numeric_limits<double>::infinity();
  EXPECT_EQ(sys.Call(y, ydot), 1);  // recoverable: CVODE retries with a smaller step
  py[1] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(sys.Call(y, ydot), 1);
  EXPECT_EQ(sys.calls, 3);
  N_VDestroy(y);
  N_VDestroy(ydot);
  SUNContext_Free(&ctx);
}

TEST(FieldMessage, FailValidationSetsTheMessageWhenAskedFor) {
  std::string error = "before";
  EXPECT_FALSE(FailValidation(&error, "x = 1: must be > 2"));
  EXPECT_EQ(error, "x = 1: must be > 2");
  EXPECT_FALSE(FailValidation(nullptr, "unused"));
  EXPECT_TRUE(IsFinite(1e308));
  EXPECT_FALSE(IsFinite(std::numeric_limits<double>::infinity()));
  EXPECT_FALSE(IsFinite(std::numeric_limits<double>::quiet_NaN()));
}

}  // namespace
}  // namespace obsverify
