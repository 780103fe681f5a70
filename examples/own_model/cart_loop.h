// A system that is not the paper's, written against obsverify's model interface
// (docs/extending.md): a cart with viscous and Coulomb friction, a first-order sliding-mode
// observer of its velocity from the measured position, and a PD tracking law.
//
//   plant      x1' = x2,   m x2' = u - b x2 - Fc sign(x2)
//   observer   eo = xh1 - x1,   xh1' = xh2 - k1 sign(eo),   m xh2' = u - b xh2 - m k2 sign(eo)
//              (the observer knows m and b, not the Coulomb friction)
//   control    u = kp (r - x1) + kd (r' - xh2),   r = A sin(w t)
//
// Two switching surfaces: x2 = 0 (Coulomb), crossed transversally while the cart tracks r
// (at a reversal |u| ~ m A w^2 > Fc, so it never sticks), and eo = 0. On eo = 0,
// eo' = e2 - k1 sigma with e2 = xh2 - x2, so where |e2| < k1 both sides push onto the surface
// and the observer slides (Filippov): sigma_eq = e2 / k1, and on the surface
//   e2' = -(b/m + k2/k1) e2 + (Fc/m) sign(x2),
// so the velocity error settles to (Fc/m) / (b/m + k2/k1) in magnitude: the price of the
// friction the observer does not model.
#pragma once

#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <span>

#include "models/switching_mode.h"  // the witness slots the CVODE solvers know

namespace own_model {

// What the solvers hand to the integrand and to a recording at one instant: anything.
struct CartOutputs {
  double e1 = 0;  // x1 - r
  double u = 0;
  double e2 = 0;  // xh2 - x2, the velocity estimation error
};

struct CartParams {
  double m = 1.0, b = 0.5, Fc = 0.3;  // kg, N s/m, N
  double k1 = 2.0, k2 = 20.0;         // observer
  double kp = 25.0, kd = 10.0;        // PD
  double A = 1.0, w = 2.0;            // reference, m and rad/s
  double xh1_0 = 0.05, xh2_0 = 0.5;   // initial observer state (the cart starts at rest at 0)
};

inline double Sign(double v) { return (v > 0) - (v < 0); }  // sign(0) = 0

class CartLoop {
 public:
  // ----- Required by every solver (SimulableSystem) -----
  static constexpr int kSize = 4;  // (x1, x2, xh1, xh2)
  using State = std::array<double, kSize>;

  explicit CartLoop(const CartParams& p) : p_(p) {}
  State initial_state() const { return x0_ ? *x0_ : State{0.0, 0.0, p_.xh1_0, p_.xh2_0}; }
  // The round-off ensemble starts the same loop from a nudged state.
  CartLoop WithInitialState(const State& x0) const {
    CartLoop c(p_);
    c.x0_ = x0;
    return c;
  }

  // Outputs at (t, x) and, when dxdt is non-null, the derivatives: the free right-hand side,
  // with sign(0) = 0 (what the fixed-step solvers and dopri5 integrate).
  CartOutputs Evaluate(double t, const State& x, State* dxdt) const {
    return Rhs(t, x, Sign(x[1]), Sign(x[2] - x[0]), false, dxdt);
  }

  // ----- Optional: switching surfaces, for CVODE's root location (HybridSystem) -----
  // The held branches: coulomb = sign(x2), branch = sign(eo), sliding on eo = 0. `branch` and
  // `sliding` are the names the solvers read.
  struct Mode {
    int coulomb = 0;
    int branch = 0;
    bool sliding = false;
  };
  // Slots as the solvers number them (models/switching_mode.h): the observer's surface must
  // be kWitnessSurface (2) and the sliding exit kWitnessSlidingLow (3); the others are free.
  static constexpr int kCoulombWitness = 0;
  static constexpr int kNumWitnesses = 4;

