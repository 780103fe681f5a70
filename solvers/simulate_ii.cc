// Every solver on ClosedLoop<IiObserver> (see solvers/simulate_loop.h).
#include "solvers/simulate_loop.h"
#include "solvers/simulate_system.h"
#include "solvers/solver_registry.h"

namespace obsverify {

SimulationResult SimulateLoop(const ClosedLoop<IiObserver>& loop, const SimulationOptions& o,
                              RunSampleTap* tap) {
  if (*ParseSolver(o.solver) == SolverId::kEuler) {
    return ToSimulationResult(
        SimulateFixedStepEverySample<EulerIntegrator>(loop, o, LoopMetricIntegrand{}, *tap));
  }
  const Recording all = tap->AsRecording();
  return SimulateSystem(loop, o, &all);
}

}  // namespace obsverify
