// Super-twisting observer, DESIGN §1.4 (paper's STA differentiator with the Levant–Moreno gains):
//   eo   = xh1 - x1
//   xh1' = xh2 - kps sqrt(|eo|) sign(eo)           (sign in both variants)
//   xh2' = (u - mlg sin x1 - thb1 xh2 - thb2 tanh(vt xh2)) / J - kis sigma(eo)
//   kps = 1.5 sqrt(L), kis = 1.1 L                                   (paper eq. levant)
//   sigma = sign with sign(0) = 0 ("STA + sgn"), or tanh(eo / (nu h)) ("STA + b.l.").
#pragma once

#include <array>
#include <cmath>
#include <span>

#include "models/control_law.h"
#include "models/plant.h"

namespace obsverify {

enum class Switching { kSign, kBoundaryLayer };

// sign(0) = 0 matters: with an exact prior and start, eo = 0 stays an invariant of the
// discrete loop as well, so the STA lands on the nominal response (paper section 3).
inline double Sign(double x) { return static_cast<double>((x > 0.0) - (x < 0.0)); }

// Levant–Moreno prescription (paper eq. levant) and its L-free invariant (eq. invariant).
inline double StaProportionalGain(double L) { return 1.5 * std::sqrt(L); }
inline double StaIntegralGain(double L) { return 1.1 * L; }

class StaObserver {
 public:
  static constexpr int kStates = 2;  // (xh1, xh2)

  struct Params {
    double L = 15;
    Switching switching = Switching::kSign;
    double layer_width = 5e-3;                    // nu * h for the boundary layer
    std::array<double, 2> prior{5.317, 11.6403};  // thb
  };

  StaObserver(const PlantParams& plant, const Params& params)
      : plant_(plant),
        params_(params),
        kps_(StaProportionalGain(params.L)),
        kis_(StaIntegralGain(params.L)) {}

  const Params& params() const { return params_; }
  double kps() const { return kps_; }
  double kis() const { return kis_; }

  double Sigma(double eo) const {
    return params_.switching == Switching::kSign ? Sign(eo) : std::tanh(eo / params_.layer_width);
  }

  // Initial observer state (xh1(0), xh2(0)); the exact start is xh1(0) = x1(0).
  std::array<double, kStates> InitialState(double xh1_0, double xh2_0) const {
    return {xh1_0, xh2_0};
  }

  ObserverEstimate Estimate(double /*x1*/, std::span<const double, kStates> z) const {
    return {z[1], params_.prior[0], params_.prior[1], std::tanh(plant_.vt * z[1])};
  }

  void Derivatives(double x1, double sin_x1, double u, std::span<const double, kStates> z,
                   const ObserverEstimate& est, std::span<double, kStates> dz) const {
    const double eo = z[0] - x1;
    // The square-root term always switches with sign(eo); only the integral term carries
    // sigma (paper's STA equations, DESIGN §1.4).
    dz[0] = z[1] - kps_ * std::sqrt(std::abs(eo)) * Sign(eo);
    dz[1] = Acceleration(plant_, sin_x1, z[1], est.tanh_v, u, params_.prior[0], params_.prior[1]) -
            kis_ * Sigma(eo);
  }

  // Output error eo, the switching surface of the sign STA.
  double OutputError(double x1, std::span<const double, kStates> z) const { return z[0] - x1; }

 private:
  PlantParams plant_;
  Params params_;
  double kps_;
  double kis_;
};

}  // namespace obsverify
