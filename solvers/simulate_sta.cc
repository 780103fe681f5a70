// Every solver on ClosedLoop<StaObserver> (see solvers/simulate_loop.h).
#include "models/closed_loop_jacobian.h"  // Linearize(), found by the solvers through ADL
#include "solvers/simulate_loop.h"
#include "solvers/simulate_system.h"

namespace obsverify {

SimulationResult SimulateLoop(const ClosedLoop<StaObserver>& loop, const SimulationOptions& o,
                              const Recording* recording) {
  return SimulateSystem(loop, o, recording);
}

}  // namespace obsverify
