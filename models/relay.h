// The relay system of docs/model.md, "The relay model": x' = -k sign(x) + d(t) with
// d(t) = d_amp sin(d_freq t), the canonical chattering example of sliding-mode numerics.
//
// Schemes (RelayScheme): `sign`, the discontinuous right-hand side (explicit Euler with
// sign(0) = 0; CVODE locates x = 0 as a root and follows Filippov sliding on it while
// |d| < k); `bl`, sign replaced by sat(x / phi) with phi = nu h; `implicit`, the implicit
// (set-valued) Euler map in closed form on the euler grid (RelayImplicitEulerIntegrator).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <span>
#include <string>
#include <string_view>

#include "models/linearization.h"
#include "models/parameter_table.h"
#include "models/switching_mode.h"

namespace obsverify {

enum class RelayScheme { kSign, kBl, kImplicit };

struct RelayConfig {
  RelayScheme scheme = RelayScheme::kSign;
  double k = 1;       // relay gain
  double x0 = 1;      // x(0)
  double nu = 5;      // boundary-layer width in steps: phi = nu h
  double d_amp = 0;   // disturbance amplitude
  double d_freq = 1;  // disturbance angular frequency
};

std::string_view RelaySchemeName(RelayScheme scheme);
// The rows of the relay's parameter table (docs/parameters.md).
std::span<const Parameter<RelayConfig>> RelayParameters();
// The relay's own validation beyond its rows; messages name the row's key.
bool RelayConfigIsValid(const RelayConfig& config, std::string* error);

// What the metrics and the recording read at one instant.
struct RelayOutputs {
  double x = 0;  // the state (the ise integrand)
  double u = 0;  // the applied relay term -k sigma
  double d = 0;  // the disturbance d(t)
};

// The right-hand side of one realised scheme: kSign or kBl (kImplicit is the map of
// RelayImplicitEulerIntegrator; as a right-hand side it is kSign, with the Filippov value
// sigma = clamp(d / k) at x = 0 that the implicit map selects there).
class RelaySystem {
 public:
  static constexpr int kSize = 1;
  using State = std::array<double, kSize>;
  using Mode = SwitchingMode;
  // Slots of models/switching_mode.h: 0 and 1 (saturation) are always inactive.
  static constexpr int kNumWitnesses = 4;

  // phi: the boundary-layer width (kBl only).
  RelaySystem(const RelayConfig& config, RelayScheme scheme, double phi)
      : k_(config.k),
        d_amp_(config.d_amp),
        d_freq_(config.d_freq),
        phi_(phi),
        scheme_(scheme),
        x0_{config.x0} {}

  const State& initial_state() const { return x0_; }
  RelayScheme scheme() const { return scheme_; }
  double k() const { return k_; }
  double phi() const { return phi_; }
  double Disturbance(double t) const { return d_amp_ * std::sin(d_freq_ * t); }
  double DisturbanceRate(double t) const { return d_amp_ * d_freq_ * std::cos(d_freq_ * t); }

  RelayOutputs Evaluate(double t, const State& x, State* dxdt) const {
    return EvaluateImpl<false>(Mode{}, t, x, dxdt);
  }
  RelayOutputs EvaluateInMode(const Mode& mode, double t, const State& x, State* dxdt) const {
    return EvaluateImpl<true>(mode, t, x, dxdt);
  }

  bool HasSwitchingSurface() const { return scheme_ != RelayScheme::kBl; }

  void CalcWitnesses(const Mode& mode, double t, const State& x,
                     std::span<double, kNumWitnesses> g) const {
    g[kWitnessSaturationHigh] = g[kWitnessSaturationLow] = 1.0;
    if (!HasSwitchingSurface()) {
      g[kWitnessSurface] = g[kWitnessSlidingLow] = 1.0;
    } else if (mode.sliding) {
      const double s = EquivalentSigma(t, x);
      g[kWitnessSurface] = 1.0 - s;
      g[kWitnessSlidingLow] = 1.0 + s;
    } else {
      g[kWitnessSurface] = x[0];
      g[kWitnessSlidingLow] = 1.0;
    }
  }

  // The branch is sign(x); 0 on x = 0, where the solver decides with SlidingAdmissible().
  Mode ModeAt(double /*t*/, const State& x) const {
    Mode m;
    if (HasSwitchingSurface()) m.branch = (x[0] > 0) - (x[0] < 0);
    return m;
  }

