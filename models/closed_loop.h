// The closed loop of DESIGN §1: plant + observer + certainty-equivalent law + saturation, as
// ONE right-hand side that every solver uses. State x = (x1, x2, z), z the observer's states.
//
// Following Boost.Odeint, the loop is callable as sys(x, dxdt, t); following Drake, the
// derivative computation (CalcTimeDerivatives) is separate from the outputs the metrics need,
// and the switching surfaces are declared as witness functions for event-locating solvers.
#pragma once

#include <array>
#include <cmath>
#include <span>

#include "models/control_law.h"
#include "models/plant.h"
#include "models/reference.h"

namespace obsverify {

// What the metrics and reports need at one instant.
struct LoopOutputs {
  double e1 = 0;     // tracking error x1 - xd
  double u = 0;      // applied (saturated) input
  double u_raw = 0;  // unsaturated law, the saturation witness
  double v = 0;      // velocity estimate used by the controller
};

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
  const Observer& observer() const { return observer_; }
  const State& initial_state() const { return x0_; }

  // Outputs at (t, x); when dxdt is non-null also the time derivatives, sharing the work
  // (reference, estimate and u are computed once). This is the only model call per Euler step.
  LoopOutputs Evaluate(double t, const State& x, State* dxdt) const {
    const double x1 = x[0], x2 = x[1];
    const std::span<const double, kObserverStates> z(x.data() + 2, kObserverStates);
    const ReferenceSample r = reference_.At(t);
    const double sin_x1 = std::sin(x1);
    const ObserverEstimate est = observer_.Estimate(x1, z);
    LoopOutputs out;
    out.e1 = x1 - r.xd;
    out.u_raw = CertaintyEquivalentControl(plant_, gains_, x1, sin_x1, est, r);
    out.u = Saturate(out.u_raw, plant_.u_max);
    out.v = est.v;
    if (dxdt != nullptr) {
      State& d = *dxdt;
      d[0] = x2;
      d[1] = Acceleration(plant_, sin_x1, x2, out.u, plant_.th1, plant_.th2);
      observer_.Derivatives(x1, sin_x1, out.u, z, est,
                            std::span<double, kObserverStates>(d.data() + 2, kObserverStates));
    }
    return out;
  }

  void CalcTimeDerivatives(double t, const State& x, State* dxdt) const { Evaluate(t, x, dxdt); }
  LoopOutputs CalcOutputs(double t, const State& x) const { return Evaluate(t, x, nullptr); }

  // Boost.Odeint system signature.
  void operator()(const State& x, State& dxdt, double t) const { Evaluate(t, x, &dxdt); }

 private:
  PlantParams plant_;
  ControlGains gains_;
  Reference reference_;
  Observer observer_;
  State x0_;
};

}  // namespace obsverify
