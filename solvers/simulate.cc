#include "solvers/simulate.h"

#include <cmath>
#include <string>

#include "solvers/path_metrics.h"
#include "solvers/simulate_loop.h"
#include "solvers/simulate_realisation.h"

namespace obsverify {

LoopConfig ResolveConfig(const LoopConfig& config, const SimulationOptions& options) {
  LoopConfig c = config;
  if (std::isnan(c.layer_h)) c.layer_h = options.dt;
  return c;
}

SimulationResult Simulate(const LoopConfig& config, const SimulationOptions& options,
                          const Recording* recording) {
  SimulationResult failed;
  failed.status = SimulationStatus::kFailed;
  std::string error;
  if (!options.IsValid(&error)) {
    failed.message = error;
    return failed;
  }
  const LoopConfig c = ResolveConfig(config, options);
  if (!c.IsValid(&error)) {
    failed.message = error;
    return failed;
  }
  // The sup and variation metrics (docs/model.md §2) need every sample of the run, so the run
  // always records every grid point, sample or accepted step; the caller's recording is fed
  // from it, thinned to the first sample at or after each multiple of its `every`.
  PathMetricsAccumulator path(options.t_from,
                              std::isnan(options.sup_from) ? options.t_from : options.sup_from,
                              options.T, IsSta(c.scheme));
  const Recording* user = recording != nullptr && recording->sink ? recording : nullptr;
  const double every = user != nullptr ? user->every : 0;
  const double tol = 1e-9 * every;
  double next = 0;
  Recording all;
  all.every = 0;
  all.sink = [&](const TrajectorySample& s) {
    path.Add(s);
    if (user == nullptr) return;
    if (!(every > 0)) {
      user->sink(s);
    } else if (s.t >= next - tol) {
      user->sink(s);
      while (next <= s.t + tol) next += every;
    }
  };
  SimulationResult r = options.arithmetic != Arithmetic::kPlain
                           ? SimulateRealisation(c, options, &all)
                           : VisitClosedLoop(c, [&](const auto& loop) -> SimulationResult {
                               return SimulateLoop(loop, options, &all);
                             });
  if (r.ok()) r.path = path.Result();
  return r;
}

}  // namespace obsverify
