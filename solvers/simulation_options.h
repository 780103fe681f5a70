// How to integrate one closed loop: solver by scheme name, step or tolerances, horizon and
// metric window. Validates itself before anything runs.
#pragma once

#include <limits>
#include <optional>
#include <string>
#include <string_view>

#include "models/timed_kick.h"
#include "solvers/realisations/arithmetic.h"

namespace obsverify {

// Where CVODE's Newton iteration takes its Jacobian from (cvode-bdf, cvode-adams): the model's
// analytic one (models/closed_loop_jacobian.h, the held mode's, with the Filippov rows while
// sliding) where it has one, else, or when asked for, CVODE's difference quotients of the
// right-hand side (kSize extra evaluations per Jacobian). The `sampled` plant solver and
// systems without Linearize() always use difference quotients.
enum class JacobianSource { kAnalytic, kDifferenceQuotient };
// "analytic", "dq"
std::optional<JacobianSource> ParseJacobianSource(std::string_view name);
std::string_view JacobianSourceName(JacobianSource source);

struct SimulationOptions {
  std::string solver = "euler";
  double dt = std::numeric_limits<double>::quiet_NaN();  // fixed step h (fixed-step solvers)
  double T = 60;                                         // horizon
  double t_from = 0;                                     // metric window start
  // Window start of the sup metrics eo_sup, e2_sup (docs/model.md §2); unset: t_from. A run
  // can so take its integrals from 0 and its sups after the transient at once.
  double sup_from = std::numeric_limits<double>::quiet_NaN();
  double rtol = 1e-8;  // adaptive solvers, plant solver
  double atol = 1e-10;
  // The plant solver of `sampled` (solvers/integrators/system_advancer.h): cvode-bdf, cvode-adams,
  // dopri5, cash-karp54.
  std::string plant_solver = "cvode-bdf";
  // Adaptive solvers end with status "failed" (and the time) after this many step attempts
  // instead of grinding on; `sampled` applies it to each plant interval.
  long max_steps = 5'000'000;
  // A state whose magnitude exceeds this (or is not finite) ends the run as "diverged".
  double divergence_bound = 1e6;
  // The floating-point realisation of the loop (solvers/realisations/arithmetic.h); kPlain is the
  // default and the exact run of every study.
  Arithmetic arithmetic = Arithmetic::kPlain;
  JacobianSource jacobian = JacobianSource::kAnalytic;

  bool IsValid(std::string* error) const;
};

// The most steps a fixed-step grid may have (IsValid() refuses a longer one): the step count
// stays a long, and a run of 2e9 steps is hours already.
inline constexpr long kMaxGridSteps = 2'000'000'000L;

// Number of steps of size h that fit exactly in [0, t]; -1 if t is not on the grid
// (to a relative 1e-9, so that 60 / 1e-3 counts as 60000) or needs more than kMaxGridSteps.
long GridSteps(double t, double h);

// The grid step of a kick at time t (models/timed_kick.h): the first k with k h >= t, up to
// 1e-9 h (so that 0.1 / 1e-3 is step 100); -1 if t < 0, h <= 0 or k is beyond kMaxGridSteps.
long KickStep(double t, double h);

// Whether an active kick (LoopConfig::kick, itself valid) fits a run under valid options: it
// needs a fixed-step grid solver (euler, odeint-euler, rk4, sampled) and a grid step before the
// last, KickStep(t, dt) < GridSteps(T, dt). An inactive kick always fits.
bool KickFitsOptions(const TimedKick& kick, const SimulationOptions& options, std::string* error);

// The message of a fixed-step run whose state left |x| <= bound: "a state left the bound
// |x| <= <bound> or became non-finite". Out of line, so that the fused unit
// (solvers/realisations/simulate_fused.cc) calls this pinned copy instead of compiling string code
// again.
std::string DivergenceMessage(double bound);

}  // namespace obsverify
