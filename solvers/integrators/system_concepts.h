// What a system must provide for each solver family. Every solver in solvers/ is a template on
// a System; ClosedLoop<Observer> (models/closed_loop.h) satisfies all of these concepts, and so
// can a test model or a rig plant driven by a recorded input.
//
//   SimulableSystem: State (std::array<double, kSize>), kSize, initial_state(),
//     Evaluate(t, x, State* dxdt) -> outputs of any type (dxdt may be null: outputs only);
//     the outputs feed the caller's integrand (solvers/integrators/integrand.h) and the recording.
//     LoopOutputs for the closed loop. Enough for the fixed-step solvers, dopri5, cash-karp54
//     and CVODE without events.
//   LinearizableSystem: a free function Linearize(system, [mode,] t, x, Linearization<kSize>*)
//     found by argument-dependent lookup (models/closed_loop_jacobian.h). Needed by rosenbrock4;
//     CVODE uses it when present (otherwise its difference-quotient Jacobian).
//   HybridSystem: switching surfaces (models/switching_mode.h): Mode, kNumWitnesses,
//     EvaluateInMode(), CalcWitnesses(), ModeAt(), ModeAfterWitness(), ModeHolds(). CVODE then
//     locates every switching and restarts on the new side.
//   SlidingSystem: a HybridSystem whose Mode has a `sliding` flag and which offers the
//     Filippov sliding-set interface (SlidingResidual, SlidingAdmissible, EquivalentSigma,
//     NextExcursion, SurfaceScale, ProjectOntoSlidingSet, HasSwitchingSurface).
#pragma once

#include <concepts>
#include <span>
#include <utility>

#include "models/linearization.h"
#include "models/loop_outputs.h"

namespace obsverify {

template <class S>
concept SimulableSystem = requires(const S& s, double t, const typename S::State& x,
                                   typename S::State* dxdt) {
  { S::kSize } -> std::convertible_to<int>;
  { s.initial_state() } -> std::convertible_to<typename S::State>;
  s.Evaluate(t, x, dxdt);
};

// What Evaluate() returns.
template <class S>
using OutputsOf = decltype(std::declval<const S&>().Evaluate(
    0.0, std::declval<const typename S::State&>(), static_cast<typename S::State*>(nullptr)));

template <class S>
concept HybridSystem = SimulableSystem<S> &&
    requires(const S& s, const typename S::Mode& m, double t, const typename S::State& x,
             typename S::State* dxdt, std::span<double, S::kNumWitnesses> g, int slot) {
  { s.EvaluateInMode(m, t, x, dxdt) } -> std::same_as<OutputsOf<S>>;
  s.CalcWitnesses(m, t, x, g);
  { s.ModeAt(t, x) } -> std::same_as<typename S::Mode>;
  { s.ModeAfterWitness(m, slot, 1) } -> std::same_as<typename S::Mode>;
  { s.ModeHolds(m, t, x) } -> std::same_as<bool>;
};

template <class S>
concept SlidingSystem = HybridSystem<S> &&
    requires(const S& s, typename S::Mode m, double t, typename S::State x) {
  { m.sliding } -> std::convertible_to<bool>;
  { s.HasSwitchingSurface() } -> std::same_as<bool>;
  { s.SlidingResidual(x) } -> std::same_as<double>;
  { s.SlidingAdmissible(t, x) } -> std::same_as<bool>;
  { s.EquivalentSigma(t, x) } -> std::same_as<double>;
  { s.NextExcursion(t, x) } -> std::same_as<double>;
  { s.SurfaceScale(x) } -> std::same_as<double>;
  s.ProjectOntoSlidingSet(&x);
};

// Linearize() with a mode (hybrid systems: the Jacobian of the held piece) or without.
template <class S>
concept LinearizableHybrid = HybridSystem<S> &&
    requires(const S& s, const typename S::Mode& m, double t, const typename S::State& x,
             Linearization<S::kSize>* lin) {
  Linearize(s, m, t, x, lin);
};
template <class S>
concept LinearizablePlain = requires(const S& s, double t, const typename S::State& x,
                                     Linearization<S::kSize>* lin) {
  Linearize(s, t, x, lin);
};
template <class S>
concept LinearizableSystem = LinearizableHybrid<S> || LinearizablePlain<S>;

// The Jacobian of the free right-hand side at (t, x): for a hybrid system that of the mode
// the point is in.
template <LinearizableSystem S>
void LinearizeFree(const S& s, double t, const typename S::State& x, Linearization<S::kSize>* lin) {
  if constexpr (LinearizableHybrid<S>) {
    Linearize(s, s.ModeAt(t, x), t, x, lin);
  } else {
    Linearize(s, t, x, lin);
  }
}

}  // namespace obsverify
