// Sampled-data simulation (docs/model.md §2): the observer and the controller run at period h
// exactly as on hardware — at t_k = k h they read x1(t_k), compute u_k from their state, and take
// one explicit Euler step of their own states with u_k (a discrete-time observer such as the
// implicit STA takes its own step instead, with x1(t_{k+1}) from the plant) — while u_k is held
// (zero-order hold) and the plant is integrated accurately over [t_k, t_{k+1}] with a plant solver
// (solvers/integrators/system_advancer.h; cvode-bdf by default, or dopri5).
//
// Compared with "Euler at h" on the whole loop, the controller is discretised identically and
// only the plant is not: sampled - euler isolates the plant-discretisation error, and
// sampled - (continuous reference) the controller-discretisation error.
//
// The integrand (the paper's metrics: solvers/integrators/integrand.h) is integrated exactly along
// the sampled-data loop's continuous signals: quadratures of e1(t)^2 and t|e1(t)| along the plant
// trajectory and of the held u^2 (so ISC = h sum u_k^2), over [t_from, T] (t_from on the
// grid).
//
// The loop must be laid out as ClosedLoop is: state (x1, x2, controller states...), and offer
// plant() and reference(); the controller's right-hand side is the loop's own Evaluate() at
// (t_k, x_k), of which only the controller rows are used, so there is no second copy of the
// observer or the control law.
#pragma once

#include <fmt/format.h>

#include <cmath>
#include <concepts>
#include <span>

#include "models/held_input_plant.h"
#include "models/timed_kick.h"
#include "solvers/integrators/discrete_observer_euler.h"
#include "solvers/integrators/metric_quadrature.h"
#include "solvers/integrators/run_outcome.h"
#include "solvers/integrators/system_advancer.h"
#include "solvers/integrators/system_concepts.h"
#include "solvers/simulation_options.h"

namespace obsverify {

template <class S>
concept SampledDataLoop = SimulableSystem<S> && std::same_as<OutputsOf<S>, LoopOutputs> &&
                          (S::kSize > 2) &&
                          requires(const S& s) {
  { s.plant() } -> std::convertible_to<PlantParams>;
  { s.reference() } -> std::convertible_to<Reference>;
};

// Precondition: opt.IsValid() (dt on the grid of T and t_from; plant_solver an advance
// solver). The integrand sees the held-input plant's outputs (e1 along the plant
// trajectory, u the held input). An active kick (models/timed_kick.h) is applied at its grid
// step before that sample, to the plant's integrated state too when it kicks x1 or x2;
// precondition as for internal::RunFixedStep.
template <SampledDataLoop System, IntegrandOf<LoopOutputs> Integrand>
IntegrationResult<Integrand::kSize> SimulateSampled(const System& loop,
                                                    const SimulationOptions& opt,
                                                    const Integrand& integrand,
                                                    const Recording* rec = nullptr,
                                                    const TimedKick& kick = {}) {
  constexpr int kQ = Integrand::kSize;
  using Augmented = QuadratureAugmented<HeldInputPlant, Integrand>;
  using State = typename System::State;
  const double h = opt.dt;
  const long n = GridSteps(opt.T, h);
  const long k0 = GridSteps(opt.t_from, h);
  long stride = 1;
  const bool recording = rec != nullptr && rec->sink;
  if (recording && rec->every > 0) stride = std::max(1L, std::lround(rec->every / h));

  State x = loop.initial_state();
  HeldInputPlant plant(loop.plant(), loop.reference(), {x[0], x[1]});
  Augmented augmented(plant, integrand, nullptr);
  SystemAdvancer<Augmented> advancer(
      augmented,
      {.solver = opt.plant_solver, .rtol = opt.rtol, .atol = opt.atol, .max_steps = opt.max_steps});
  typename Augmented::State xp = augmented.Augment({x[0], x[1]});
  SolverStatistics controller;

  auto stats = [&] {
    SolverStatistics s = advancer.statistics();
    s.steps = controller.steps;  // one per sample, as for the fixed-step solvers
    s.rhs_evals += controller.rhs_evals;
    return s;
  };
  const long k_kick = kick.active() ? KickStep(kick.t, h) : -1;
  for (long k = 0; k < n; ++k) {
    const double t = static_cast<double>(k) * h;
    if (k == k_kick) {
      x[kick.state] = Kicked(kick, x[kick.state]);
      if (kick.state < 2) xp[kick.state] = x[kick.state];
    }
    // Controller and observer at t_k: u_k and one Euler step of their states.
    State d;
    const LoopOutputs out = loop.Evaluate(t, x, &d);
    ++controller.steps;
    ++controller.rhs_evals;
    if (recording && k % stride == 0)
      rec->sink({t, out, std::span<const double>(x.data(), x.size())});
    if constexpr (!DiscreteObserverLoop<System>) {
      for (int i = 2; i < System::kSize; ++i) x[i] += h * d[i];
    }
    // Plant under the held u_k over [t_k, t_{k+1}].
    plant.set_input(out.u);
    augmented.set_accumulating(k >= k0);
    if (!advancer.Advance(xp, t, static_cast<double>(k + 1) * h)) {
      return internal::EndFailed<kQ>(t, "plant solver: " + advancer.error(), stats());
    }
    // A discrete-time observer (the implicit STA, docs/model.md §1.5) needs x1 at the next
    // sample: the accurately integrated one, which is what the rig would measure there.
    if constexpr (DiscreteObserverLoop<System>) loop.ObserverStep(h, x, out.u, xp[0], x.data() + 2);
    x[0] = xp[0];
    x[1] = xp[1];
    if (!internal::Bounded(x, System::kSize, opt.divergence_bound)) {
      return internal::EndDiverged<kQ>(static_cast<double>(k + 1) * h, opt.divergence_bound,
                                       stats());
    }
  }
  const double tn = static_cast<double>(n) * h;
  if (recording && n % stride == 0) {
    rec->sink({tn, loop.Evaluate(tn, x, nullptr), std::span<const double>(x.data(), x.size())});
  }
  return internal::EndOk<kQ>(tn, Augmented::Quadratures(xp), stats());
}

}  // namespace obsverify
