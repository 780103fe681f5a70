// The paper's closed loop as the registered model "pendulum" (solvers/systems/model_registry.h):
// its schemes are a parameter, its configuration is LoopConfig behind the loop's parameter table
// (models/loop_parameters.h), and a run is Simulate() (solvers/loop/simulate.h).
#pragma once

#include "models/loop_config.h"
#include "solvers/simulation_result.h"
#include "solvers/systems/model_registry.h"

namespace obsverify {

const Model& PendulumModel();

// The loop inside a configuration made by PendulumModel().make().
const LoopConfig& LoopOf(const ModelConfig& config);
LoopConfig& LoopOf(ModelConfig& config);

// A SimulationResult in the model's terms: the metrics in PendulumModel().metrics' order, the
// invariant's figures from the path metrics.
ModelRunResult PendulumRunResult(const SimulationResult& r);

}  // namespace obsverify
