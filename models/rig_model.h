// The identified rig model of DESIGN §1.6 (paper eq. hw_plant) as an odeint-signature system
// under a held input:
//   q' = w,  J w' = u - b w - c tanh(vt w),   u held over each sample interval.
// Replay integrates it through the recorded duty with every solver; identification integrates
// it once to report how well the fitted model reproduces the log. Same Acceleration() as the
// closed loop, so the two can never drift apart.
#pragma once

#include <array>
#include <cmath>

#include "models/plant.h"

namespace obsverify {

class HeldInputRigModel {
 public:
  static constexpr int kSize = 2;
  using State = std::array<double, kSize>;

  // p.th1 = b, p.th2 = c, p.mlg = 0 for the rig (PlantParams::Rig()).
  explicit HeldInputRigModel(const PlantParams& p) : p_(p) {}

  const PlantParams& params() const { return p_; }
  void set_input(double u) { u_ = u; }
  double input() const { return u_; }

  void operator()(const State& x, State& dxdt, double /*t*/) const {
    dxdt[0] = x[1];
    dxdt[1] = Acceleration(p_, std::sin(x[0]), x[1], u_, p_.th1, p_.th2);  // mlg = 0 on the rig
  }

 private:
  PlantParams p_;
  double u_ = 0;
};

}  // namespace obsverify
