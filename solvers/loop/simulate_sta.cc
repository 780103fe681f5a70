// Every solver on ClosedLoop<StaObserver> (see solvers/loop/simulate_loop.h).
#include "solvers/loop/simulate_loop.h"
#include "solvers/loop/simulate_loop_body.h"

namespace obsverify {

SimulationResult SimulateLoop(const ClosedLoop<StaObserver>& loop, const SimulationOptions& o,
                              RunSampleTap* tap, const TimedKick& kick) {
  return internal::SimulateContinuousLoop(loop, o, tap, kick);
}

}  // namespace obsverify
