// The relay model (models/relay.h, docs/model.md "The relay model") in the model registry
// (solvers/systems/model_registry.h): its parameter table, state, outputs, named metrics, invariant
// x = 0 and capabilities, and its runs on every solver.
#pragma once

#include "models/relay.h"
#include "solvers/systems/model_registry.h"

namespace obsverify {

const Model& RelayModel();

// Metric slots of RelayModel().metrics, in order.
enum RelayMetric {
  kRelayIse,
  kRelayXSup,
  kRelayXPp,
  kRelayUTv,
  kRelayXEnd,
  kRelayZeroTime,
  kRelayZeroStep,
  kRelayMetricCount
};

// Whether a run is possible (ModelConfig::FitsOptions): the options valid, no `sampled`, a kick
// on the grid, bl with a step, sign only under solvers that can take a discontinuity.
bool RelayFitsOptions(const RelayConfig& config, const TimedKick& kick,
                      const SimulationOptions& options, std::string* error);

// One run of the relay: what RelayModel()'s configurations call.
ModelRunResult SimulateRelay(const RelayConfig& config, const TimedKick& kick,
                             const SimulationOptions& options, const ModelRecording* recording);

}  // namespace obsverify
