// Every solver on ClosedLoop<StaObserver> (see solvers/simulate_loop.h).
#include "solvers/simulate_loop.h"
#include "solvers/simulate_loop_body.h"

namespace obsverify {

SimulationResult SimulateLoop(const ClosedLoop<StaObserver>& loop, const SimulationOptions& o,
                              RunSampleTap* tap, const TimedKick& kick) {
  return internal::SimulateContinuousLoop(loop, o, tap, kick);
}

}  // namespace obsverify
