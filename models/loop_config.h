// A plain configuration struct for one closed loop (Ceres style: options validate themselves
// up front), and the single place that turns it into a concrete ClosedLoop<Observer>.
#pragma once

#include <array>
#include <limits>
#include <optional>
#include <string>
#include <string_view>

#include "models/closed_loop.h"
#include "models/ii_observer.h"
#include "models/sta_implicit_observer.h"
#include "models/sta_observer.h"
#include "models/timed_kick.h"

namespace obsverify {

// kStaImplicit: the sign STA with the injection taken implicitly (docs/model.md §1.5).
enum class Scheme { kIi, kStaSign, kStaBoundaryLayer, kStaImplicit };

// "ii", "sta-sign", "sta-bl", "sta-implicit"
std::optional<Scheme> ParseScheme(std::string_view name);
std::string_view SchemeName(Scheme scheme);
inline bool IsSta(Scheme s) { return s != Scheme::kIi; }

struct LoopConfig {
  Scheme scheme = Scheme::kStaSign;
  PlantParams plant = PlantParams::Pendulum();
  ReferenceKind reference = ReferenceKind::kPaper;
  ControlGains gains;  // kp, kv
  // STA (docs/model.md §1.4).
  double L = 15;
  double nu = 5;
  // The sampling step h that sets the boundary-layer width nu*h; the simulator fills it in
  // from the Euler step when it is left unset.
  double layer_h = std::numeric_limits<double>::quiet_NaN();
  std::optional<std::array<double, 2>> prior;  // thb; default the plant's (th1, th2)
  // Both observers: initial velocity estimate xh2(0).
  double xh2_0 = 0;
  // STA: initial output error eo(0) = xh1(0) - x1(0). A perturbation of a few ulps breaks the
  // exact invariance of the sign STA the way round-off does in an implementation whose plant
  // and observer are not evaluated identically (the round-off study uses it).
  double eo_0 = 0;
  // I&I (docs/model.md §1.6).
  std::array<double, 2> thh_0{0.0, 0.0};
  double k1 = 1;
  std::array<double, 2> gamma{0.03, 1.0};
  // Plant start x(0).
  std::array<double, 2> x0{0.0, 0.0};
  // A perturbation at a time during the run (models/timed_kick.h); inactive by default.
  TimedKick kick;

  bool IsValid(std::string* error) const;
  std::array<double, 2> EffectivePrior() const {
    return prior.value_or(std::array<double, 2>{plant.th1, plant.th2});
  }
};

StaObserver MakeStaObserver(const LoopConfig& c);
IiObserver MakeIiObserver(const LoopConfig& c);
ClosedLoop<StaObserver> MakeStaLoop(const LoopConfig& c);
ClosedLoop<IiObserver> MakeIiLoop(const LoopConfig& c);
// The sign-STA loop with the discrete implicit observer update (docs/model.md §1.5).
StaImplicitLoop MakeStaImplicitLoop(const LoopConfig& c);

// Calls f(loop) with the concrete closed loop of the configured scheme: the scheme is chosen
// once per run, so the solver is instantiated on a concrete type and the hot loop has no
// indirect call. Precondition: c.IsValid().
template <class F>
decltype(auto) VisitClosedLoop(const LoopConfig& c, F&& f) {
  if (c.scheme == Scheme::kIi) return f(MakeIiLoop(c));
  if (c.scheme == Scheme::kStaImplicit) return f(MakeStaImplicitLoop(c));
  return f(MakeStaLoop(c));
}

}  // namespace obsverify
