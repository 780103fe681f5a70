// The non-plain arithmetic realisations of the closed loop (docs/model.md §4): other operation
// orders of the observer's model (models/observer_order.h) and the fused build
// (solvers/realisations/simulate_fused.cc). Simulate() comes here when options.arithmetic is not
// kPlain.
#pragma once

#include "models/loop_config.h"
#include "solvers/integrators/trajectory.h"
#include "solvers/simulation_options.h"
#include "solvers/simulation_result.h"

namespace obsverify {

// Preconditions: config resolved and valid, options valid (ArithmeticIsValid: the solver is
// euler, and fused only where CpuHasFma()). The caller takes the path facts from `recording`
// (every sample); only the fused realisation run without one takes them itself, into
// result.path (solvers/realisations/fused_realisation.h).
SimulationResult SimulateRealisation(const LoopConfig& config, const SimulationOptions& options,
                                     const Recording* recording);

}  // namespace obsverify
