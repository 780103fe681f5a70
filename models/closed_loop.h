// The closed loop of docs/model.md §1: plant + observer + certainty-equivalent law + saturation, as
// ONE right-hand side that every solver uses. State x = (x1, x2, z), z the observer's states.
//
// Following Boost.Odeint, the loop is callable as sys(x, dxdt, t); following Drake, the
// derivative computation (CalcTimeDerivatives) is separate from the outputs the metrics need,
// and the switching surfaces are declared as witness functions for event-locating solvers
// (models/switching_mode.h): Evaluate() is the free right-hand side, EvaluateInMode() the same
// equations with the branches held.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <span>

#include "models/control_law.h"
#include "models/loop_outputs.h"
#include "models/plant.h"
#include "models/reference.h"
#include "models/switching_mode.h"

namespace obsverify {

template <class Observer>
class ClosedLoop {
 public:
  static constexpr int kObserverStates = Observer::kStates;
  static constexpr int kSize = 2 + Observer::kStates;
  using State = std::array<double, kSize>;
  using ObserverType = Observer;

  ClosedLoop(const PlantParams& plant, const ControlGains& gains, const Reference& reference,
             const Observer& observer, const State& x0)
      : plant_(plant), gains_(gains), reference_(reference), observer_(observer), x0_(x0) {}

  const PlantParams& plant() const { return plant_; }
  const ControlGains& gains() const { return gains_; }
  const Reference& reference() const { return reference_; }
  // The same loop with another reference object (a table of its samples, or the evaluation
  // without the skip for a benchmark; models/reference.h): the same function of t.
  void set_reference(const Reference& reference) { reference_ = reference; }
  const Observer& observer() const { return observer_; }
  const State& initial_state() const { return x0_; }

  // Outputs at (t, x); when dxdt is non-null also the time derivatives, sharing the work
  // (reference, estimate and u are computed once). This is the only model call per Euler step.
  LoopOutputs Evaluate(double t, const State& x, State* dxdt) const {
    return EvaluateImpl<false>(SwitchingMode{}, t, x, dxdt);
  }

  // ----- Switching surfaces (models/switching_mode.h) -----
  using Mode = SwitchingMode;
  static constexpr int kNumWitnesses = 2 + Observer::kWitnesses;

  // The right-hand side with the branches of `mode` held: saturation at its mode's piece
  // (u = u_raw unclamped in mode 0), sign(eo) at mode.branch, and on the sliding set the
  // Filippov dynamics. Equal to Evaluate() wherever the mode is the one ModeAt() reports.
  LoopOutputs EvaluateInMode(const Mode& mode, double t, const State& x, State* dxdt) const {
    return EvaluateImpl<true>(mode, t, x, dxdt);
  }

  // Whether the observer has a discontinuous right-hand side (the sign STA).
  bool HasSwitchingSurface() const {
    if constexpr (Observer::kWitnesses > 0) {
      return observer_.HasSwitchingSurface();
    } else {
      return false;
    }
  }

  void CalcWitnesses(const Mode& mode, double t, const State& x,
                     std::span<double, kNumWitnesses> g) const {
    const LoopOutputs out = EvaluateImpl<true>(mode, t, x, nullptr);
    g[kWitnessSaturationHigh] = out.u_raw - plant_.u_max;
    g[kWitnessSaturationLow] = out.u_raw + plant_.u_max;
    if constexpr (Observer::kWitnesses > 0) {
      if (!observer_.HasSwitchingSurface()) {
        g[kWitnessSurface] = g[kWitnessSlidingLow] = 1.0;  // inactive
      } else if (mode.sliding) {
        const double s = EquivalentSigmaAt(x, out.u);
        g[kWitnessSurface] = 1.0 - s;
        g[kWitnessSlidingLow] = 1.0 + s;
      } else {
        g[kWitnessSurface] = OutputError(x);
        g[kWitnessSlidingLow] = 1.0;
      }
    }
  }