  Mode ModeAfterWitness(Mode mode, int slot, int direction) const {
    if (slot == kWitnessSurface) {
      if (mode.sliding) {
        mode.sliding = false;  // d reached k: x leaves upwards
        mode.branch = 1;
      } else {
        mode.branch = direction > 0 ? 1 : -1;
      }
    } else if (slot == kWitnessSlidingLow && mode.sliding) {
      mode.sliding = false;  // d reached -k
      mode.branch = -1;
    }
    return mode;
  }

  bool ModeHolds(const Mode& mode, double t, const State& x) const {
    if (mode.sliding) return true;
    const Mode m = ModeAt(t, x);
    return m.branch == 0 || m.branch == mode.branch;
  }

  // Filippov sliding on x = 0: the relay takes its equivalent value sigma_eq = d / k, which
  // keeps x' = 0; possible while |sigma_eq| < 1.
  double SlidingResidual(const State& x) const { return x[0]; }
  double EquivalentSigma(double t, const State& /*x*/) const { return Disturbance(t) / k_; }
  bool SlidingAdmissible(double t, const State& x) const {
    return HasSwitchingSurface() && std::abs(EquivalentSigma(t, x)) < 1.0;
  }
  // First-order sliding: after a crossing with |d| < k the relay turns x back at once, so
  // there is no further excursion to resolve.
  double NextExcursion(double t, const State& x) const {
    return SlidingAdmissible(t, x) ? 0.0 : std::numeric_limits<double>::infinity();
  }
  double SurfaceScale(const State& x) const { return std::abs(x[0]); }
  void ProjectOntoSlidingSet(State* x) const { (*x)[0] = 0.0; }

  void operator()(const State& x, State& dxdt, double t) const { Evaluate(t, x, &dxdt); }

 private:
  template <bool kHeld>
  RelayOutputs EvaluateImpl(const Mode& mode, double t, const State& x, State* dxdt) const {
    RelayOutputs out;
    out.x = x[0];
    out.d = Disturbance(t);
    double rate;
    if (kHeld && mode.sliding) {
      // Written as 0 rather than -k (d / k) + d, so that x = 0 is kept bit for bit.
      out.u = -out.d;
      rate = 0.0;
    } else {
      double sigma;
      if (scheme_ == RelayScheme::kBl) {
        sigma = std::clamp(x[0] / phi_, -1.0, 1.0);
      } else if (kHeld) {
        sigma = mode.branch;
      } else if (x[0] != 0.0) {
        sigma = x[0] > 0 ? 1.0 : -1.0;
      } else {
        sigma = scheme_ == RelayScheme::kImplicit ? std::clamp(out.d / k_, -1.0, 1.0) : 0.0;
      }
      out.u = -k_ * sigma;
      rate = out.u + out.d;
    }
    if (dxdt != nullptr) (*dxdt)[0] = rate;
    return out;
  }

  double k_, d_amp_, d_freq_, phi_;
  RelayScheme scheme_;
  State x0_;
};

// The Jacobian of the held piece: 0 for the relay off x = 0 and on the sliding set, -k / phi
// inside the boundary layer; df/dt = d'(t) except while sliding (x' = 0 there).
inline void Linearize(const RelaySystem& s, const RelaySystem::Mode& mode, double t,
                      const RelaySystem::State& x, Linearization<RelaySystem::kSize>* lin) {
  *lin = {};
  if (s.scheme() == RelayScheme::kBl) {
    if (std::abs(x[0]) < s.phi()) lin->dfdx[0][0] = -s.k() / s.phi();
    lin->dfdt[0] = s.DisturbanceRate(t);
    lin->dudx[0] = lin->dfdx[0][0];
  } else if (!mode.sliding) {
    lin->dfdt[0] = s.DisturbanceRate(t);
  } else {
    lin->dudt = -s.DisturbanceRate(t);
  }
}

// The implicit (set-valued) Euler step in closed form: with z = x + h d(t), the inclusion
// x+ in z - k h Sign(x+) has the unique solution 0 if |z| <= k h, else z - k h sign(z).
// Returns the applied relay term u = -k sigma of the step: sigma = z / (k h) in the band,
// sign(z) outside it.
inline double RelayImplicitStep(double k, double h, double d, double* x) {
  const double z = *x + h * d;
  const double kh = k * h;
  if (std::abs(z) <= kh) {
    *x = 0.0;
    return -z / h;
  }
  *x = z > 0 ? z - kh : z + kh;
  return z > 0 ? -k : k;
}

}  // namespace obsverify
