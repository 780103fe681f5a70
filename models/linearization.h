// First-order information of a system at (t, x), as the implicit solvers need it: the Jacobian
// df/dx, the explicit time derivative df/dt (rosenbrock4 is a non-autonomous W-method), and the
// gradients of the metric outputs e1 and u so that a metric-augmented system has an exact
// Jacobian too.
#pragma once

#include <array>

namespace obsverify {

template <int N>
struct Linearization {
  std::array<std::array<double, N>, N> dfdx{};  // dfdx[i][j] = d f_i / d x_j
  std::array<double, N> dfdt{};
  std::array<double, N> de1dx{};
  double de1dt = 0;
  std::array<double, N> dudx{};
  double dudt = 0;
};

}  // namespace obsverify
