// Pole analysis of the nominal tracking-error dynamics, paper eq. (errdyn) with eps = 0:
//   e1'' + kv e1' + kp e1 = 0,   e1(0) = -0.3, e1'(0) = 2.1   (paper eq. ic),
// and the explicit-Euler stability limits (docs/model.md §3).
#pragma once

#include <complex>
#include <optional>
#include <string>

#include "models/plant.h"

namespace obsverify {

struct PoleAnalysis {
  std::complex<double> p1;  // slow (dominant) root of s^2 + kv s + kp
  std::complex<double> p2;  // fast root
  bool real = true;
  double zeta = 0;     // kv / (2 sqrt(kp))
  double omega_n = 0;  // sqrt(kp)
  double spread = 1;   // |p2| / |p1|
  // ISE of the nominal response. Paper eq. (isenom) from the modal amplitudes C1, C2 of
  // e1 = C1 e^{p1 t} + C2 e^{p2 t} (distinct real poles only) ...
  std::optional<double> ise_nom_modal;
  double c1 = 0, c2 = 0;
  // ... and the general closed form x0' P x0 with A'P + PA = -diag(1, 0), valid for every
  // stable pair: ISE = e0^2 (1/(2kv) + kv/(2kp)) + e0 de0 / kp + de0^2 / (2 kp kv).
  double ise_nom = 0;
  double ise_dominant = 0;  // e1(0)^2 / (2 |p1|), the dominant-pole shortcut
  // Explicit Euler is stable for a pole p when |1 + h p| < 1: h < -2 Re p / |p|^2.
  double euler_h_max_p1 = 0;
  double euler_h_max_p2 = 0;
  double friction_stiffness = 0;  // th2 vt / J, the tanh term's linearised rate at q' = 0
  double euler_h_max_friction = 0;
};

struct PoleAnalysisInput {
  double kp = 1600;
  double kv = 1100;
  double e0 = -0.3;
  double de0 = 2.1;
  PlantParams plant = PlantParams::Pendulum();
  bool IsValid(std::string* error) const;
};

PoleAnalysis AnalysePoles(const PoleAnalysisInput& in);

}  // namespace obsverify
