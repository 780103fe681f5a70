#include "studies/watched_run.h"

#include <cmath>

#include "solvers/simulate.h"

namespace obsverify {

WatchedRun SimulateWatched(const LoopConfig& c, const SimulationOptions& o) {
  WatchedRun out;
  long saturated = 0;
  // The closed-loop state is (x1, x2, xh1, xh2, ...), so eo = xh1 - x1 = x[2] - x[0].
  bool on_invariant = IsSta(c.scheme);
  Recording rec;
  rec.every = 0;  // every grid point: both facts are per-sample properties
  const double u_max = c.plant.u_max;
  rec.sink = [&saturated, &on_invariant, u_max](const TrajectorySample& s) {
    saturated += std::abs(s.out.u_raw) > u_max;
    if (on_invariant && s.x.size() >= 3) on_invariant = s.x[2] == s.x[0];
  };
  out.result = Simulate(c, o, &rec);
  out.saturated_samples = saturated;
  out.on_invariant = on_invariant && out.result.ok();
  return out;
}

}  // namespace obsverify
