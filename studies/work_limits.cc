#include "studies/work_limits.h"

#include <fmt/format.h>

#include <cmath>

namespace obsverify {

bool WorkLimits::IsValid(std::string* error) const {
  const char* bad = runs < 1 ? "--max-runs" : total_steps < 1 ? "--max-total-steps" : nullptr;
  if (bad == nullptr) return true;
  if (error) *error = fmt::format("{} = {}: must be >= 1", bad, runs < 1 ? runs : total_steps);
  return false;
}

double GridStepsOf(const SimulationOptions& o) {
  if (!(std::isfinite(o.dt) && o.dt > 0 && std::isfinite(o.T) && o.T > 0)) return 0;
  return std::ceil(o.T / o.dt);
}

bool WithinLimits(const WorkCount& w, const WorkLimits& limits, std::string* error) {
  const auto fail = [error](double n, const char* what, long limit, const char* option) {
    if (error)
      *error = fmt::format("{:.3g} {}, more than the limit of {} ({} raises it)", n, what, limit,
                           option);
    return false;
  };
  if (w.runs > static_cast<double>(limits.runs))
    return fail(w.runs, "simulations", limits.runs, "--max-runs");
  if (w.steps > static_cast<double>(limits.total_steps))
    return fail(w.steps, "steps in all (T / dt summed over the simulations)", limits.total_steps,
                "--max-total-steps");
  return true;
}

}  // namespace obsverify