  CartOutputs EvaluateInMode(const Mode& m, double t, const State& x, State* dxdt) const {
    return Rhs(t, x, m.coulomb, m.branch, m.sliding, dxdt);
  }
  // Zero crossings of these end the held mode (CVODE root functions).
  void CalcWitnesses(const Mode& m, double t, const State& x, std::span<double, 4> g) const {
    g[kCoulombWitness] = x[1];
    g[1] = 1.0;  // unused
    if (m.sliding) {
      const double s = EquivalentSigma(t, x);
      g[obsverify::kWitnessSurface] = 1.0 - s;
      g[obsverify::kWitnessSlidingLow] = 1.0 + s;
    } else {
      g[obsverify::kWitnessSurface] = x[2] - x[0];
      g[obsverify::kWitnessSlidingLow] = 1.0;
    }
  }
  // The mode of the free right-hand side at (t, x). On a surface, the side the motion goes to;
  // 0 where both sides attract (the solver then asks SlidingAdmissible). Never `sliding`.
  Mode ModeAt(double t, const State& x) const {
    Mode m;
    const double u = Control(t, x);
    m.coulomb = x[1] != 0 ? static_cast<int>(Sign(x[1])) : static_cast<int>(Sign(u));
    const double eo = x[2] - x[0], e2 = x[3] - x[1];
    m.branch = eo != 0 ? static_cast<int>(Sign(eo)) : (e2 > p_.k1 ? 1 : e2 < -p_.k1 ? -1 : 0);
    return m;
  }
  Mode ModeAfterWitness(Mode m, int slot, int direction) const {
    if (slot == kCoulombWitness) {
      m.coulomb = direction;
    } else if (slot == obsverify::kWitnessSurface) {
      if (m.sliding) {
        m.sliding = false;  // sigma_eq reached +1
        m.branch = 1;
      } else {
        m.branch = direction;
      }
    } else if (slot == obsverify::kWitnessSlidingLow && m.sliding) {
      m.sliding = false;  // sigma_eq reached -1
      m.branch = -1;
    }
    return m;
  }
  bool ModeHolds(const Mode& m, double t, const State& x) const {
    const Mode free = ModeAt(t, x);
    if (free.coulomb != m.coulomb) return false;
    return m.sliding || free.branch == 0 || free.branch == m.branch;
  }

  // ----- Optional: Filippov sliding on the observer's surface (SlidingSystem) -----
  bool HasSwitchingSurface() const { return true; }
  double SlidingResidual(const State& x) const { return x[3] - x[1]; }  // e2, for messages
  double EquivalentSigma(double /*t*/, const State& x) const { return (x[3] - x[1]) / p_.k1; }
  bool SlidingAdmissible(double t, const State& x) const {
    return std::abs(EquivalentSigma(t, x)) < 1.0;
  }
  // How far eo moves away after a crossing before it comes back: a first-order sliding mode
  // comes back at once when admissible (no Zeno bounces as in the second-order STA).
  double NextExcursion(double t, const State& x) const {
    return SlidingAdmissible(t, x) ? 0.0 : std::numeric_limits<double>::infinity();
  }
  double SurfaceScale(const State& x) const { return std::max(std::abs(x[0]), std::abs(x[2])); }
  void ProjectOntoSlidingSet(State* x) const { (*x)[2] = (*x)[0]; }  // xh1 = x1; e2 is free

  // The reference, for a caller's own checks.
  double Reference(double t) const { return p_.A * std::sin(p_.w * t); }

 private:
  double Control(double t, const State& x) const {
    return p_.kp * (Reference(t) - x[0]) + p_.kd * (p_.A * p_.w * std::cos(p_.w * t) - x[3]);
  }

  CartOutputs Rhs(double t, const State& x, double coulomb, double sigma, bool sliding,
                  State* dxdt) const {
    const double u = Control(t, x);
    if (sliding) sigma = EquivalentSigma(t, x);
    if (dxdt != nullptr) {
      (*dxdt)[0] = x[1];
      (*dxdt)[1] = (u - p_.b * x[1] - p_.Fc * coulomb) / p_.m;
      (*dxdt)[2] = x[3] - p_.k1 * sigma;
      (*dxdt)[3] = (u - p_.b * x[3]) / p_.m - p_.k2 * sigma;
    }
    return {x[0] - Reference(t), u, x[3] - x[1]};
  }

  CartParams p_;
  std::optional<State> x0_;
};

// What the run integrates (solvers/integrators/integrand.h): ISE, ITAE, ISC of the cart, and the
// observer's ISE of the velocity error.
struct CartMetrics {
  static constexpr int kSize = 4;
  std::array<double, kSize> operator()(double t, const CartOutputs& y) const {
    return {y.e1 * y.e1, t * std::abs(y.e1), y.u * y.u, y.e2 * y.e2};
  }
};

}  // namespace own_model
