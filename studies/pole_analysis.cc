#include "studies/pole_analysis.h"

#include <cmath>
#include <string>

namespace obsverify {
namespace {

constexpr double kMinGain = 1e-50, kMaxGain = 1e50;

}  // namespace

bool PoleAnalysisInput::IsValid(std::string* error) const {
  if (!(std::isfinite(kp) && kp > 0 && std::isfinite(kv) && kv > 0)) {
    if (error)
      *error =
          "PoleAnalysisInput::kp and PoleAnalysisInput::kv must be > 0 (a stable error polynomial)";
    return false;
  }
  // Products and ratios of the gains and poles (kv^2, kp kv, |p1|^2 ~ (kp / kv)^2) stay normal
  // doubles for gains in [kMinGain, kMaxGain]: beyond, ISE_nom and the poles would be overflow
  // or round-off.
  if (!(kp >= kMinGain && kp <= kMaxGain && kv >= kMinGain && kv <= kMaxGain)) {
    if (error)
      *error =
          "PoleAnalysisInput::kp and PoleAnalysisInput::kv must be in [1e-50, 1e50] (the "
          "analysis would leave the double range)";
    return false;
  }
  if (!(std::isfinite(e0) && std::isfinite(de0))) {
    if (error) *error = "initial errors must be finite";
    return false;
  }
  return true;
}

PoleAnalysis AnalysePoles(const PoleAnalysisInput& in) {
  PoleAnalysis a;
  const double kp = in.kp, kv = in.kv;
  const double disc = kv * kv - 4.0 * kp;
  a.real = disc >= 0;
  if (a.real) {
    // Cancellation-free roots: q = -(kv + sqrt(disc))/2 is the fast root, kp/q the slow one.
    const double q = -0.5 * (kv + std::sqrt(disc));
    a.p2 = q;
    a.p1 = kp / q;
  } else {
    const double im = 0.5 * std::sqrt(-disc);
    a.p1 = {-0.5 * kv, im};
    a.p2 = {-0.5 * kv, -im};
  }
  a.omega_n = std::sqrt(kp);
  a.zeta = kv / (2.0 * a.omega_n);
  a.spread = std::abs(a.p2) / std::abs(a.p1);
  const double e0 = in.e0, de0 = in.de0;
  if (a.real && disc > 0) {
    const double p1 = a.p1.real(), p2 = a.p2.real();
    a.c2 = (de0 - p1 * e0) / (p2 - p1);
    a.c1 = e0 - a.c2;
    const double m1 = -p1, m2 = -p2;
    a.ise_nom_modal = a.c1 * a.c1 / (2 * m1) + 2 * a.c1 * a.c2 / (m1 + m2) + a.c2 * a.c2 / (2 * m2);
  }
  a.ise_nom =
      e0 * e0 * (1.0 / (2 * kv) + kv / (2 * kp)) + e0 * de0 / kp + de0 * de0 / (2 * kp * kv);
  a.ise_dominant = e0 * e0 / (2.0 * std::abs(a.p1.real()));
  auto h_max = [](std::complex<double> p) { return -2.0 * p.real() / std::norm(p); };
  a.euler_h_max_p1 = h_max(a.p1);
  a.euler_h_max_p2 = h_max(a.p2);
  a.friction_stiffness = in.plant.th2 * in.plant.vt / in.plant.J;
  a.euler_h_max_friction = 2.0 / a.friction_stiffness;
  return a;
}

}  // namespace obsverify
