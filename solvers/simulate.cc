#include "solvers/simulate.h"

#include <cmath>
#include <string>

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
  if (options.arithmetic != Arithmetic::kPlain) return SimulateRealisation(c, options, recording);
  return VisitClosedLoop(c, [&](const auto& loop) -> SimulationResult {
    return SimulateLoop(loop, options, recording);
  });
}

}  // namespace obsverify
