// Independent reference implementation of the obsverify closed loop.
//
// Written from the equations of docs/model.md sections 1 and 2 only, without looking at
// models/ or solvers/, so that it can cross-check the main implementation. It
// is also the hand-written baseline loop for the integrator benchmark: one
// plain for-loop per scheme, no virtual functions, no std::function, no
// allocation anywhere.
//
// Closed loop (docs/model.md §1.1-1.6):
//   plant     x1' = x2
//             x2' = (u - th1*x2 - th2*tanh(vt*x2) - mlg*sin(x1)) / J
//   reference xd(t) = 0.3*(1 - exp(-2 t^3) sin(7 t))
//   control   u = sat_[-u_max,u_max]( thh1*v + thh2*tanh(vt*v) + mlg*sin(x1)
//                                     + J*(xd'' - kp*e1 - kv*(v - xd')) ),
//             e1 = x1 - xd, v = observer velocity estimate, thh = parameter
//             estimate (the fixed prior thb for the STA).
//   observer  STA (sign or boundary layer) or I&I, see the loops below.
//
// Discretisation (docs/model.md §2): "Euler at h". One explicit Euler step of size h
// for the stacked state (plant + observer); every derivative, including the
// saturated u, is evaluated from the state at the start of the step:
//   s_{k+1} = s_k + h * f(t_k, s_k),   t_k = k*h (computed, never accumulated),
//   k = 0..N-1, N = llround(T/h).
// Metrics are the composite trapezoidal rule on the grid t_k, k = 0..N, with
// e1 and u evaluated at every grid point including the last one t_N:
//   ISE  = int e1^2 dt,  ITAE = int t*|e1| dt,  ISC = int u^2 dt.
// Window [t_from, T]: the sum runs over the grid intervals [t_{k-1}, t_k] whose
// left end satisfies t_{k-1} >= t_from (up to 1e-9*h of rounding slack), i.e.
// over the grid points inside the window. ITAE is weighted by the absolute
// time t (not t - t_from).
//
// Divergence: before each grid point is used, every state (plant and observer)
// is checked; if one is non-finite or exceeds 1e6 in magnitude, the run stops
// with diverged = true. The metrics then hold the integrals up to the last good
// grid point, and steps the number of Euler steps taken (the last of which
// produced the bad state).

#ifndef OBSVERIFY_TESTS_INDEPENDENT_PLAIN_CLOSED_LOOP_H_
#define OBSVERIFY_TESTS_INDEPENDENT_PLAIN_CLOSED_LOOP_H_

#include <algorithm>
#include <cmath>
#include <limits>