  // The mode the free right-hand side is in at (t, x). On the surface eo = 0 the branch is the
  // side eo moves to (the sign of eo' = e2 = xh2 - x2 there); on the second-order sliding set
  // (eo = 0 and e2 = 0) it is 0 and the solver decides with SlidingAdmissible(). The mode
  // returned is never `sliding`: entering sliding is the solver's decision.
  Mode ModeAt(double t, const State& x) const {
    const LoopOutputs out = EvaluateImpl<false>(Mode{}, t, x, nullptr);
    Mode m;
    m.saturation = out.u_raw > plant_.u_max ? 1 : (out.u_raw < -plant_.u_max ? -1 : 0);
    if constexpr (Observer::kWitnesses > 0) {
      if (observer_.HasSwitchingSurface()) {
        const double eo = OutputError(x);
        const double side = eo != 0.0 ? eo : SlidingResidual(x);
        m.branch = (side > 0.0) - (side < 0.0);
      }
    }
    return m;
  }

  // The mode on the new side after witness `slot` crossed zero in `direction` (+1 rising,
  // -1 falling) while in `mode`.
  Mode ModeAfterWitness(Mode mode, int slot, int direction) const {
    switch (slot) {
      case kWitnessSaturationHigh:
        mode.saturation = direction > 0 ? 1 : 0;
        break;
      case kWitnessSaturationLow:
        mode.saturation = direction < 0 ? -1 : 0;
        break;
      case kWitnessSurface:
        if (mode.sliding) {
          mode.sliding = false;  // sigma_eq reached +1: the injection saturates high
          mode.branch = 1;
        } else {
          mode.branch = direction > 0 ? 1 : -1;
        }
        break;
      case kWitnessSlidingLow:
        if (mode.sliding) {
          mode.sliding = false;  // sigma_eq reached -1
          mode.branch = -1;
        }
        break;
      default:
        break;
    }
    return mode;
  }

  // Whether the held `mode` is still the piece the free right-hand side uses at (t, x).
  // The witnesses catch every crossing, but a witness that is exactly 0 where a solver
  // restarts is inactive until it moves (CVODE's rule), so a departure from a surface to the
  // side opposite the held branch is caught here. On the sliding set only the witnesses
  // decide.
  bool ModeHolds(const Mode& mode, double t, const State& x) const {
    if (mode.sliding) return true;
    const Mode m = ModeAt(t, x);
    return m.saturation == mode.saturation && (m.branch == 0 || m.branch == mode.branch);
  }

  // ----- Second-order sliding of the sign STA (Filippov) -----
  // e2 = xh2 - x2 (eo' on eo = 0); the sliding set is eo = 0, e2 = 0.
  double SlidingResidual(const State& x) const requires(Observer::kWitnesses > 0) {
    return x[3] - x[1];
  }
  // sigma_eq at (t, x): the injection that keeps e2' = 0 (StaObserver::EquivalentSigma).
  double EquivalentSigma(double t, const State& x) const requires(Observer::kWitnesses > 0) {
    const LoopOutputs out = EvaluateImpl<false>(Mode{}, t, x, nullptr);
    return EquivalentSigmaAt(x, out.u);
  }
  // Sliding is possible where the injection needed is within its bound.
  bool SlidingAdmissible(double t, const State& x) const requires(Observer::kWitnesses > 0) {
    return observer_.HasSwitchingSurface() && std::abs(EquivalentSigma(t, x)) < 1.0;
  }
  // Zeno geometry, for a solver deciding when the crossings of eo = 0 become too small to
  // resolve. After a crossing with eo' = e2, the injection decelerates e2 at
  // kis (1 - sign(e2) sigma_eq), so |eo| reaches at most
  //   e2^2 / (2 kis (1 - sign(e2) sigma_eq))
  // before the next crossing (the square-root term only shortens the bounce). Infinite where
  // the injection cannot turn e2 around (no sliding).
  double NextExcursion(double t, const State& x) const requires(Observer::kWitnesses > 0) {
    const double e2 = SlidingResidual(x);
    const double s = EquivalentSigma(t, x);
    const double decel = observer_.kis() * (1.0 - (e2 >= 0 ? s : -s));
    return decel > 0 ? e2 * e2 / (2.0 * decel) : std::numeric_limits<double>::infinity();
  }
  // The magnitude eo = xh1 - x1 is computed from: a solver resolves eo only to about
  // atol + rtol * SurfaceScale(x).
  double SurfaceScale(const State& x) const requires(Observer::kWitnesses > 0) {
    return std::max(std::abs(x[0]), std::abs(x[2]));
  }
  // Puts the observer on the sliding set: xh = x (the plant is the physical system and is left
  // untouched). The jump is |eo|, |e2|, of the order of the solver's tolerance when the
  // solver calls this at an accumulation of roots.
  void ProjectOntoSlidingSet(State* x) const requires(Observer::kWitnesses > 0) {
    (*x)[2] = (*x)[0];
    (*x)[3] = (*x)[1];
  }

