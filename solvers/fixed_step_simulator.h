// The fixed-step simulation loop shared by every fixed-step integrator: grid t_k = k h,
// trapezoidal metrics, divergence detection, optional recording.
#pragma once

#include <cmath>
#include <cstdio>
#include <string>

#include "solvers/simulation_options.h"
#include "solvers/simulation_result.h"
#include "solvers/trajectory.h"
#include "solvers/trapezoid_metrics.h"

namespace obsverify {

namespace internal {

template <class State>
bool StateIsBounded(const State& x, double bound) {
  bool ok = true;
  // Written as !(|x| <= bound) so that NaN counts as unbounded; no early exit keeps it
  // branch-free in the hot loop.
  for (double xi : x) ok &= (std::abs(xi) <= bound);
  return ok;
}

template <class Integrator, bool kRecord, class System>
SimulationResult RunFixedStep(const System& system, const SimulationOptions& opt,
                              const Recording* rec) {
  using State = typename System::State;
  const double h = opt.dt;
  const long n = GridSteps(opt.T, h);
  const long k0 = GridSteps(opt.t_from, h);
  long stride = 1;
  if constexpr (kRecord) stride = rec->every > 0 ? std::max(1L, std::lround(rec->every / h)) : 1;

  Integrator integrator(system);
  TrapezoidMetrics metrics(h, k0, n);
  State x = system.initial_state();
  SimulationResult result;
  for (long k = 0; k < n; ++k) {
    const double t = static_cast<double>(k) * h;
    if constexpr (kRecord) {
      if (k % stride == 0) {
        // Outputs at t_k come from the step's first stage; keep the state they belong to.
        const State x_k = x;
        const LoopOutputs out = integrator.Step(t, h, x);
        metrics.Add(k, out.e1, out.u);
        rec->sink({t, out, std::span<const double>(x_k.data(), x_k.size())});
      } else {
        const LoopOutputs out = integrator.Step(t, h, x);
        metrics.Add(k, out.e1, out.u);
      }
    } else {
      const LoopOutputs out = integrator.Step(t, h, x);
      metrics.Add(k, out.e1, out.u);
    }
    if (!internal::StateIsBounded(x, opt.divergence_bound)) {
      result.status = SimulationStatus::kDiverged;
      result.diverged_at = static_cast<double>(k + 1) * h;
      result.t_end = result.diverged_at;
      char bound[32];
      std::snprintf(bound, sizeof bound, "%g", opt.divergence_bound);
      result.message =
          std::string("a state left the bound |x| <= ") + bound + " or became non-finite";
      result.stats = integrator.statistics();
      const double nan = std::numeric_limits<double>::quiet_NaN();
      result.metrics = {nan, nan, nan};
      return result;
    }
  }
  const LoopOutputs last = system.Evaluate(static_cast<double>(n) * h, x, nullptr);
  metrics.Add(n, last.e1, last.u);
  if constexpr (kRecord) {
    if (n % stride == 0) rec->sink({static_cast<double>(n) * h, last, {x.data(), x.size()}});
  }
  result.status = SimulationStatus::kOk;
  result.message = "ok";
  result.t_end = static_cast<double>(n) * h;
  result.metrics = metrics.Result();
  result.stats = integrator.statistics();
  return result;
}

}  // namespace internal

// Precondition: opt.IsValid() and opt.dt on the grid of T and t_from.
template <template <class> class IntegratorT, class System>
SimulationResult SimulateFixedStep(const System& system, const SimulationOptions& opt,
                                   const Recording* rec = nullptr) {
  if (rec != nullptr && rec->sink) {
    return internal::RunFixedStep<IntegratorT<System>, true>(system, opt, rec);
  }
  return internal::RunFixedStep<IntegratorT<System>, false>(system, opt, nullptr);
}

}  // namespace obsverify