namespace obsverify::independent {

enum class PlainScheme { kStaSign, kStaBoundaryLayer, kIi };

struct PlainConfig {
  PlainScheme scheme = PlainScheme::kStaSign;
  double kp = 1600, kv = 1100, h = 1e-3, T = 60, t_from = 0;
  double L = 15, nu = 5;                    // STA gains kps=1.5*sqrt(L), kis=1.1*L; b.l.
                                            // sigma=tanh(eo/(nu*h))
  double xh2_0 = 0;                         // STA initial velocity estimate (xh1(0)=x1(0)=0)
  double prior1 = 5.317, prior2 = 11.6403;  // STA prior thb
  double k1 = 1, g1 = 0.03, g2 = 1;         // I&I gains
  double thh0_1 = 0, thh0_2 = 0;            // I&I initial parameter estimate thh(0)
};

struct PlainResult {
  double ise, itae, isc;
  long steps;
  bool diverged;
};

inline PlainResult RunPlain(const PlainConfig& c);  // defined below

namespace plain_detail {

// Pendulum, docs/model.md §1.1 ("Table 1" parameters).
inline constexpr double kJ = 0.7013;
inline constexpr double kTh1 = 5.317;
inline constexpr double kTh2 = 11.6403;
inline constexpr double kMlg = 14.11;
inline constexpr double kVt = 330;
inline constexpr double kUMax = 200;
inline constexpr double kStateLimit = 1e6;

// Reference and its analytic derivatives (docs/model.md §1.2).
//
//   xd(t) = 0.3*(1 - E*S),  E = exp(-2 t^3),  S = sin(7t),  C = cos(7t).
//
//   E'  = -6 t^2 E
//   E'' = (-12 t + 36 t^4) E          (product rule on -6 t^2 E)
//   S'  =  7 C,   S'' = -49 S
//
//   (E S)'  = E' S + E S'             = E (7 C - 6 t^2 S)
//   (E S)'' = E'' S + 2 E' S' + E S'' = E ((36 t^4 - 12 t - 49) S - 84 t^2 C)
//
//   xd'  = -0.3 E (7 C - 6 t^2 S)
//   xd'' = -0.3 E ((36 t^4 - 12 t - 49) S - 84 t^2 C)
//
// Check: xd(0) = 0.3, xd'(0) = -2.1, so e1(0) = -0.3 and e1'(0) = 2.1 (x = 0).
struct Reference {
  double xd, dxd, ddxd;
};

inline Reference EvalReference(double t) {
  const double t2 = t * t;
  const double e = std::exp(-2.0 * t2 * t);
  const double s = std::sin(7.0 * t);
  const double co = std::cos(7.0 * t);
  Reference r;
  r.xd = 0.3 * (1.0 - e * s);
  r.dxd = -0.3 * e * (7.0 * co - 6.0 * t2 * s);
  r.ddxd = -0.3 * e * ((36.0 * t2 * t2 - 12.0 * t - 49.0) * s - 84.0 * t2 * co);
  return r;
}

// sign with sign(0) = 0 (docs/model.md §1.4).
inline double Sign(double z) { return z > 0.0 ? 1.0 : (z < 0.0 ? -1.0 : 0.0); }

// ln cosh z, evaluated without overflow:
//   cosh z = e^{|z|} (1 + e^{-2|z|}) / 2
//   => ln cosh z = |z| + log1p(e^{-2|z|}) - ln 2.
inline double LnCosh(double z) {
  const double a = std::fabs(z);
  return a + std::log1p(std::exp(-2.0 * a)) - std::log(2.0);
}

// Model acceleration (u - a1*v - a2*tanh(vt*v) - mlg*sin(x1)) / J.
// The plant (a = th, v = x2) and the observers (a = estimate, v = xh2) use this
// one function with one operation order, so that with an exact prior and an
// exact start the STA reproduces the plant bit for bit (the invariance docs/model.md
// §1.4 relies on; sign(0) = 0 makes the correction terms exactly zero).
inline double Accel(double u, double x1, double v, double a1, double a2) {
  return (u - a1 * v - a2 * std::tanh(kVt * v) - kMlg * std::sin(x1)) / kJ;
}

// Certainty-equivalent control law (docs/model.md §1.3), saturated to [-u_max, u_max]:
//   u = thh1*v + thh2*tanh(vt*v) + mlg*sin(x1) + J*(xd'' - kp*e1 - kv*(v -
//   xd')).
inline double Control(double kp, double kv, double x1, double v, double thh1, double thh2,
                      const Reference& r) {
  const double e1 = x1 - r.xd;
  const double u = thh1 * v + thh2 * std::tanh(kVt * v) + kMlg * std::sin(x1) +
                   kJ * (r.ddxd - kp * e1 - kv * (v - r.dxd));
  return std::clamp(u, -kUMax, kUMax);  // NaN passes through (caught later).
}

inline bool Bad(double z) { return !std::isfinite(z) || std::fabs(z) > kStateLimit; }

// Composite trapezoidal rule over the grid, fed one grid point at a time.
struct Trapezoid {
  double h = 0;
  long k_first = 0;  // first grid index inside [t_from, T]
  double ise = 0, itae = 0, isc = 0;
  double prev_ise = 0, prev_itae = 0, prev_isc = 0;  // integrands at t_{k-1}

