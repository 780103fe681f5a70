// One run of the paper's loop (the model "pendulum") built from parameter text, as the command
// line and the Python module take it: the loop's rows and the solver options' rows
// (models/loop_parameters.h, solvers/option_parameters.h) applied by api/parameter_args.h, then
// the rules that span rows, validated in the flags' words.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "api/errors.h"
#include "api/parameter_args.h"
#include "models/loop_config.h"
#include "solvers/simulation_options.h"

namespace obsverify::api {

// The text of a loop command's options (simulate, converge, roundoff): every row of the
// pendulum and of the solver options, by flag.
struct LoopArgs {
  ParameterArgs parameters;
};

// The rows a loop command takes: the pendulum's, then the solver options'.
std::span<const ParameterRow> LoopRows();

// The two plain configuration structs, validated; throws UsageError. Beyond the rows' own
// checks: --L is required for an STA scheme, --arith vector is the STA schemes' only, and the
// options given that have no effect (a row of another scheme, --plant-solver without sampled,
// --rtol/--atol with a fixed-step solver) are appended to `notes`. With require_step = false a
// fixed-step solver may come without --dt (the caller supplies the steps).
std::pair<LoopConfig, SimulationOptions> BuildLoop(const ParameterArgs& args, Notes* notes,
                                                   bool require_step = true);

// simulate's --every as Recording::every (0: every sample): refuses a value that is not finite
// and > 0 (UsageError) and notes one given without a trajectory.
double TrajectoryEvery(const std::optional<double>& every, bool trajectory, Notes* notes);

// A LoopConfig / SimulationOptions validation message in the options' words; with ladder, the
// step is the --dts entry (converge).
std::string InLoopFlagWords(const std::string& message, bool ladder = false);

}  // namespace obsverify::api
