#include "models/loop_config.h"

#include <cmath>
#include <string>

namespace obsverify {
namespace {

bool Fail(std::string* error, std::string message) {
  if (error != nullptr) *error = std::move(message);
  return false;
}

bool Finite(double x) { return std::isfinite(x); }

}  // namespace

std::optional<Scheme> ParseScheme(std::string_view name) {
  if (name == "ii") return Scheme::kIi;
  if (name == "sta-sign") return Scheme::kStaSign;
  if (name == "sta-bl") return Scheme::kStaBoundaryLayer;
  if (name == "sta-implicit") return Scheme::kStaImplicit;
  return std::nullopt;
}

std::string_view SchemeName(Scheme scheme) {
  switch (scheme) {
    case Scheme::kIi:
      return "ii";
    case Scheme::kStaSign:
      return "sta-sign";
    case Scheme::kStaBoundaryLayer:
      return "sta-bl";
    case Scheme::kStaImplicit:
      return "sta-implicit";
  }
  return "?";
}

bool LoopConfig::IsValid(std::string* error) const {
  const PlantParams& p = plant;
  if (!(Finite(p.J) && p.J > 0)) return Fail(error, "plant inertia J must be > 0");
  if (!(Finite(p.u_max) && p.u_max > 0)) return Fail(error, "saturation limit must be > 0");
  if (!(Finite(p.th1) && Finite(p.th2) && Finite(p.mlg) && Finite(p.vt)))
    return Fail(error, "plant parameters must be finite");
  if (!(Finite(gains.kp) && Finite(gains.kv)))
    return Fail(error, "--kp and --kv must be finite numbers");
  if (!Finite(x0[0]) || !Finite(x0[1]) || !Finite(xh2_0) || !Finite(eo_0))
    return Fail(error, "initial states must be finite");
  if (IsSta(scheme)) {
    if (!(Finite(L) && L > 0)) return Fail(error, "--L must be > 0 (observer gain bound)");
    if (prior && !(Finite((*prior)[0]) && Finite((*prior)[1])))
      return Fail(error, "--prior must be two finite numbers");
    if (scheme == Scheme::kStaBoundaryLayer) {
      if (!(Finite(nu) && nu > 0)) return Fail(error, "--nu must be > 0");
      if (!(Finite(layer_h) && layer_h > 0))
        return Fail(error, "the boundary layer needs a sampling step h > 0 (--dt)");
    }
  } else {
    if (!(Finite(k1) && k1 > 0)) return Fail(error, "--k1 must be > 0");
    if (!(Finite(gamma[0]) && Finite(gamma[1]) && gamma[0] >= 0 && gamma[1] >= 0))
      return Fail(error, "--gamma must be two finite numbers >= 0");
    if (!(Finite(thh_0[0]) && Finite(thh_0[1])))
      return Fail(error, "--thh-0 must be two finite numbers");
    if (!(p.vt != 0)) return Fail(error, "the I&I observer needs vt != 0");
  }
  return true;
}

StaObserver MakeStaObserver(const LoopConfig& c) {
  StaObserver::Params sp;
  sp.L = c.L;
  sp.switching =
      c.scheme == Scheme::kStaBoundaryLayer ? Switching::kBoundaryLayer : Switching::kSign;
  sp.layer_width = c.nu * c.layer_h;
  sp.prior = c.EffectivePrior();
  return StaObserver(c.plant, sp);
}

IiObserver MakeIiObserver(const LoopConfig& c) {
  IiObserver::Params ip;
  ip.k1 = c.k1;
  ip.gamma = c.gamma;
  return IiObserver(c.plant, ip);
}

ClosedLoop<StaObserver> MakeStaLoop(const LoopConfig& c) {
  const StaObserver obs = MakeStaObserver(c);
  const auto z0 = obs.InitialState(c.x0[0] + c.eo_0, c.xh2_0);
  return ClosedLoop<StaObserver>(c.plant, c.gains, Reference(c.reference), obs,
                                 {c.x0[0], c.x0[1], z0[0], z0[1]});
}

ClosedLoop<IiObserver> MakeIiLoop(const LoopConfig& c) {
  const IiObserver obs = MakeIiObserver(c);
  const auto z0 = obs.InitialState(c.x0[0], c.xh2_0, c.thh_0);
  return ClosedLoop<IiObserver>(c.plant, c.gains, Reference(c.reference), obs,
                                {c.x0[0], c.x0[1], z0[0], z0[1], z0[2]});
}

StaImplicitLoop MakeStaImplicitLoop(const LoopConfig& c) {
  // MakeStaObserver gives the sign switching for sta-implicit: its continuous-time system is
  // the sign STA.
  const StaObserver obs = MakeStaObserver(c);
  const auto z0 = obs.InitialState(c.x0[0] + c.eo_0, c.xh2_0);
  return StaImplicitLoop(c.plant, c.gains, Reference(c.reference), obs,
                         {c.x0[0], c.x0[1], z0[0], z0[1]});
}

}  // namespace obsverify
