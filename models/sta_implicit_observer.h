// The implicit STA of docs/model.md §1.5: the sign STA with its set-valued injection taken at
// the new step (backward Euler in Sign(eo)), solved in closed form per step (M17)-(M18).
//
// The continuous-time system is the sign STA itself, so StaImplicitLoop IS the sign-STA closed
// loop for every solver that integrates an ODE; it adds only the discrete observer update that
// the Euler and the sampled-data solvers use instead of an explicit Euler step of the observer
// (solvers/integrators/discrete_observer_euler.h).
#pragma once

#include <cmath>

#include "models/closed_loop.h"
#include "models/exact_tails.h"
#include "models/observer_order.h"
#include "models/plant.h"
#include "models/sta_observer.h"

namespace obsverify {

// The solution (eo+, s) of eo+ + h kps sqrt|eo+| sign(eo+) + h^2 kis s = w, s in Sign(eo+).
struct ImplicitStaSolution {
  double z;  // the new output error eo+
  double s;  // the injection, in [-1, 1]
};

// (M18). Inside the band |w| <= h^2 kis the step lands exactly on eo+ = 0 (z is the literal 0)
// with s = w / (h^2 kis). Outside, r = sqrt|eo+| is the positive root of
// r^2 + h kps r - (|w| - h^2 kis) = 0; it is computed as 2d / (h kps + sqrt((h kps)^2 + 4d)),
// d = |w| - h^2 kis > 0, the same root as (-h kps + sqrt(...))/2 without its cancellation when
// d is small against (h kps)^2.
inline ImplicitStaSolution SolveImplicitSta(double w, double h, double kps, double kis) {
  const double band = h * h * kis;
  const double a = std::abs(w);
  if (a <= band) return {0.0, w / band};
  const double d = a - band;
  const double hk = h * kps;
  const double r = 2.0 * d / (hk + std::sqrt(hk * hk + 4.0 * d));
  const double s = Sign(w);
  return {s * (r * r), s};
}

// The observer's step (M16)-(M18) from t_k to t_k + h: x1 the measurement and (xh1, xh2) the
// observer states at t_k, u the input applied over the step, x1_next the measurement at t_k + h.
// f is the observer's model acceleration at t_k on the plant model `model` (M11 without the
// injection), in the observer's operation order (models/observer_order.h; PlantOrder, the
// default, is the plant's Acceleration() bit for bit). Writes (xh1+, xh2+) to z_next. The closed
// loop below and the rig replay (replay/replay.cc) both step with this function.
template <class Order>
inline void ImplicitStaStep(const StaObserverT<Order>& obs, const PlantParams& model, double h,
                            double x1, double xh1, double xh2, double u, double x1_next,
                            double* z_next) {
  const auto& prior = obs.params().prior;
  const double f =
      Order::Acceleration(model, std::sin(x1), xh2, Tanh(model.vt * xh2), u, prior[0], prior[1]);
  // (M17): where eo would land without injection.
  const double w = xh1 + h * xh2 + h * h * f - x1_next;
  const ImplicitStaSolution sol = SolveImplicitSta(w, h, obs.kps(), obs.kis());
  z_next[1] = xh2 + h * f - h * obs.kis() * sol.s;
  z_next[0] = x1_next + sol.z;
}

// The sign-STA closed loop (ClosedLoop<StaObserverT<Order>> with Switching::kSign) plus the
// discrete implicit observer update. Order is the observer's operation order, as for the sign
// STA (docs/model.md §4, realisations); StaImplicitLoop, the plant's order, is the loop of every
// study.
template <class Order = PlantOrder>
class StaImplicitLoopT : public ClosedLoop<StaObserverT<Order>> {
 public:
  using Base = ClosedLoop<StaObserverT<Order>>;
  using State = typename Base::State;
  using Base::Base;

  // The observer's step from t_k to t_k + h (M16)-(M18): x the loop state at t_k, u the input
  // applied over the step (the one the controller computed from x), x1_next the measurement at
  // t_k + h. f is the observer's model acceleration at t_k, the same one the explicit scheme
  // uses (M11 without the injection). Writes (xh1+, xh2+) to z_next.
  void ObserverStep(double h, const State& x, double u, double x1_next, double* z_next) const {
    ImplicitStaStep(this->observer(), this->plant(), h, x[0], x[2], x[3], u, x1_next, z_next);
  }
};
using StaImplicitLoop = StaImplicitLoopT<>;

}  // namespace obsverify
