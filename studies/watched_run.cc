#include "studies/watched_run.h"

#include <cmath>

#include "solvers/loop/simulate.h"

namespace obsverify {

namespace {

// Every grid point of the run feeds the count: saturation is a per-sample property.
Recording SaturationCounter(const LoopConfig& c, long* saturated) {
  Recording rec;
  rec.every = 0;
  const double u_max = c.plant.u_max;
  rec.sink = [saturated, u_max](const TrajectorySample& s) {
    *saturated += std::abs(s.out.u_raw) > u_max;
  };
  return rec;
}

WatchedRun Watched(SimulationResult result, long saturated) {
  WatchedRun out;
  out.result = std::move(result);
  out.saturated_samples = saturated;
  out.on_invariant = out.result.ok() && out.result.path.on_invariant;
  return out;
}

}  // namespace

WatchedRun SimulateWatched(const LoopConfig& c, const SimulationOptions& o) {
  long saturated = 0;
  const Recording rec = SaturationCounter(c, &saturated);
  SimulationResult r = Simulate(c, o, &rec);
  return Watched(std::move(r), saturated);
}

std::vector<WatchedRun> SimulateWatchedBatch(std::span<const SimulationJob> jobs,
                                             const std::vector<bool>& watched,
                                             const MemberBatch& batch, int lanes) {
  const std::size_t n = batch.members.size();
  std::vector<long> saturated(n, 0);
  std::vector<Recording> recordings(n);
  std::vector<const Recording*> rec(n, nullptr);
  for (std::size_t i = 0; i < n; ++i) {
    const int j = batch.members[i];
    if (!watched[j]) continue;
    recordings[i] = SaturationCounter(jobs[j].config, &saturated[i]);
    rec[i] = &recordings[i];
  }
  std::vector<SimulationResult> r = RunJobBatch(jobs, batch, lanes, rec);
  std::vector<WatchedRun> out;
  for (std::size_t i = 0; i < n; ++i) out.push_back(Watched(std::move(r[i]), saturated[i]));
  return out;
}

}  // namespace obsverify
