// One entry point for every solver on the one closed loop: the scheme and the solver are
// chosen by name once, then the concrete loop runs. A thin wrapper of SimulateSystem()
// (solvers/integrators/simulate_system.h), which works on any system.
#pragma once

#include "models/loop_config.h"
#include "solvers/integrators/trajectory.h"
#include "solvers/simulation_options.h"
#include "solvers/simulation_result.h"

namespace obsverify {

// Checks both configurations first; an invalid one gives status kFailed with the reason.
// The boundary-layer width uses options.dt as h when config.layer_h is unset.
SimulationResult Simulate(const LoopConfig& config, const SimulationOptions& options,
                          const Recording* recording = nullptr);

// The configuration Simulate() actually runs (layer_h filled in from the step).
LoopConfig ResolveConfig(const LoopConfig& config, const SimulationOptions& options);

}  // namespace obsverify
