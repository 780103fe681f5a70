// The body of SimulateLoop (solvers/loop/simulate_loop.h) for a closed loop with a continuous-time
// observer: every solver, the fixed-step ones inline per sample under euler and through a
// Recording otherwise. Included by simulate_ii.cc and simulate_sta.cc only, each of which
// instantiates it for its loop in its own translation unit.
#pragma once

#include "models/timed_kick.h"
#include "solvers/integrators/simulate_system.h"
#include "solvers/loop/run_sample_tap.h"
#include "solvers/simulation_options.h"
#include "solvers/simulation_result.h"
#include "solvers/solver_registry.h"

namespace obsverify::internal {

template <class Loop>
SimulationResult SimulateContinuousLoop(const Loop& loop, const SimulationOptions& o,
                                        RunSampleTap* tap, const TimedKick& kick) {
  const SolverId id = *ParseSolver(o.solver);  // Simulate() validated the options
  if (id == SolverId::kEuler) {
    return ToSimulationResult(
        SimulateFixedStepEverySample<EulerIntegrator>(loop, o, LoopMetricIntegrand{}, *tap, kick));
  }
  const Recording all = tap->AsRecording();
  if (kick.active() && id == SolverId::kOdeintEuler)
    return ToSimulationResult(
        SimulateFixedStep<OdeintEulerIntegrator>(loop, o, LoopMetricIntegrand{}, &all, kick));
  if (kick.active() && id == SolverId::kRk4)
    return ToSimulationResult(
        SimulateFixedStep<Rk4Integrator>(loop, o, LoopMetricIntegrand{}, &all, kick));
  if (kick.active() && id == SolverId::kSampled)
    return ToSimulationResult(SimulateSampled(loop, o, LoopMetricIntegrand{}, &all, kick));
  return SimulateSystem(loop, o, &all);
}

}  // namespace obsverify::internal
