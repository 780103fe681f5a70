// The options that describe one closed loop and how to integrate it, shared by every command
// that runs a single configuration (simulate, converge, roundoff): the pendulum's and the solver
// options' parameter tables as options (cli/parameter_options.h), built into a run by
// api/loop_run.h.
#pragma once

#include <CLI/CLI.hpp>
#include <string>
#include <utility>

#include "api/loop_run.h"
#include "cli/cli_util.h"
#include "cli/parameter_options.h"

namespace obsverify::cli {

using api::InLoopFlagWords;
using api::LoopArgs;
using api::TrajectoryEvery;

// Registers an option for every row of the pendulum and of the solver options on `sub`. With
// with_dt = false, --dt is left to the command (converge takes a ladder instead). The
// reference-trajectory option is named trajectory_flag (converge uses --reference for its
// reference solver, so --trajectory).
void AddLoopOptions(CLI::App* sub, LoopArgs* args, bool with_dt = true,
                    const std::string& trajectory_flag = "--reference");

// api::BuildLoop on the options given.
inline std::pair<LoopConfig, SimulationOptions> BuildLoop(const LoopArgs& a, Notes* notes,
                                                          bool require_step = true) {
  return api::BuildLoop(a.parameters, notes, require_step);
}

}  // namespace obsverify::cli
