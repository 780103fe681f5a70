// The rig as it is, not as the tanh model of docs/model.md §1.7 says: the "truth" the rig-log
// synthesiser integrates. The paper attributes the 34% Phase B discrepancy to effects the model
//   J q'' + b q' + c tanh(vt q') = u
// does not hold (paper section "Identification"); this plant has them:
//
//   motor side (encoder, rotor inertia reflected to the output, all Coulomb friction):
//     Jm wm' = u + d - bm wm - F(wm) - tau
//   load side (output shaft and last gear stage, viscous friction only):
//     Jl wl' = tau - bl wl
//   gearbox with backlash (dead zone of total width 2 delta, Nordin & Gutman):
//     dq = qm - ql,  tau = k (dq - delta sign dq) + d_g (wm - wl)   if |dq| > delta, else 0
//   Coulomb friction with direction asymmetry and a Stribeck peak:
//     c+/- = c (1 +/- a/2)          so that c = (c+ + c-)/2 and (c+ - c-)/c = a
//     F(w) = [c_dir + (s - 1) c_dir exp(-(w/vs)^2)] tanh(w / vf)
//
// with Jm + Jl = J and bm + bl = b, so that at steady velocity (engaged gear, Stribeck term
// vanished) u = b |w| + c_dir exactly as in the paper's Phase A fit. The input u is the duty
// after saturation, held over each sample; d is a disturbance held like u.
//
// With load_inertia_fraction = 0 the gear is rigid and the load states follow the motor; with
// in addition a = 0, s = 1 and vf = 1/vt the plant IS the tanh model (Ideal()).
#pragma once

#include <array>
#include <cmath>
#include <numbers>

#include "models/rig_parameters.h"

namespace obsverify {

struct RigPlantParams {
  // The parameters the tanh model identifies (models/rig_parameters.h).
  double J = kPaperRig.J;
  double b = kPaperRig.b;
  double c = kPaperRig.c;
  // What the tanh model does not hold.
  double coulomb_asymmetry = 0.106;  // a = (c+ - c-)/c, paper: 10.6%
  double stribeck_ratio = 1.4;       // s = static / Coulomb friction (1 = no Stribeck peak)
  double stribeck_velocity = 0.1;    // vs, rad/s
  double friction_velocity = 0.005;  // vf: smoothing of sign(w) in the true friction, rad/s
  double backlash = 1.0 * std::numbers::pi / 180.0;  // total play 2 delta at the output, rad
  double load_inertia_fraction = 0.1;                // Jl / J (0 = rigid gear)
  double load_viscous_fraction = 0.1;                // bl / b
  double gear_resonance_hz = 80;  // engaged two-mass resonance sqrt(k (1/Jm + 1/Jl)) / 2 pi
  double gear_damping_ratio = 0.1;

  // The tanh model itself, sharpness vt: rigid, symmetric, no Stribeck peak.
  static RigPlantParams Ideal(double J, double b, double c, double vt) {
    RigPlantParams p;
    p.J = J;
    p.b = b;
    p.c = c;
    p.coulomb_asymmetry = 0;
    p.stribeck_ratio = 1;
    p.friction_velocity = 1.0 / vt;
    p.backlash = 0;
    p.load_inertia_fraction = 0;
    p.load_viscous_fraction = 0;
    return p;
  }

  bool rigid() const { return load_inertia_fraction == 0; }
};

// Odeint-signature system, state (qm, wm, ql, wl); the input and disturbance are held
// (set_input) over each sample interval, as a zero-order hold does on the rig.
class RigPlant {
 public:
  static constexpr int kSize = 4;
  using State = std::array<double, kSize>;

  explicit RigPlant(const RigPlantParams& p)
      : p_(p),
        jm_(p.J * (1.0 - p.load_inertia_fraction)),
        jl_(p.J * p.load_inertia_fraction),
        bm_(p.b * (1.0 - p.load_viscous_fraction)),
        bl_(p.b * p.load_viscous_fraction),
        delta_(0.5 * p.backlash) {
    if (!p.rigid()) {
      // Engaged two-mass mode: omega^2 = k (1/Jm + 1/Jl) = k / J_eff.
      const double j_eff = jm_ * jl_ / (jm_ + jl_);
      const double omega = 2.0 * std::numbers::pi * p.gear_resonance_hz;
      k_ = omega * omega * j_eff;
      d_ = 2.0 * p.gear_damping_ratio * std::sqrt(k_ * j_eff);
    }
  }

  const RigPlantParams& params() const { return p_; }
  void set_input(double u, double disturbance = 0) {
    u_ = u;
    disturbance_ = disturbance;
  }

  // Coulomb + Stribeck friction on the motor side, F(w) above.
  double Friction(double w) const {
    const double c_dir = p_.c * (1.0 + (w >= 0 ? 0.5 : -0.5) * p_.coulomb_asymmetry);
    const double x = w / p_.stribeck_velocity;
    const double level = c_dir * (1.0 + (p_.stribeck_ratio - 1.0) * std::exp(-x * x));
    return level * std::tanh(w / p_.friction_velocity);
  }

  // Torque transmitted through the gear (zero inside the backlash gap).
  double GearTorque(const State& x) const {
    const double dq = x[0] - x[2];
    if (std::abs(dq) <= delta_) return 0.0;
    return k_ * (dq - std::copysign(delta_, dq)) + d_ * (x[1] - x[3]);
  }

  void operator()(const State& x, State& dxdt, double /*t*/) const {
    const double drive = u_ + disturbance_ - Friction(x[1]);
    if (p_.rigid()) {
      const double a = (drive - p_.b * x[1]) / p_.J;
      dxdt = {x[1], a, x[1], a};
      return;
    }
    const double tau = GearTorque(x);
    dxdt[0] = x[1];
    dxdt[1] = (drive - bm_ * x[1] - tau) / jm_;
    dxdt[2] = x[3];
    dxdt[3] = (tau - bl_ * x[3]) / jl_;
  }

  // At rest with the load anywhere inside the gap, offset in [-1, 1] of the half-play.
  State RestState(double q0, double gap_offset) const {
    return {q0, 0.0, q0 - gap_offset * delta_, 0.0};
  }

 private:
  RigPlantParams p_;
  double jm_, jl_, bm_, bl_, delta_;
  double k_ = 0, d_ = 0;
  double u_ = 0, disturbance_ = 0;
};

}  // namespace obsverify
