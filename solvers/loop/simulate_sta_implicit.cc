// sta-implicit (docs/model.md §1.5) on its solvers: the discrete implicit observer under
// euler and sampled, and the sign STA, its continuous-time system, under every other solver.
#include <string>

#include "solvers/integrators/discrete_observer_euler.h"
#include "solvers/integrators/fixed_step_simulator.h"
#include "solvers/integrators/integrand.h"
#include "solvers/integrators/sampled_simulator.h"
#include "solvers/loop/simulate_loop.h"
#include "solvers/solver_registry.h"

namespace obsverify {

SimulationResult SimulateLoop(const StaImplicitLoop& loop, const SimulationOptions& o,
                              RunSampleTap* tap, const TimedKick& kick) {
  // Simulate() validated the options, so the name parses.
  switch (*ParseSolver(o.solver)) {
    case SolverId::kEuler:
      return ToSimulationResult(SimulateFixedStepEverySample<DiscreteObserverEulerIntegrator>(
          loop, o, LoopMetricIntegrand{}, *tap, kick));
    case SolverId::kSampled: {
      const Recording all = tap->AsRecording();
      return ToSimulationResult(SimulateSampled(loop, o, LoopMetricIntegrand{}, &all, kick));
    }
    default:
      break;
  }
  SimulationResult r = SimulateLoop(static_cast<const StaImplicitLoop::Base&>(loop), o, tap, kick);
  r.note = "solver " + o.solver +
           " integrates the continuous-time system, which for sta-implicit is the sign STA "
           "(docs/model.md §1.5)";
  return r;
}

}  // namespace obsverify