  // Integrands at grid point k (time t): e1^2, t*|e1|, u^2. Adds the interval
  // [t_{k-1}, t_k] when its left end is in the window.
  void Add(long k, double t, double e1, double u) {
    const double f_ise = e1 * e1;
    const double f_itae = t * std::fabs(e1);
    const double f_isc = u * u;
    if (k >= 1 && k - 1 >= k_first) {
      ise += 0.5 * h * (prev_ise + f_ise);
      itae += 0.5 * h * (prev_itae + f_itae);
      isc += 0.5 * h * (prev_isc + f_isc);
    }
    prev_ise = f_ise;
    prev_itae = f_itae;
    prev_isc = f_isc;
  }
};

// Smallest k with k*h >= t_from (allowing 1e-9*h of rounding slack).
inline long FirstWindowIndex(double t_from, double h) {
  if (!(t_from > 0.0)) return 0;
  return static_cast<long>(std::ceil(t_from / h - 1e-9));
}

// ---------------------------------------------------------------------------
// STA observer (docs/model.md §1.4), one loop; kBoundaryLayer picks sigma at compile
// time:
//   eo   = xh1 - x1
//   xh1' = xh2 - kps*sqrt(|eo|)*sign(eo)
//   xh2' = (u - mlg*sin(x1) - thb1*xh2 - thb2*tanh(vt*xh2)) / J - kis*sigma(eo)
//   kps = 1.5*sqrt(L), kis = 1.1*L
//   sigma(eo) = sign(eo)               (STA + sgn)
//   sigma(eo) = tanh(eo / (nu*h))      (STA + b.l.)
// Controller: v = xh2, thh = thb (the prior). Start: x = (0, 0),
// xh = (x1(0), xh2_0).
// ---------------------------------------------------------------------------
template <bool kBoundaryLayer>
PlainResult RunSta(const PlainConfig& c) {
  const double h = c.h;
  const long n = std::llround(c.T / h);
  const double kps = 1.5 * std::sqrt(c.L);
  const double kis = 1.1 * c.L;
  const double inv_layer = 1.0 / (c.nu * h);  // used by the b.l. variant only
  const double thb1 = c.prior1, thb2 = c.prior2;

  double x1 = 0.0, x2 = 0.0;       // plant
  double xh1 = x1, xh2 = c.xh2_0;  // observer
  Trapezoid q;
  q.h = h;
  q.k_first = FirstWindowIndex(c.t_from, h);
  long steps = 0;
  bool diverged = false;

  for (long k = 0; k <= n; ++k) {
    if (Bad(x1) || Bad(x2) || Bad(xh1) || Bad(xh2)) {
      diverged = true;
      break;
    }
    // Everything below is evaluated at the start of the step, (t_k, s_k).
    const double t = static_cast<double>(k) * h;
    const Reference r = EvalReference(t);
    const double u = Control(c.kp, c.kv, x1, xh2, thb1, thb2, r);
    q.Add(k, t, x1 - r.xd, u);
    if (k == n) break;  // last grid point: metrics only, no step

    // Plant right-hand side.
    const double dx1 = x2;
    const double dx2 = Accel(u, x1, x2, kTh1, kTh2);
    // Observer right-hand side.
    const double eo = xh1 - x1;
    double sigma;
    if constexpr (kBoundaryLayer) {
      sigma = std::tanh(eo * inv_layer);
    } else {
      sigma = Sign(eo);
    }
    const double dxh1 = xh2 - kps * std::sqrt(std::fabs(eo)) * Sign(eo);
    const double dxh2 = Accel(u, x1, xh2, thb1, thb2) - kis * sigma;

    // One explicit Euler step for the whole closed loop.
    x1 += h * dx1;
    x2 += h * dx2;
    xh1 += h * dxh1;
    xh2 += h * dxh2;
    ++steps;
  }
  return {q.ise, q.itae, q.isc, steps, diverged};
}

// ---------------------------------------------------------------------------
// I&I adaptive observer (docs/model.md §1.6). States x2I, thI = (thI1, thI2).
//   xh2   = x2I + (k1/J)*x1
//   beta1 = -g1 * (x2I*x1 + k1*x1^2/(2J))
//   beta2 = -g2 * J/(k1*vt) * (lncosh(vt*xh2) - lncosh(vt*x2I))
//   thh   = thI + beta
//   x2I'  = (u - mlg*sin(x1) - thh1*xh2 - thh2*tanh(vt*xh2)) / J - (k1/J)*xh2
//   thI1' = g1*xh2*xh2               - dbeta1/dx2I * x2I',
//             dbeta1/dx2I = -g1*x1
//   thI2' = g2*tanh(vt*xh2)*xh2      - dbeta2/dx2I * x2I',
//             dbeta2/dx2I = -g2*(J/k1)*(tanh(vt*xh2) - tanh(vt*x2I))
// Why this is the gradient law thh' = Gamma*phi(xh2)*xt2, phi(v) = [v,
// tanh(vt*v)], xt2 = xh2 - x2, in continuous time:
//   thh' = thI' + dbeta/dx1 * x1' + dbeta/dx2I * x2I', with x1' = x2 and
//   dbeta1/dx1 = -g1*(x2I + k1*x1/J) = -g1*xh2,
//   dbeta2/dx1 = -g2*J/(k1*vt) * vt*tanh(vt*xh2) * (k1/J) = -g2*tanh(vt*xh2),
//   (d lncosh(vt*x2I)/dx1 = 0), so
//   thh1' = g1*xh2*xh2 - g1*xh2*x2 = g1*phi1(xh2)*xt2, likewise for thh2;
// and xh2' = x2I' + (k1/J)*x2 gives the error equation (paper eq. iierr)
//   xt2' = -(th1+k1)/J*xt2 - phi(xh2)'*tht/J -
//   th2/J*(tanh(vt*xh2)-tanh(vt*x2)).
// Controller: v = xh2, thh as above. Start: x = (0, 0), x2I(0) = -(k1/J)*x1(0)
// (so xh2(0) = 0 = x2(0)), thI(0) = thh(0) - beta(x1(0), x2I(0)).
// ---------------------------------------------------------------------------
inline PlainResult RunIi(const PlainConfig& c) {
  const double h = c.h;
  const long n = std::llround(c.T / h);
  const double k1 = c.k1, g1 = c.g1, g2 = c.g2;
  const double k1_over_j = k1 / kJ;
  const double beta2_scale = -g2 * kJ / (k1 * kVt);  // factor of beta2
  const double dbeta2_scale = -g2 * (kJ / k1);       // factor of dbeta2/dx2I

  // beta(x1, x2I) as written above.
  auto beta1_of = [&](double x1v, double x2iv) {
    return -g1 * (x2iv * x1v + k1 * x1v * x1v / (2.0 * kJ));
  };
  auto beta2_of = [&](double x1v, double x2iv) {
    const double xh2v = x2iv + k1_over_j * x1v;
    return beta2_scale * (LnCosh(kVt * xh2v) - LnCosh(kVt * x2iv));
  };

  double x1 = 0.0, x2 = 0.0;     // plant
  double x2i = -k1_over_j * x1;  // observer
  double thi1 = c.thh0_1 - beta1_of(x1, x2i);
  double thi2 = c.thh0_2 - beta2_of(x1, x2i);
  Trapezoid q;
  q.h = h;
  q.k_first = FirstWindowIndex(c.t_from, h);
  long steps = 0;
  bool diverged = false;

  for (long k = 0; k <= n; ++k) {
    if (Bad(x1) || Bad(x2) || Bad(x2i) || Bad(thi1) || Bad(thi2)) {
      diverged = true;
      break;
    }
    // Observer outputs at (t_k, s_k).
    const double xh2 = x2i + k1_over_j * x1;
    const double thh1 = thi1 + beta1_of(x1, x2i);
    const double thh2 = thi2 + beta2_of(x1, x2i);

    const double t = static_cast<double>(k) * h;
    const Reference r = EvalReference(t);
    const double u = Control(c.kp, c.kv, x1, xh2, thh1, thh2, r);
    q.Add(k, t, x1 - r.xd, u);
    if (k == n) break;  // last grid point: metrics only, no step

    // Plant right-hand side.
    const double dx1 = x2;
    const double dx2 = Accel(u, x1, x2, kTh1, kTh2);
    // Observer right-hand side.
    const double tanh_xh2 = std::tanh(kVt * xh2);
    const double dx2i = Accel(u, x1, xh2, thh1, thh2) - k1_over_j * xh2;
    const double dbeta1_dx2i = -g1 * x1;
    const double dbeta2_dx2i = dbeta2_scale * (tanh_xh2 - std::tanh(kVt * x2i));
    const double dthi1 = g1 * xh2 * xh2 - dbeta1_dx2i * dx2i;
    const double dthi2 = g2 * tanh_xh2 * xh2 - dbeta2_dx2i * dx2i;

    // One explicit Euler step for the whole closed loop.
    x1 += h * dx1;
    x2 += h * dx2;
    x2i += h * dx2i;
    thi1 += h * dthi1;
    thi2 += h * dthi2;
    ++steps;
  }
  return {q.ise, q.itae, q.isc, steps, diverged};
}

}  // namespace plain_detail

// Runs the closed loop of c.scheme. Preconditions: h > 0, T >= 0 (finite);
// otherwise returns NaN metrics, steps = 0, diverged = true.
inline PlainResult RunPlain(const PlainConfig& c) {
  if (!(c.h > 0.0) || !(c.T >= 0.0) || !std::isfinite(c.T / c.h)) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    return {nan, nan, nan, 0, true};
  }
  switch (c.scheme) {
    case PlainScheme::kStaSign:
      return plain_detail::RunSta<false>(c);
    case PlainScheme::kStaBoundaryLayer:
      return plain_detail::RunSta<true>(c);
    case PlainScheme::kIi:
      return plain_detail::RunIi(c);
  }
  return plain_detail::RunSta<false>(c);  // unreachable
}

}  // namespace obsverify::independent

#endif  // OBSVERIFY_TESTS_INDEPENDENT_PLAIN_CLOSED_LOOP_H_
