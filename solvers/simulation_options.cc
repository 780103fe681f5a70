#include "solvers/simulation_options.h"

#include <cmath>

#include "solvers/solver_registry.h"

namespace obsverify {

long GridSteps(double t, double h) {
  if (!(h > 0) || !std::isfinite(t / h)) return -1;
  const double n = std::round(t / h);
  if (std::abs(n * h - t) > 1e-9 * std::max(1.0, std::abs(t))) return -1;
  return static_cast<long>(n);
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
    return fail("unknown solver '" + solver + "' (known: " + names + ")");
  }
  if (!(std::isfinite(T) && T > 0)) return fail("--T must be > 0");
  if (!(std::isfinite(t_from) && t_from >= 0 && t_from < T))
    return fail("--from must satisfy 0 <= from < T");
  if (!(divergence_bound > 0)) return fail("divergence bound must be > 0");
  if (!(max_steps > 0)) return fail("the step limit must be > 0");
  if (info->uses_tolerances) {
    if (!(std::isfinite(rtol) && rtol > 0)) return fail("--rtol must be > 0");
    if (!(std::isfinite(atol) && atol > 0)) return fail("--atol must be > 0");
  }
  if (info->kind == SolverKind::kSampled && !IsAdvanceSolver(plant_solver)) {
    const std::string names = AdvanceSolverNames();
    return fail("--plant-solver: unknown solver '" + plant_solver + "' (known: " + names + ")");
  }
  if (info->fixed_step) {
    if (std::isnan(dt)) return fail("solver '" + solver + "' is fixed-step and needs --dt");
    if (!(std::isfinite(dt) && dt > 0)) return fail("--dt must be > 0");
    const long n = GridSteps(T, dt);
    if (n < 1) return fail("--T must be a whole number of steps --dt");
    if (n > 2'000'000'000L) return fail("--T / --dt is more than 2e9 steps");
    if (GridSteps(t_from, dt) < 0) return fail("--from must be a whole number of steps --dt");
  } else if (!std::isnan(dt) && !(std::isfinite(dt) && dt > 0)) {
    return fail("--dt must be > 0");
  }
  return ArithmeticIsValid(arithmetic, solver, error);
}

}  // namespace obsverify
