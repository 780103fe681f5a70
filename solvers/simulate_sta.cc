// Every solver on ClosedLoop<StaObserver> (see solvers/simulate_loop.h).
#include "solvers/simulate_loop.h"
#include "solvers/simulate_system.h"
#include "solvers/solver_registry.h"

namespace obsverify {

SimulationResult SimulateLoop(const ClosedLoop<StaObserver>& loop, const SimulationOptions& o,
                              RunSampleTap* tap, const TimedKick& kick) {
  const SolverId id = *ParseSolver(o.solver);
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

}  // namespace obsverify
