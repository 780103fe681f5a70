// The plant alone, driven by a held input (zero-order hold): docs/model.md §1.1 (or the rig, §1.7)
//   x1' = x2,  x2' = (u_held - th1 x2 - th2 tanh(vt x2) - mlg sin x1) / J,
// through the same Acceleration() as the closed loop, so no second copy of the equations.
// The sampled-data mode integrates it between controller samples; rig replay integrates a rig
// plant driven by a recorded duty the same way. Odeint signature sys(x, dxdt, t), plus
// Evaluate() -> LoopOutputs (e1 against the reference, u the held input) for the metrics.
#pragma once

#include <array>
#include <cmath>

#include "models/loop_outputs.h"
#include "models/plant.h"
#include "models/reference.h"

namespace obsverify {

class HeldInputPlant {
 public:
  static constexpr int kSize = 2;
  using State = std::array<double, kSize>;

  HeldInputPlant(const PlantParams& plant, const Reference& reference, const State& x0)
      : plant_(plant), reference_(reference), x0_(x0) {}

  // The input applied from now on (until the next call): a zero-order hold.
  void set_input(double u) { u_ = u; }
  double input() const { return u_; }

  const PlantParams& plant() const { return plant_; }
  const State& initial_state() const { return x0_; }

  LoopOutputs Evaluate(double t, const State& x, State* dxdt) const {
    const double sin_x1 = std::sin(x[0]);
    if (dxdt != nullptr) {
      (*dxdt)[0] = x[1];
      (*dxdt)[1] = Acceleration(plant_, sin_x1, x[1], u_, plant_.th1, plant_.th2);
    }
    LoopOutputs out;
    out.e1 = x[0] - reference_.At(t).xd;
    out.u = out.u_raw = u_;
    out.v = x[1];
    return out;
  }
  // Derivatives only (what an integrator calls): no reference evaluation.
  void operator()(const State& x, State& dxdt, double /*t*/) const {
    dxdt[0] = x[1];
    dxdt[1] = Acceleration(plant_, std::sin(x[0]), x[1], u_, plant_.th1, plant_.th2);
  }

 private:
  PlantParams plant_;
  Reference reference_;
  State x0_;
  double u_ = 0;
};

}  // namespace obsverify