  void CalcTimeDerivatives(double t, const State& x, State* dxdt) const { Evaluate(t, x, dxdt); }
  LoopOutputs CalcOutputs(double t, const State& x) const { return Evaluate(t, x, nullptr); }

  // Boost.Odeint system signature.
  void operator()(const State& x, State& dxdt, double t) const { Evaluate(t, x, &dxdt); }

 private:
  // One body for the free and the held right-hand side; kHeld is a template parameter so the
  // Euler hot loop (kHeld = false) carries no mode branches.
  template <bool kHeld>
  LoopOutputs EvaluateImpl(const Mode& mode, double t, const State& x, State* dxdt) const {
    const double x1 = x[0], x2 = x[1];
    const std::span<const double, kObserverStates> z(x.data() + 2, kObserverStates);
    const ReferenceSample r = reference_.At(t);
    const double sin_x1 = std::sin(x1);
    const ObserverEstimate est = observer_.Estimate(x1, z);
    LoopOutputs out;
    out.e1 = x1 - r.xd;
    out.u_raw = CertaintyEquivalentControl(plant_, gains_, x1, sin_x1, est, r);
    if constexpr (kHeld) {
      out.u = mode.saturation == 0 ? out.u_raw : mode.saturation * plant_.u_max;
    } else {
      out.u = Saturate(out.u_raw, plant_.u_max);
    }
    out.v = est.v;
    if (dxdt != nullptr) {
      State& d = *dxdt;
      d[0] = x2;
      d[1] = Acceleration(plant_, sin_x1, x2, out.u, plant_.th1, plant_.th2);
      const std::span<double, kObserverStates> dz(d.data() + 2, kObserverStates);
      if constexpr (kHeld && Observer::kWitnesses > 0) {
        if (!observer_.HasSwitchingSurface()) {
          observer_.Derivatives(x1, sin_x1, out.u, z, est, dz);
        } else if (mode.sliding) {
          // Filippov sliding dynamics on eo = 0, e2 = 0: xh moves with x, i.e. the injection
          // takes its equivalent value. Copying the plant's derivatives makes eo and e2 exact
          // linear invariants of any linear multistep or Runge–Kutta method.
          dz[0] = d[0];
          dz[1] = d[1];
        } else {
          observer_.DerivativesWithSigma(x1, sin_x1, out.u, z, est, mode.branch, dz);
        }
      } else {
        observer_.Derivatives(x1, sin_x1, out.u, z, est, dz);
      }
    }
    return out;
  }

  double OutputError(const State& x) const requires(Observer::kWitnesses > 0) {
    return observer_.OutputError(
        x[0], std::span<const double, kObserverStates>(x.data() + 2, kObserverStates));
  }
  double EquivalentSigmaAt(const State& x, double u) const requires(Observer::kWitnesses > 0) {
    return observer_.EquivalentSigma(
        std::sin(x[0]), u, x[1],
        std::span<const double, kObserverStates>(x.data() + 2, kObserverStates));
  }

  PlantParams plant_;
  ControlGains gains_;
  Reference reference_;
  Observer observer_;
  State x0_;
};

}  // namespace obsverify

// The loop's analytic Jacobian goes with the loop. The solvers find Linearize() by
// argument-dependent lookup and use it where it is declared (solvers/integrators/system_concepts.h,
// LinearizableSystem), so a solver template instantiated for a ClosedLoop must see it in every
// translation unit: otherwise two instantiations of the same function differ, and the linker
// keeps one of them, arbitrarily (obsverify-bench's CVODE ran difference quotients under
// jacobian = analytic because one of its own files instantiated the solver without this header).
// At the end: models/closed_loop_jacobian.h needs ClosedLoop complete.
#include "models/closed_loop_jacobian.h"  // IWYU pragma: export
