// Partial derivatives an observer hands the closed-loop Jacobian (models/closed_loop_jacobian.h).
// With q = (x1, z_0, ..., z_{K-1}) the arguments an observer sees besides u:
//   dest[r][j] = d est_r / d q_j     for est = (v, thh1, thh2)  (what the control law uses)
//   dg[i][j]   = d g_i / d q_j        at fixed u, g = dz/dt the observer's right-hand side
//   dg_du[i]   = d g_i / d u
// The closed loop adds the dependence through u = u(x1, est(x1, z), t) by the chain rule.
#pragma once

#include <array>

namespace obsverify {

template <int K>
struct ObserverPartials {
  std::array<std::array<double, 1 + K>, 3> dest{};
  std::array<std::array<double, 1 + K>, K> dg{};
  std::array<double, K> dg_du{};
};

}  // namespace obsverify
