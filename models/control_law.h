// Certainty-equivalent control law, paper eq. (control), docs/model.md §1.3:
//   u = thh1 v + thh2 tanh(vt v) + mlg sin(x1) + J (xd'' - kp e1 - kv (v - xd')),
// e1 = x1 - xd; the caller saturates u.
#pragma once

#include "models/plant.h"
#include "models/reference.h"

namespace obsverify {

struct ControlGains {
  double kp = 1600;
  double kv = 1100;
};

// What an observer hands the controller: the velocity estimate v and the friction estimate,
// with tanh(vt v), which the law and the observer both need.
struct ObserverEstimate {
  double v = 0;
  double thh1 = 0;
  double thh2 = 0;
  double tanh_v = 0;
};

inline double CertaintyEquivalentControl(const PlantParams& p, const ControlGains& g, double x1,
                                         double sin_x1, const ObserverEstimate& est,
                                         const ReferenceSample& r) {
  const double e1 = x1 - r.xd;
  return est.thh1 * est.v + est.thh2 * est.tanh_v + p.mlg * sin_x1 +
         p.J * (r.xd_ddot - g.kp * e1 - g.kv * (est.v - r.xd_dot));
}

}  // namespace obsverify
