// One fixed step of explicit Euler or classical RK4 for ANY odeint-signature system
// sys(x, dxdt, t) with a std::array state: the plant under a held input, an observer driven by
// a held measurement. No heap, no dispatch; the caller owns the grid.
#pragma once

#include <array>
#include <cstddef>

namespace obsverify {

template <class System, std::size_t N>
void EulerSystemStep(const System& sys, std::array<double, N>& x, double t, double h) {
  std::array<double, N> d;
  sys(x, d, t);
  for (std::size_t i = 0; i < N; ++i) x[i] += h * d[i];
}

// x_{n+1} = x_n + h/6 (k1 + 2 k2 + 2 k3 + k4).
template <class System, std::size_t N>
void Rk4SystemStep(const System& sys, std::array<double, N>& x, double t, double h) {
  std::array<double, N> k1, k2, k3, k4, y;
  sys(x, k1, t);
  for (std::size_t i = 0; i < N; ++i) y[i] = x[i] + 0.5 * h * k1[i];
  sys(y, k2, t + 0.5 * h);
  for (std::size_t i = 0; i < N; ++i) y[i] = x[i] + 0.5 * h * k2[i];
  sys(y, k3, t + 0.5 * h);
  for (std::size_t i = 0; i < N; ++i) y[i] = x[i] + h * k3[i];
  sys(y, k4, t + h);
  for (std::size_t i = 0; i < N; ++i) x[i] += h / 6.0 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
}

}  // namespace obsverify
