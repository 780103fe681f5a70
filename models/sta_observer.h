// Super-twisting observer, docs/model.md §1.4 (paper's STA differentiator with the Levant–Moreno
// gains):
//   eo   = xh1 - x1
//   xh1' = xh2 - kps sqrt(|eo|) sign(eo)           (sign in both variants)
//   xh2' = (u - mlg sin x1 - thb1 xh2 - thb2 tanh(vt xh2)) / J - kis sigma(eo)
//   kps = 1.5 sqrt(L), kis = 1.1 L                                   (paper eq. levant)
//   sigma = sign with sign(0) = 0 ("STA + sgn"), or tanh(eo / (nu h)) ("STA + b.l.").
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <span>

#include "models/control_law.h"
#include "models/exact_tails.h"
#include "models/observer_order.h"
#include "models/observer_partials.h"
#include "models/plant.h"

namespace obsverify {

enum class Switching { kSign, kBoundaryLayer };

// sign(0) = 0 matters: with an exact prior and start, eo = 0 stays an invariant of the
// discrete loop as well, so the STA lands on the nominal response (paper section 3).
inline double Sign(double x) { return static_cast<double>((x > 0.0) - (x < 0.0)); }

// Levant–Moreno prescription (paper eq. levant) and its L-free invariant (eq. invariant).
inline double StaProportionalGain(double L) { return 1.5 * std::sqrt(L); }
inline double StaIntegralGain(double L) { return 1.1 * L; }

struct StaObserverParams {
  double L = 15;
  Switching switching = Switching::kSign;
  double layer_width = 5e-3;                    // nu * h for the boundary layer
  std::array<double, 2> prior{5.317, 11.6403};  // thb
};

// Order: the operation order of the model acceleration in (M11) (models/observer_order.h);
// StaObserver, the plant's order, is the observer of every study.
template <class Order = PlantOrder>
class StaObserverT {
 public:
  static constexpr int kStates = 2;     // (xh1, xh2)
  static constexpr int kWitnesses = 2;  // eo = 0 and the two sliding-exit surfaces

  using Params = StaObserverParams;

  StaObserverT(const PlantParams& plant, const Params& params)
      : plant_(plant),
        params_(params),
        kps_(StaProportionalGain(params.L)),
        kis_(StaIntegralGain(params.L)) {}

  const Params& params() const { return params_; }
  double kps() const { return kps_; }
  double kis() const { return kis_; }

  double Sigma(double eo) const {
    return params_.switching == Switching::kSign ? Sign(eo) : Tanh(eo / params_.layer_width);
  }

  // Initial observer state (xh1(0), xh2(0)); the exact start is xh1(0) = x1(0).
  std::array<double, kStates> InitialState(double xh1_0, double xh2_0) const {
    return {xh1_0, xh2_0};
  }

  ObserverEstimate Estimate(double /*x1*/, std::span<const double, kStates> z) const {
    return {z[1], params_.prior[0], params_.prior[1], Tanh(plant_.vt * z[1])};
  }

  void Derivatives(double x1, double sin_x1, double u, std::span<const double, kStates> z,
                   const ObserverEstimate& est, std::span<double, kStates> dz) const {
    DerivativesWithSigma(x1, sin_x1, u, z, est, Sigma(z[0] - x1), dz);
  }

  // The right-hand side with sigma given: Sigma(eo) for the free loop, the held branch +-1 for
  // an event-locating solver between two crossings of eo = 0.
  void DerivativesWithSigma(double x1, double sin_x1, double u, std::span<const double, kStates> z,
                            const ObserverEstimate& est, double sigma,
                            std::span<double, kStates> dz) const {
    const double eo = z[0] - x1;
    // The square-root term always switches with sign(eo); only the integral term carries
    // sigma (paper's STA equations, docs/model.md §1.4). sqrt|eo| sign(eo) is continuous, so only
    // sigma makes the right-hand side jump.
    dz[0] = z[1] - kps_ * std::sqrt(std::abs(eo)) * Sign(eo);
    dz[1] = Order::Acceleration(plant_, sin_x1, z[1], est.tanh_v, u, params_.prior[0],
                                params_.prior[1]) -
            kis_ * sigma;
  }

  // Only the sign variant has a discontinuity (and a sliding set).
  bool HasSwitchingSurface() const { return params_.switching == Switching::kSign; }

  // Equivalent injection on the second-order sliding set eo = 0, e2 = xh2 - x2 = 0 (Filippov):
  // e2' = [f_obs(xh2) - f_plant(x2)] - kis sigma = 0 gives
  //   sigma_eq = [f_obs(u, x1, xh2) - f_plant(u, x1, x2)] / kis,
  // f_obs with the prior thb, f_plant with the true (th1, th2). The set is attractive and can
  // be kept while |sigma_eq| <= 1 (the injection is bounded by kis).
  double EquivalentSigma(double sin_x1, double u, double x2,
                         std::span<const double, kStates> z) const {
    const double f_obs = Order::Acceleration(plant_, sin_x1, z[1], Tanh(plant_.vt * z[1]), u,
                                             params_.prior[0], params_.prior[1]);
    const double f_plant = Acceleration(plant_, sin_x1, x2, u, plant_.th1, plant_.th2);
    return (f_obs - f_plant) / kis_;
  }

  // d(sqrt|eo| sign eo)/d eo = 1 / (2 sqrt|eo|) is unbounded at eo = 0; the Jacobian (a Newton
  // matrix or rosenbrock4's W) uses |eo| >= kEoFloor there instead of an infinity.
  static constexpr double kEoFloor = 1e-20;

  // Partials for the closed-loop Jacobian (models/observer_partials.h), q = (x1, xh1, xh2):
  //   g0 = xh2 - kps sqrt|eo| sign(eo),        eo = xh1 - x1
  //   g1 = (u - mlg sin x1 - thb1 xh2 - thb2 tanh(vt xh2)) / J - kis sigma(eo)
  //   dg0/deo = -kps / (2 sqrt|eo|),  dg1/deo = -kis sigma'(eo),
  //   sigma' = 0 for sign (held branch), sech^2(eo/w)/w for the boundary layer.
  void Partials(double x1, double /*sin_x1*/, double cos_x1, double /*u*/,
                std::span<const double, kStates> z, const ObserverEstimate& /*est*/,
                ObserverPartials<kStates>* p) const {
    const double J = plant_.J, vt = plant_.vt;
    const double eo = z[0] - x1;
    const double dsqrt = 1.0 / (2.0 * std::sqrt(std::max(std::abs(eo), kEoFloor)));
    double dsigma = 0;
    if (params_.switching == Switching::kBoundaryLayer) {
      const double th = Tanh(eo / params_.layer_width);
      dsigma = (1.0 - th * th) / params_.layer_width;
    }
    const double th_xh2 = Tanh(vt * z[1]);
    *p = {};
    p->dest[0][2] = 1.0;  // v = xh2; thh = thb is constant
    p->dg[0] = {kps_ * dsqrt, -kps_ * dsqrt, 1.0};
    p->dg[1] = {-plant_.mlg * cos_x1 / J + kis_ * dsigma, -kis_ * dsigma,
                (-params_.prior[0] - params_.prior[1] * vt * (1.0 - th_xh2 * th_xh2)) / J};
    p->dg_du = {0.0, 1.0 / J};
  }

  // Output error eo, the switching surface of the sign STA.
  double OutputError(double x1, std::span<const double, kStates> z) const { return z[0] - x1; }

 private:
  PlantParams plant_;
  Params params_;
  double kps_;
  double kis_;
};

using StaObserver = StaObserverT<>;

}  // namespace obsverify
