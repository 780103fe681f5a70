// --model NAME on the commands that run one configuration (simulate, converge): the default
// "pendulum" keeps its own options and output (cli/loop_options.h), any other registered model
// (solvers/systems/model_registry.h) is configured from its parameter rows
// (cli/parameter_options.h) and the solver options, and runs through the registry.
#pragma once

#include <CLI/CLI.hpp>
#include <memory>
#include <span>
#include <string>
#include <string_view>

#include "cli/cli_util.h"
#include "cli/parameter_options.h"
#include "io/atomic_file.h"
#include "solvers/simulation_options.h"
#include "solvers/systems/model_registry.h"

namespace obsverify::cli {

inline constexpr std::string_view kPendulumModel = "pendulum";

struct ModelArgs {
  std::string model = std::string(kPendulumModel);
  // The rows of every other registered model whose flag the loop options do not have.
  ParameterArgs params;
};

// Registers --model and the union of every registered model's flags. Call after
// AddLoopOptions: the loop's own --scheme, --kp and --kv stop being CLI11-required (another
// model has no --kp); RequirePendulumOptions() checks them on the pendulum's path instead.
void AddModelOptions(CLI::App* sub, ModelArgs* args);

// Whether the run is the pendulum's (the loop options' own path); throws UsageError for a
// name that is no model, or with the load error of a model file's path.
bool IsPendulumRun(const ModelArgs& args);

// The model --model names: a registered model, or a model file (relative to the working
// directory). Throws UsageError as IsPendulumRun does.
const Model& ArgsModel(const ModelArgs& args);

// Loads every model file a `--model PATH` (or --model=PATH) of the command line names, before
// the subcommands register their options: a file's parameter rows are flags of that run
// (AddModelOptions registers the flags of every model loaded by then). Throws UsageError with
// the file's one-line load error.
void LoadCommandLineModels(std::span<const std::string_view> args);

// The pendulum's path: its required options, in CLI11's words ("--scheme is required"), and
// no flag that only another model has.
void RequirePendulumOptions(const CLI::App& sub, const ModelArgs& args);

// Any other model: its configuration from the given rows, the solver options from --solver,
// --dt, --T, --from, --rtol, --atol and --max-steps, validated as a whole (FitsOptions too).
// Every other option given that is not in `command_flags` ("--json") is refused naming the
// model. With require_step = false (converge) --dt is the command's and the run is validated
// once its step is set.
struct ModelRun {
  std::unique_ptr<ModelConfig> config;
  SimulationOptions options;
};
ModelRun BuildModelRun(const CLI::App& sub, const ModelArgs& args,
                       std::span<const std::string_view> command_flags, Notes* notes,
                       bool require_step = true);

// A fixed-step run of another model whose --T (or --from) is not a whole number of steps ends
// at the last grid point before it (starts at the next one after it), with a note; the
// pendulum refuses such a step instead.
void FitGrid(SimulationOptions* options, Notes* notes);

// A model's validation message in flag words: its rows' names and the solver options' fields.
std::string InModelFlagWords(const Model& model, const std::string& message);

}  // namespace obsverify::cli
