#include "solvers/simulation_options.h"

#include <cmath>
#include <cstdio>

#include "models/enum_names.h"
#include "models/field_message.h"
#include "solvers/solver_registry.h"

namespace obsverify {

std::string DivergenceMessage(double bound) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", bound);
  return std::string("a state left the bound |x| <= ") + text + " or became non-finite";
}

long GridSteps(double t, double h) {
  if (!(h > 0) || !std::isfinite(t / h)) return -1;
  const double n = std::round(t / h);
  // Checked before the conversion: a double beyond the range of long has no long value.
  if (!(std::abs(n) <= static_cast<double>(kMaxGridSteps))) return -1;
  if (std::abs(n * h - t) > 1e-9 * std::max(1.0, std::abs(t))) return -1;
  return static_cast<long>(n);
}

long KickStep(double t, double h) {
  if (!(h > 0) || !(t >= 0) || !std::isfinite(t / h)) return -1;
  const double k = std::ceil(t / h - 1e-9);
  if (!(k <= static_cast<double>(kMaxGridSteps))) return -1;
  return std::max(0L, static_cast<long>(k));
}

bool KickFitsOptions(const TimedKick& kick, const SimulationOptions& options, std::string* error) {
  if (!kick.active()) return true;
  auto fail = [&](std::string m) {
    if (error != nullptr) *error = std::move(m);
    return false;
  };
  const std::optional<SolverId> id = ParseSolver(options.solver);
  if (!(id == SolverId::kEuler || id == SolverId::kOdeintEuler || id == SolverId::kRk4 ||
        id == SolverId::kSampled))
    return fail(
        "a kick at a time needs a fixed-step solver (euler, odeint-euler, rk4, sampled); "
        "got '" +
        options.solver + "'");
  const long k = KickStep(kick.t, options.dt);
  if (!(k >= 0 && k < GridSteps(options.T, options.dt)))
    return fail(FieldMessage("LoopConfig::kick.t", kick.t,
                             "must be before the last step of the horizon SimulationOptions::T = " +
                                 ShortestNumber(options.T)));
  return true;
}

constexpr EnumNames<JacobianSource, 2> kJacobianSourceNames{
    {{JacobianSource::kAnalytic, "analytic"}, {JacobianSource::kDifferenceQuotient, "dq"}}};
static_assert(NamesAreUnique(kJacobianSourceNames));

std::optional<JacobianSource> ParseJacobianSource(std::string_view name) {
  return FromName(kJacobianSourceNames, name);
}

std::string_view JacobianSourceName(JacobianSource source) {
  return NameOf(kJacobianSourceNames, source, "analytic");
}

bool SimulationOptions::IsValid(std::string* error) const {
  auto fail = [&](std::string m) {
    if (error != nullptr) *error = std::move(m);
    return false;
  };
  const SolverInfo* info = FindSolver(solver);
  if (info == nullptr) {
    std::string names;
    for (const SolverInfo& s : Solvers())
      names += (names.empty() ? "" : ", ") + std::string(s.name);
    return fail(
        FieldMessage("SimulationOptions::solver", solver, "unknown solver (known: " + names + ")"));
  }
  if (!(std::isfinite(T) && T > 0))
    return fail(FieldMessage("SimulationOptions::T", T, "must be > 0"));
  if (!(std::isfinite(t_from) && t_from >= 0 && t_from < T))
    return fail(FieldMessage("SimulationOptions::t_from", t_from,
                             "must be >= 0 and < SimulationOptions::T = " + ShortestNumber(T)));
  if (!std::isnan(sup_from) && !(std::isfinite(sup_from) && sup_from >= 0 && sup_from < T))
    return fail(FieldMessage("SimulationOptions::sup_from", sup_from,
                             "must be >= 0 and < SimulationOptions::T = " + ShortestNumber(T)));
  if (!(divergence_bound > 0))
    return fail(
        FieldMessage("SimulationOptions::divergence_bound", divergence_bound, "must be > 0"));
  if (!(max_steps > 0))
    return fail(FieldMessage("SimulationOptions::max_steps", static_cast<double>(max_steps),
                             "must be > 0"));
  if (info->uses_tolerances) {
    if (!(std::isfinite(rtol) && rtol > 0))
      return fail(FieldMessage("SimulationOptions::rtol", rtol, "must be > 0"));
    if (!(std::isfinite(atol) && atol > 0))
      return fail(FieldMessage("SimulationOptions::atol", atol, "must be > 0"));
  }
  if (info->kind == SolverKind::kSampled && !IsAdvanceSolver(plant_solver)) {
    return fail(FieldMessage("SimulationOptions::plant_solver", plant_solver,
                             "unknown solver (known: " + AdvanceSolverNames() + ")"));
  }
  if (info->fixed_step) {
    if (std::isnan(dt))
      return fail(FieldMessage("SimulationOptions::dt",
                               "solver '" + solver + "' is fixed-step and needs a step"));
    if (!(std::isfinite(dt) && dt > 0))
      return fail(FieldMessage("SimulationOptions::dt", dt, "must be > 0"));
    if (!(T / dt <= static_cast<double>(kMaxGridSteps)))
      return fail(
          FieldMessage("SimulationOptions::T", T,
                       "is more than 2e9 steps SimulationOptions::dt = " + ShortestNumber(dt)));
    const long n = GridSteps(T, dt);
    if (n < 1)
      return fail(FieldMessage(
          "SimulationOptions::T", T,
          "must be a whole number of steps SimulationOptions::dt = " + ShortestNumber(dt)));
    if (GridSteps(t_from, dt) < 0)
      return fail(FieldMessage(
          "SimulationOptions::t_from", t_from,
          "must be a whole number of steps SimulationOptions::dt = " + ShortestNumber(dt)));
  } else if (!std::isnan(dt) && !(std::isfinite(dt) && dt > 0)) {
    return fail(FieldMessage("SimulationOptions::dt", dt, "must be > 0"));
  }
  return ArithmeticIsValid(arithmetic, solver, error);
}

}  // namespace obsverify
