#include "solvers/loop/simulate.h"

#include <cmath>
#include <memory>
#include <string>

#include "solvers/integrators/path_metrics.h"
#include "solvers/loop/reference_sample_cache.h"
#include "solvers/loop/run_sample_tap.h"
#include "solvers/loop/simulate_loop.h"
#include "solvers/realisations/simulate_realisation.h"
#include "solvers/solver_registry.h"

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
  if (!c.IsValid(&error) || !KickFitsOptions(c.kick, options, &error)) {
    failed.message = error;
    return failed;
  }
  if (options.arithmetic == Arithmetic::kFused && (recording == nullptr || !recording->sink)) {
    // The fused unit takes the path facts itself: no sample crosses its boundary.
    return SimulateRealisation(c, options, nullptr);
  }
  // The sup and variation metrics (docs/model.md §2) need every sample of the run, so the run
  // always records every grid point, sample or accepted step; the caller's recording is fed
  // from it, thinned to the first sample at or after each multiple of its `every`.
  PathMetricsAccumulator path(options.t_from,
                              std::isnan(options.sup_from) ? options.t_from : options.sup_from,
                              options.T, IsSta(c.scheme));
  RunSampleTap tap(&path, recording);
  SimulationResult r;
  if (options.arithmetic != Arithmetic::kPlain) {
    const Recording all = tap.AsRecording();
    r = SimulateRealisation(c, options, &all);
  } else {
    // Under euler every evaluation is at a grid point t_k = k h: the reference comes from the
    // grid's shared table (bit-identical, models/reference_samples.h). Other solvers evaluate
    // between grid points and keep the formula.
    std::shared_ptr<const ReferenceSamples> samples;
    if (*ParseSolver(options.solver) == SolverId::kEuler) {
      samples = EulerGridSamples(c.reference, options.dt, options.T);
    }
    r = VisitClosedLoop(c, [&](const auto& loop) -> SimulationResult {
      if (samples == nullptr) return SimulateLoop(loop, options, &tap, c.kick);
      auto shared = loop;
      shared.set_reference(Reference(c.reference, samples.get()));
      return SimulateLoop(shared, options, &tap, c.kick);
    });
  }
  if (r.ok()) r.path = path.Result();
  return r;
}

}  // namespace obsverify
