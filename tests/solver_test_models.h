// Small systems with closed-form solutions for the solver tests. Each implements the
// SimulableSystem concept (solvers/integrators/system_concepts.h) and a Linearize() for rosenbrock4
// and CVODE; the outputs e1 and u feed the metrics, whose exact values are derived here.
#pragma once

#include <array>
#include <cmath>
#include <numbers>

#include "models/linearization.h"
#include "models/loop_outputs.h"
#include "models/plant.h"
#include "models/reference.h"

namespace obsverify::testing {

struct ExactMetrics {
  double ise, itae, isc;
};

// Gauss–Legendre, 8 points on [a, b], applied on n equal pieces: exact for polynomials of
// degree 15 on each piece, so smooth integrands are integrated to rounding.
template <class F>
double Integrate(F f, double a, double b, int n = 64) {
  static constexpr double x[4] = {0.1834346424956498, 0.5255324099163290, 0.7966664774136267,
                                  0.9602898564975363};
  static constexpr double w[4] = {0.3626837833783620, 0.3137066458778873, 0.2223810344533745,
                                  0.1012285362903763};
  double sum = 0;
  const double h = (b - a) / n;
  for (int k = 0; k < n; ++k) {
    const double c = a + (k + 0.5) * h, r = 0.5 * h;
    for (int i = 0; i < 4; ++i) sum += w[i] * r * (f(c - r * x[i]) + f(c + r * x[i]));
  }
  return sum;
}

// x' = -a x, x(0) = 1:  x = exp(-a t). Outputs e1 = x, u = 2x.
//   ISE  = int_0^T e^{-2at} = (1 - e^{-2aT}) / (2a)
//   ITAE = int_0^T t e^{-at} = (1 - (1 + aT) e^{-aT}) / a^2
//   ISC  = 4 ISE
struct ExponentialDecay {
  static constexpr int kSize = 1;
  using State = std::array<double, 1>;
  double a = 2;
  State initial_state() const { return {1.0}; }
  LoopOutputs Evaluate(double /*t*/, const State& x, State* d) const {
    if (d != nullptr) (*d)[0] = -a * x[0];
    return {x[0], 2 * x[0], 2 * x[0], 0};
  }
  State Exact(double t) const { return {std::exp(-a * t)}; }
  ExactMetrics Metrics(double T) const {
    const double ise = (1 - std::exp(-2 * a * T)) / (2 * a);
    return {ise, (1 - (1 + a * T) * std::exp(-a * T)) / (a * a), 4 * ise};
  }
};
inline void Linearize(const ExponentialDecay& s, double, const ExponentialDecay::State&,
                      Linearization<1>* lin) {
  *lin = {};
  lin->dfdx[0][0] = -s.a;
  lin->de1dx[0] = 1;
  lin->dudx[0] = 2;
}

// x1' = x2, x2' = -w^2 x1, x(0) = (1, 0):  x1 = cos wt, x2 = -w sin wt. Outputs e1 = x1,
// u = x2.
//   ISE  = int cos^2 wt = T/2 + sin(2wT) / (4w)
//   ISC  = w^2 int sin^2 wt = w^2 (T/2 - sin(2wT) / (4w))
//   ITAE = int t |cos wt|: with F(t) = cos(wt)/w^2 + t sin(wt)/w (F' = t cos wt), summed with
//          alternating signs over the pieces between the zeros t_k = (k + 1/2) pi / w.
struct HarmonicOscillator {
  static constexpr int kSize = 2;
  using State = std::array<double, 2>;
  double w = 3;
  State initial_state() const { return {1.0, 0.0}; }
  LoopOutputs Evaluate(double /*t*/, const State& x, State* d) const {
    if (d != nullptr) *d = {x[1], -w * w * x[0]};
    return {x[0], x[1], x[1], x[1]};
  }
  State Exact(double t) const { return {std::cos(w * t), -w * std::sin(w * t)}; }
  ExactMetrics Metrics(double T) const {
    auto F = [&](double t) { return std::cos(w * t) / (w * w) + t * std::sin(w * t) / w; };
    double itae = 0, a = 0, sign = 1;
    for (int k = 0;; ++k) {
      const double b = std::min(T, (k + 0.5) * std::numbers::pi / w);
      itae += sign * (F(b) - F(a));
      if (b >= T) break;
      a = b;
      sign = -sign;
    }
    const double s = std::sin(2 * w * T) / (4 * w);
    return {T / 2 + s, itae, w * w * (T / 2 - s)};
  }
};
inline void Linearize(const HarmonicOscillator& s, double, const HarmonicOscillator::State&,
                      Linearization<2>* lin) {
  *lin = {};
  lin->dfdx[0][1] = 1;
  lin->dfdx[1][0] = -s.w * s.w;
  lin->de1dx[0] = 1;
  lin->dudx[1] = 1;
}

// Non-autonomous: x' = -a x + sin t, x(0) = 1:
//   x = C e^{-at} + (a sin t - cos t) / (1 + a^2),  C = 1 + 1 / (1 + a^2)
// (the particular solution: (A sin t + B cos t)' = -a (A sin t + B cos t) + sin t gives
// A = a / (1 + a^2), B = -1 / (1 + a^2)). Outputs e1 = x (> 0 on [0, 2] for a = 2, so
// |e1| = e1 is smooth) and u = sin t; ISC = T/2 - sin(2T)/4, ISE and ITAE by Gauss–Legendre
// of the closed form. It catches a solver that mishandles df/dt (rosenbrock4).
struct ForcedDecay {
  static constexpr int kSize = 1;
  using State = std::array<double, 1>;
  double a = 2;
  State initial_state() const { return {1.0}; }
  LoopOutputs Evaluate(double t, const State& x, State* d) const {
    if (d != nullptr) (*d)[0] = -a * x[0] + std::sin(t);
    return {x[0], std::sin(t), std::sin(t), 0};
  }
  State Exact(double t) const {
    const double q = 1 + a * a;
    return {(1 + 1 / q) * std::exp(-a * t) + (a * std::sin(t) - std::cos(t)) / q};
  }
  ExactMetrics Metrics(double T) const {
    const double ise = Integrate([&](double t) { return std::pow(Exact(t)[0], 2); }, 0, T);
    const double itae = Integrate([&](double t) { return t * std::abs(Exact(t)[0]); }, 0, T);
    return {ise, itae, T / 2 - std::sin(2 * T) / 4};
  }
};
inline void Linearize(const ForcedDecay& s, double t, const ForcedDecay::State&,
                      Linearization<1>* lin) {
  *lin = {};
  lin->dfdx[0][0] = -s.a;
  lin->dfdt[0] = std::cos(t);
  lin->de1dx[0] = 1;
  lin->dudt = std::cos(t);
}

// A sampled-data loop for `sampled`: a double integrator plant x1'' = u (PlantParams with
// J = 1 and no friction or gravity) tracking the paper's reference; the controller reads x1
// only, as the observers do:
//   u = -kp e1 - ki z,   z' = e1,   e1 = x1 - xd
// (z is the controller's state, integrated by Euler when sampled).
// Under a zero-order hold the plant is exact in closed form over each period,
//   x1(t_k + s) = x1_k + x2_k s + u_k s^2 / 2,   x2(t_k + s) = x2_k + u_k s,
// so the exact sampled-data trajectory is a recursion, and its metrics are integrals of
// known functions on each period (tests/solver_suite_test.cc).
struct ZohLoop {
  static constexpr int kSize = 3;
  using State = std::array<double, 3>;
  double kp = 40, ki = 60;
  PlantParams plant_params{1.0, 0.0, 0.0, 0.0, 1.0, 1e9};
  Reference ref{ReferenceKind::kPaper};
  State initial_state() const { return {0.0, 0.0, 0.0}; }
  const PlantParams& plant() const { return plant_params; }
  const Reference& reference() const { return ref; }
  LoopOutputs Evaluate(double t, const State& x, State* d) const {
    const double e1 = x[0] - ref.At(t).xd;
    const double u = -kp * e1 - ki * x[2];
    if (d != nullptr) *d = {x[1], u, e1};
    return {e1, u, u, x[1]};
  }
};

}  // namespace obsverify::testing
