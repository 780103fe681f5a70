// Immersion-and-invariance adaptive observer, docs/model.md §1.6.
//
// Structure from the paper: xh2 = x2I + (k1/J) x1 (eq. iiobs). The realisation below gives the
// error equation of the paper (eq. iierr) exactly,
//   xt2' = -(th1 + k1)/J xt2 - phi(xh2)' tht / J - th2/J (tanh(vt xh2) - tanh(vt x2)),
// with phi(v) = [v, tanh(vt v)] (eq. regressor), xt2 = xh2 - x2, tht = thh - th, together with
// the gradient law thh' = Gamma phi(xh2) xt2, implemented without velocity measurement by the
// I&I construction thh = thI + beta(x1, x2I):
//   x2I'  = (u - mlg sin x1 - thh1 xh2 - thh2 tanh(vt xh2)) / J - (k1/J) xh2
//   beta1 = -g1 (x2I x1 + k1 x1^2 / (2J))
//   beta2 = -g2 J/(k1 vt) (lncosh(vt xh2) - lncosh(vt x2I))
//   thI'  = Gamma phi(xh2) xh2 - dbeta/dx2I x2I'
// Derivation: thh' = thI' + dbeta/dx1 x2 + dbeta/dx2I x2I', and dbeta1/dx1 = -g1 xh2,
// dbeta2/dx1 = -g2 tanh(vt xh2), i.e. dbeta/dx1 = -Gamma phi(xh2); hence
// thh' = Gamma phi(xh2) (xh2 - x2) = Gamma phi(xh2) xt2. (Checked numerically in the tests.)
#pragma once

#include <array>
#include <cmath>
#include <span>

#include "models/control_law.h"
#include "models/exact_tails.h"
#include "models/observer_order.h"
#include "models/observer_partials.h"
#include "models/plant.h"

namespace obsverify {

struct IiObserverParams {
  double k1 = 1;
  std::array<double, 2> gamma{0.03, 1.0};  // Gamma = diag(g1, g2)
};

// Order: the operation order of the model acceleration in x2I' (models/observer_order.h);
// IiObserver, the plant's order, is the observer of every study.
template <class Order = PlantOrder>
class IiObserverT {
 public:
  static constexpr int kStates = 3;     // (x2I, thI1, thI2)
  static constexpr int kWitnesses = 0;  // smooth: no switching surface of its own

  using Params = IiObserverParams;

  IiObserverT(const PlantParams& plant, const Params& params) : plant_(plant), params_(params) {}

  const Params& params() const { return params_; }

  double VelocityEstimate(double x1, double x2i) const {
    return x2i + (params_.k1 / plant_.J) * x1;
  }

  std::array<double, 2> Beta(double x1, double x2i) const {
    const double k1 = params_.k1, g1 = params_.gamma[0], g2 = params_.gamma[1];
    const double xh2 = VelocityEstimate(x1, x2i);
    return {
        -g1 * (x2i * x1 + k1 * x1 * x1 / (2.0 * plant_.J)),
        -g2 * plant_.J / (k1 * plant_.vt) * (LogCosh(plant_.vt * xh2) - LogCosh(plant_.vt * x2i))};
  }

  // Start with xh2(0) = xh2_0 (0 = x2(0) by default) and thh(0) = thh_0.
  std::array<double, kStates> InitialState(double x1_0, double xh2_0,
                                           const std::array<double, 2>& thh_0) const {
    const double x2i = xh2_0 - (params_.k1 / plant_.J) * x1_0;
    const auto beta = Beta(x1_0, x2i);
    return {x2i, thh_0[0] - beta[0], thh_0[1] - beta[1]};
  }

  ObserverEstimate Estimate(double x1, std::span<const double, kStates> z) const {
    const auto beta = Beta(x1, z[0]);
    const double v = VelocityEstimate(x1, z[0]);
    return {v, z[1] + beta[0], z[2] + beta[1], Tanh(plant_.vt * v)};
  }

