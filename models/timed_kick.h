// A perturbation of one state during a fixed-step run (docs/model.md §4, "Kicks at a time"):
// a plain value, so that LoopConfig stays trivially copyable, and a header of its own, so that
// the fixed-step loop (solvers/integrators/fixed_step_simulator.h) applies it without the whole
// model.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>

namespace obsverify {

// A perturbation during the run (docs/model.md §4, departure time). At the grid point
// t_k = k h with k = KickStep(t, h) (the first grid point at or after t, up to 1e-9 h), before
// sample t_k is recorded and before the step from t_k is taken: x[state] += sign * delta, where
// delta = size, or for size == 0 one unit of round-off eps * max(|x[state](t_k)|, scale).
// state indexes the closed-loop state (STA: 0 x1, 1 x2, 2 xh1, 3 xh2). NaN t: no kick.
struct TimedKick {
  double t = std::numeric_limits<double>::quiet_NaN();
  int state = 3;
  double size = 0;
  double sign = 1;  // +1 or -1
  double scale = 1;
  bool active() const { return !std::isnan(t); }
};

// A kick of `state` by sign * size (size 0: one unit of round-off) at time t, scale 1.
inline TimedKick KickAt(double t, int state, double size, double sign) {
  TimedKick k;
  k.t = t;
  k.state = state;
  k.size = size;
  k.sign = sign;
  return k;
}

// The kicked value of a state x: the one formula every loop (scalar, lanes, fused) applies.
inline double Kicked(const TimedKick& kick, double x) {
  const double delta =
      kick.size != 0 ? kick.size
                     : std::numeric_limits<double>::epsilon() * std::max(std::abs(x), kick.scale);
  return x + kick.sign * delta;
}

}  // namespace obsverify
