#include "models/loop_config.h"

#include <cmath>
#include <string>

#include "models/enum_names.h"
#include "models/field_message.h"

namespace obsverify {
namespace {

// The kick's own checks; the solver and the horizon are Simulate()'s (solvers/loop/simulate.cc).
bool KickIsValid(const TimedKick& kick, int state_size, std::string* error) {
  if (!kick.active()) return true;
  if (!(IsFinite(kick.t) && kick.t >= 0))
    return FailValidation(error,
                          FieldMessage("LoopConfig::kick.t", kick.t, "must be finite and >= 0"));
  if (!(kick.state >= 0 && kick.state < state_size))
    return FailValidation(
        error, FieldMessage("LoopConfig::kick.state", static_cast<double>(kick.state),
                            state_size == 4 ? "must be a state of the STA loop, 0 to 3"
                                            : "must be a state of the I&I loop, 0 to 4"));
  if (!(IsFinite(kick.size) && kick.size >= 0 && kick.size <= 1e-3))
    return FailValidation(error,
                          FieldMessage("LoopConfig::kick.size", kick.size,
                                       "must be >= 0 and <= 1e-3 (0: one unit of round-off)"));
  if (!(kick.sign == 1 || kick.sign == -1))
    return FailValidation(error,
                          FieldMessage("LoopConfig::kick.sign", kick.sign, "must be +1 or -1"));
  if (!(IsFinite(kick.scale) && kick.scale > 0))
    return FailValidation(error, FieldMessage("LoopConfig::kick.scale", kick.scale, "must be > 0"));
  return true;
}

}  // namespace

// The schemes' names, each written once (the parse and the name read the same table).
constexpr EnumNames<Scheme, 4> kSchemeNames{{{Scheme::kIi, "ii"},
                                             {Scheme::kStaSign, "sta-sign"},
                                             {Scheme::kStaBoundaryLayer, "sta-bl"},
                                             {Scheme::kStaImplicit, "sta-implicit"}}};
static_assert(NamesAreUnique(kSchemeNames));

std::optional<Scheme> ParseScheme(std::string_view name) { return FromName(kSchemeNames, name); }

std::string_view SchemeName(Scheme scheme) { return NameOf(kSchemeNames, scheme, "?"); }

bool LoopConfig::IsValid(std::string* error) const {
  const PlantParams& p = plant;
  auto finite = [&](std::string_view field, double x) {
    return IsFinite(x) || FailValidation(error, FieldMessage(field, x, "must be finite"));
  };
  auto positive = [&](std::string_view field, double x) {
    return (IsFinite(x) && x > 0) || FailValidation(error, FieldMessage(field, x, "must be > 0"));
  };
  auto finite_pair = [&](std::string_view field, const std::array<double, 2>& x) {
    return (IsFinite(x[0]) && IsFinite(x[1])) ||
           FailValidation(error, FieldMessage(field, x, "must be two finite numbers"));
  };
  if (!positive("LoopConfig::plant.J", p.J) || !positive("LoopConfig::plant.u_max", p.u_max) ||
      !finite("LoopConfig::plant.th1", p.th1) || !finite("LoopConfig::plant.th2", p.th2) ||
      !finite("LoopConfig::plant.mlg", p.mlg) || !finite("LoopConfig::plant.vt", p.vt))
    return false;
  if (!finite("LoopConfig::gains.kp", gains.kp) || !finite("LoopConfig::gains.kv", gains.kv))
    return false;
  if (!finite_pair("LoopConfig::x0", x0) || !finite("LoopConfig::xh2_0", xh2_0) ||
      !finite("LoopConfig::eo_0", eo_0))
    return false;
  // The closed-loop state: the plant's (x1, x2), then the observer's (STA 2, I&I 3).
  if (!KickIsValid(kick, IsSta(scheme) ? 4 : 5, error)) return false;
  if (IsSta(scheme)) {
    if (!positive("LoopConfig::L", L)) return false;
    if (prior && !finite_pair("LoopConfig::prior", *prior)) return false;
    if (scheme == Scheme::kStaBoundaryLayer) {
      if (!positive("LoopConfig::nu", nu)) return false;
      if (std::isnan(layer_h))
        return FailValidation(
            error,
            FieldMessage("LoopConfig::layer_h", "the boundary layer needs a sampling step h > 0"));
      if (!positive("LoopConfig::layer_h", layer_h)) return false;
    }
  } else {
    if (!positive("LoopConfig::k1", k1)) return false;
    if (!(IsFinite(gamma[0]) && IsFinite(gamma[1]) && gamma[0] >= 0 && gamma[1] >= 0))
      return FailValidation(
          error, FieldMessage("LoopConfig::gamma", gamma, "must be two finite numbers >= 0"));
    if (!finite_pair("LoopConfig::thh_0", thh_0)) return false;
    if (!(p.vt != 0))
      return FailValidation(
          error, FieldMessage("LoopConfig::plant.vt", p.vt, "the I&I observer needs vt != 0"));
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
