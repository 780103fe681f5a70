// SimulateSystem() on the concrete closed loops, compiled once each in its own translation
// unit (simulate_ii.cc, simulate_sta.cc, simulate_sta_implicit.cc) so that the solver templates are
// instantiated in parallel and not in every user. Every sample of the run goes to the tap
// (solvers/loop/run_sample_tap.h): inline under euler, through a Recording under the other solvers.
// An active kick (models/timed_kick.h) runs under the fixed-step solvers only (Simulate()
// refuses it elsewhere: KickFitsOptions).
#pragma once

#include "models/closed_loop.h"
#include "models/ii_observer.h"
#include "models/sta_implicit_observer.h"
#include "models/sta_observer.h"
#include "models/timed_kick.h"
#include "solvers/integrators/trajectory.h"
#include "solvers/loop/run_sample_tap.h"
#include "solvers/simulation_options.h"
#include "solvers/simulation_result.h"

namespace obsverify {

SimulationResult SimulateLoop(const ClosedLoop<IiObserver>& loop, const SimulationOptions& o,
                              RunSampleTap* tap, const TimedKick& kick = {});
SimulationResult SimulateLoop(const ClosedLoop<StaObserver>& loop, const SimulationOptions& o,
                              RunSampleTap* tap, const TimedKick& kick = {});
// sta-implicit (docs/model.md §1.5): its discrete observer step under euler and sampled; every
// other solver integrates its continuous-time system, the sign STA, and says so in the note.
SimulationResult SimulateLoop(const StaImplicitLoop& loop, const SimulationOptions& o,
                              RunSampleTap* tap, const TimedKick& kick = {});

}  // namespace obsverify
