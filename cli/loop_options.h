// The options that describe one closed loop and how to integrate it, shared by every command
// that runs a single configuration (simulate, converge, roundoff): one parser, one set of
// error messages.
#pragma once

#include <CLI/CLI.hpp>
#include <optional>
#include <string>
#include <utility>

#include "cli/cli_util.h"
#include "models/loop_config.h"
#include "solvers/simulation_options.h"

namespace obsverify::cli {

struct LoopArgs {
  std::string scheme;
  double kp = std::nan(""), kv = std::nan("");
  std::optional<double> dt, L, nu, k1;
  // Defaults are the structs' own (SimulationOptions, LoopConfig).
  double T = SimulationOptions{}.T, from = SimulationOptions{}.t_from, xh2_0 = LoopConfig{}.xh2_0;
  std::optional<double> eo_0;
  std::optional<std::string> prior, thh_0, gamma;
  std::string solver = SimulationOptions{}.solver;
  std::optional<double> rtol, atol;
  std::optional<std::string> plant_solver;
  std::optional<long> max_steps;
  std::string plant = "pendulum", reference;
  std::string arith = "plain";
};

// Registers --scheme --kp --kv [--dt] --L --nu --T --from --xh2-0 --eo-0 --prior --thh-0 --k1
// --gamma
// --solver --rtol --atol --plant --reference --arith on `sub`. With with_dt = false, --dt is left
// to the command (converge takes a ladder instead).
void AddLoopOptions(CLI::App* sub, LoopArgs* args, bool with_dt = true);

// The two plain configuration structs, validated; throws UsageError. The options given that
// have no effect are appended to `notes` (cli/cli_util.h). With require_step = false a
// fixed-step solver may come without --dt (the command supplies the steps).
std::pair<LoopConfig, SimulationOptions> BuildLoop(const LoopArgs& a, Notes* notes,
                                                   bool require_step = true);

// simulate's --every as Recording::every (0: every sample): refuses a value that is not finite
// and > 0 (UsageError) and notes one given without a trajectory.
double TrajectoryEvery(const std::optional<double>& every, bool trajectory, Notes* notes);

// A LoopConfig / SimulationOptions validation message in loop-option words; with ladder, the
// step is the --dts entry (converge).
std::string InLoopFlagWords(const std::string& message, bool ladder = false);

}  // namespace obsverify::cli