  void Derivatives(double x1, double sin_x1, double u, std::span<const double, kStates> z,
                   const ObserverEstimate& est, std::span<double, kStates> dz) const {
    const double k1 = params_.k1, g1 = params_.gamma[0], g2 = params_.gamma[1];
    const double J = plant_.J, x2i = z[0], xh2 = est.v;
    const double tanh_xh2 = est.tanh_v;
    const double x2i_dot =
        Order::Acceleration(plant_, sin_x1, xh2, tanh_xh2, u, est.thh1, est.thh2) - (k1 / J) * xh2;
    const double dbeta1_dx2i = -g1 * x1;
    const double dbeta2_dx2i = -g2 * (J / k1) * (tanh_xh2 - Tanh(plant_.vt * x2i));
    dz[0] = x2i_dot;
    dz[1] = g1 * xh2 * xh2 - dbeta1_dx2i * x2i_dot;
    dz[2] = g2 * tanh_xh2 * xh2 - dbeta2_dx2i * x2i_dot;
  }

  // Partials for the closed-loop Jacobian (models/observer_partials.h), q = (x1, x2I, thI1,
  // thI2). With T = tanh(vt v), Ti = tanh(vt x2I), S = vt (1 - T^2), Si = vt (1 - Ti^2):
  //   v = x2I + (k1/J) x1:                 dv/dx1 = k1/J, dv/dx2I = 1
  //   thh1 = thI1 + beta1:  dthh1/dx1 = -g1 v,  dthh1/dx2I = -g1 x1,  dthh1/dthI1 = 1
  //   thh2 = thI2 + beta2:  dthh2/dx1 = -g2 T,  dthh2/dx2I = -g2 (J/k1)(T - Ti), dthh2/dthI2 = 1
  //   a  = x2I' = (u - mlg sin x1 - thh1 v - thh2 T - k1 v) / J
  //   da/dq = (-mlg cos x1 [q = x1] - v dthh1/dq - (thh1 + thh2 S + k1) dv/dq - T dthh2/dq) / J
  //   g1 = g1 v^2 + g1 x1 a          (thI1' = Gamma phi xh2 - dbeta1/dx2I a, dbeta1/dx2I = -g1 x1)
  //   g2 = g2 T v + g2 (J/k1)(T - Ti) a
  //   dg1/dq = 2 g1 v dv/dq + g1 a [q = x1] + g1 x1 da/dq
  //   dg2/dq = g2 (S v + T) dv/dq + g2 (J/k1) [(S dv/dq - Si [q = x2I]) a + (T - Ti) da/dq]
  //   d(a, g1, g2)/du = (1, g1 x1, g2 (J/k1)(T - Ti)) / J.
  void Partials(double x1, double sin_x1, double cos_x1, double u,
                std::span<const double, kStates> z, const ObserverEstimate& est,
                ObserverPartials<kStates>* p) const {
    const double k1 = params_.k1, g1 = params_.gamma[0], g2 = params_.gamma[1];
    const double J = plant_.J, vt = plant_.vt, mlg = plant_.mlg;
    const double v = est.v, thh1 = est.thh1, thh2 = est.thh2;
    const double T = Tanh(vt * v), Ti = Tanh(vt * z[0]);
    const double S = vt * (1.0 - T * T), Si = vt * (1.0 - Ti * Ti);
    const double a = (u - mlg * sin_x1 - thh1 * v - thh2 * T - k1 * v) / J;
    const std::array<double, 4> dv{k1 / J, 1.0, 0.0, 0.0};
    const std::array<double, 4> dthh1{-g1 * v, -g1 * x1, 1.0, 0.0};
    const std::array<double, 4> dthh2{-g2 * T, -g2 * (J / k1) * (T - Ti), 0.0, 1.0};
    *p = {};
    p->dest = {dv, dthh1, dthh2};
    for (int j = 0; j < 4; ++j) {
      const double da = ((j == 0 ? -mlg * cos_x1 : 0.0) - v * dthh1[j] -
                         (thh1 + thh2 * S + k1) * dv[j] - T * dthh2[j]) /
                        J;
      p->dg[0][j] = da;
      p->dg[1][j] = 2.0 * g1 * v * dv[j] + (j == 0 ? g1 * a : 0.0) + g1 * x1 * da;
      p->dg[2][j] = g2 * (S * v + T) * dv[j] +
                    g2 * (J / k1) * ((S * dv[j] - (j == 1 ? Si : 0.0)) * a + (T - Ti) * da);
    }
    p->dg_du = {1.0 / J, g1 * x1 / J, g2 * (J / k1) * (T - Ti) / J};
  }

 private:
  PlantParams plant_;
  Params params_;
};

using IiObserver = IiObserverT<>;

}  // namespace obsverify
