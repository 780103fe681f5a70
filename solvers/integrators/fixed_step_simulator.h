// The fixed-step simulation loop shared by every fixed-step integrator: grid t_k = k h,
// trapezoidal integrals of the caller's integrand, divergence detection, optional recording.
#pragma once

#include <cmath>
#include <limits>
#include <string>

#include "models/timed_kick.h"
#include "solvers/integrators/run_outcome.h"
#include "solvers/integrators/system_concepts.h"
#include "solvers/integrators/trajectory.h"
#include "solvers/integrators/trapezoid_metrics.h"
#include "solvers/simulation_options.h"
#include "solvers/simulation_result.h"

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

// sink: any callable on BasicTrajectorySample (a std::function, or a concrete type that then
// inlines into the loop), called at every stride-th grid point. An active kick
// (models/timed_kick.h) is applied at its grid step, before that step's sample and step;
// precondition: its state indexes State and its step is before the last, KickStep(t, h) < n.
template <class Integrator, bool kRecord, class System, class Integrand, class Sink>
IntegrationResult<Integrand::kSize> RunFixedStep(const System& system, const SimulationOptions& opt,
                                                 const Integrand& integrand, Sink* sink,
                                                 long stride, const TimedKick& kick) {
  using State = typename System::State;
  using Outputs = OutputsOf<System>;
  const double h = opt.dt;
  const long n = GridSteps(opt.T, h);
  const long k0 = GridSteps(opt.t_from, h);

  Integrator integrator(system);
  TrapezoidQuadrature<Integrand::kSize> quadrature(h, k0, n);
  // The integrand at t_k = k h, evaluated inside the window only.
  auto add = [&](long k, const Outputs& out) {
    if (quadrature.InWindow(k)) quadrature.Add(k, integrand(static_cast<double>(k) * h, out));
  };
  State x = system.initial_state();
  IntegrationResult<Integrand::kSize> result;
  const long k_kick = kick.active() ? KickStep(kick.t, h) : -1;
  for (long k = 0; k < n; ++k) {
    const double t = static_cast<double>(k) * h;
    if (k == k_kick) x[kick.state] = Kicked(kick, x[kick.state]);
    if constexpr (kRecord) {
      if (k % stride == 0) {
        // Outputs at t_k come from the step's first stage; keep the state they belong to.
        const State x_k = x;
        const Outputs out = integrator.Step(t, h, x);
        add(k, out);
        (*sink)(BasicTrajectorySample<Outputs>{t, out,
                                               std::span<const double>(x_k.data(), x_k.size())});
      } else {
        add(k, integrator.Step(t, h, x));
      }
    } else {
      add(k, integrator.Step(t, h, x));
    }
    if (!internal::StateIsBounded(x, opt.divergence_bound)) {
      result.status = SimulationStatus::kDiverged;
      result.diverged_at = static_cast<double>(k + 1) * h;
      result.t_end = result.diverged_at;
      result.message = DivergenceMessage(opt.divergence_bound);
      result.stats = integrator.statistics();
      result.integrals.fill(std::numeric_limits<double>::quiet_NaN());
      return result;
    }
  }
  const Outputs last = system.Evaluate(static_cast<double>(n) * h, x, nullptr);
  add(n, last);
  if constexpr (kRecord) {
    if (n % stride == 0) {
      (*sink)(
          BasicTrajectorySample<Outputs>{static_cast<double>(n) * h, last, {x.data(), x.size()}});
    }
  }
  result.status = SimulationStatus::kOk;
  result.message = "ok";
  result.t_end = static_cast<double>(n) * h;
  result.integrals = quadrature.Result();
  result.stats = integrator.statistics();
  return result;
}

}  // namespace internal

// Precondition: opt.IsValid() and opt.dt on the grid of T and t_from; an active kick as
// internal::RunFixedStep requires.
template <template <class> class IntegratorT, class System, class Integrand>
IntegrationResult<Integrand::kSize> SimulateFixedStep(
    const System& system, const SimulationOptions& opt, const Integrand& integrand,
    const BasicRecording<OutputsOf<System>>* rec = nullptr, const TimedKick& kick = {}) {
  if (rec != nullptr && rec->sink) {
    const long stride = rec->every > 0 ? std::max(1L, std::lround(rec->every / opt.dt)) : 1;
    return internal::RunFixedStep<IntegratorT<System>, true>(system, opt, integrand, &rec->sink,
                                                             stride, kick);
  }
  return internal::RunFixedStep<IntegratorT<System>, false>(
      system, opt, integrand, static_cast<const decltype(rec->sink)*>(nullptr), 1, kick);
}

// Every grid point's sample to sink (a callable on BasicTrajectorySample<Outputs>), called
// directly so that a concrete sink inlines into the loop (solvers/loop/run_sample_tap.h).
template <template <class> class IntegratorT, class System, class Integrand, class Sink>
IntegrationResult<Integrand::kSize> SimulateFixedStepEverySample(const System& system,
                                                                 const SimulationOptions& opt,
                                                                 const Integrand& integrand,
                                                                 Sink& sink,
                                                                 const TimedKick& kick = {}) {
  return internal::RunFixedStep<IntegratorT<System>, true>(system, opt, integrand, &sink, 1, kick);
}

}  // namespace obsverify
