#include "studies/watched_run.h"

#include <cmath>

#include "solvers/simulate.h"

namespace obsverify {

WatchedRun SimulateWatched(const LoopConfig& c, const SimulationOptions& o) {
  WatchedRun out;
  long saturated = 0;
  Recording rec;
  rec.every = 0;  // every grid point: the saturation count is a per-sample property
  const double u_max = c.plant.u_max;
  rec.sink = [&saturated, u_max](const TrajectorySample& s) {
    saturated += std::abs(s.out.u_raw) > u_max;
  };
  out.result = Simulate(c, o, &rec);
  out.saturated_samples = saturated;
  out.on_invariant = out.result.ok() && out.result.path.on_invariant;
  return out;
}

}  // namespace obsverify
