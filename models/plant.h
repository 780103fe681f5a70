// Plant models of docs/model.md §1.1 (pendulum, paper eq. plant) and §1.7 (hardware rig, paper eq.
// hw_plant). Both are the same second-order structure
//   J q'' + a1 q' + a2 tanh(vt q') + mlg sin(q) = u,   |u| <= u_max,
// so one parameter struct serves both; the rig has mlg = 0 and a duty limit of 1.
#pragma once

#include <cmath>

#include "models/exact_tails.h"
#include "models/rig_parameters.h"

namespace obsverify {

struct PlantParams {
  double J = 0.7013;     // inertia
  double th1 = 5.317;    // viscous friction (b on the rig)
  double th2 = 11.6403;  // Coulomb friction (c on the rig)
  double mlg = 14.11;    // gravity torque amplitude (0 on the rig)
  double vt = 330;       // tanh sharpness (vartheta)
  double u_max = 200;    // actuator saturation

  // Paper Table 1 parameters of the pendular device (tracking experiment, vt = 330).
  static constexpr PlantParams Pendulum() { return {}; }
  // Identified Pololu 37D rig (paper section "Experimental validation"), u = duty.
  static constexpr PlantParams Rig() {
    return {kPaperRig.J, kPaperRig.b, kPaperRig.c, 0.0, kPaperRig.vt, kPaperRig.u_max};
  }
};

// q'' of eq. (plant) with friction parameters (a1, a2): the plant uses the true (th1, th2),
// the observers their estimate. Both call this one function so that, with an exact prior and
// an exact start, the STA observer reproduces the plant bit for bit (docs/model.md §1.4).
// sin(q) and tanh(vt q') are passed in because the closed loop needs them more than once per
// evaluation (plant, observer, control law) and the compiler may not merge libm calls.
inline double Acceleration(const PlantParams& p, double sin_q, double qdot, double tanh_vt_qdot,
                           double u, double a1, double a2) {
  return (u - a1 * qdot - a2 * tanh_vt_qdot - p.mlg * sin_q) / p.J;
}
inline double Acceleration(const PlantParams& p, double sin_q, double qdot, double u, double a1,
                           double a2) {
  return Acceleration(p, sin_q, qdot, Tanh(p.vt * qdot), u, a1, a2);
}

inline double Saturate(double u, double u_max) {
  return u > u_max ? u_max : (u < -u_max ? -u_max : u);
}

}  // namespace obsverify
