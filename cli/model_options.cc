#include "cli/model_options.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <vector>

#include "cli/loop_options.h"
#include "cli/trajectory_file.h"
#include "solvers/solver_registry.h"

namespace obsverify::cli {
namespace {

// The loop options that are the solver's, and so every model's.
constexpr std::string_view kSolverFlags[] = {"--solver", "--dt",   "--T",         "--from",
                                             "--rtol",   "--atol", "--max-steps", "--model"};
constexpr std::string_view kPendulumRequired[] = {"--scheme", "--kp", "--kv"};

constexpr FieldFlag kSolverFields[] = {
    {"SimulationOptions::solver", "--solver"},
    {"SimulationOptions::dt", "--dt"},
    {"SimulationOptions::T", "--T"},
    {"SimulationOptions::t_from", "--from"},
    {"SimulationOptions::rtol", "--rtol"},
    {"SimulationOptions::atol", "--atol"},
    {"SimulationOptions::max_steps", "--max-steps"},
    {"LoopConfig::kick.t", "--kick-t"},
};

std::string Dashed(std::string_view flag) { return "--" + std::string(flag); }

bool Contains(std::span<const std::string_view> list, std::string_view x) {
  return std::find(list.begin(), list.end(), x) != list.end();
}

// "pendulum, relay": the pendulum first even while it is not registered.
std::string KnownModels() {
  std::string names(kPendulumModel);
  for (const Model* m : Models())
    if (m->name != kPendulumModel) names += ", " + std::string(m->name);
  return names;
}

bool IsRowOf(const Model& m, std::string_view dashed) {
  for (const ParameterRow& r : m.parameters)
    if (Dashed(r.flag) == dashed) return true;
  return false;
}

// The text given to a registered option, or none.
std::optional<std::string> GivenText(const CLI::App& sub, const std::string& dashed) {
  const CLI::Option* opt = sub.get_option_no_throw(dashed);
  if (opt == nullptr || opt->count() == 0 || opt->results().empty()) return std::nullopt;
  return opt->results().back();
}

double GivenNumber(const CLI::App& sub, const std::string& dashed, double fallback) {
  const std::optional<std::string> text = GivenText(sub, dashed);
  return text ? ParseNumber(dashed, *text) : fallback;
}

SimulationOptions SolverOptions(const CLI::App& sub, Notes* notes) {
  SimulationOptions o;
  if (const auto s = GivenText(sub, "--solver")) o.solver = *s;
  o.dt = GivenNumber(sub, "--dt", o.dt);
  o.T = GivenNumber(sub, "--T", o.T);
  o.t_from = GivenNumber(sub, "--from", o.t_from);
  o.rtol = GivenNumber(sub, "--rtol", o.rtol);
  o.atol = GivenNumber(sub, "--atol", o.atol);
  if (const auto s = GivenText(sub, "--max-steps")) o.max_steps = std::stol(*s);
  const SolverInfo* info = FindSolver(o.solver);
  if (info != nullptr && !info->uses_tolerances &&
      (GivenText(sub, "--rtol") || GivenText(sub, "--atol")))
    notes->push_back("--rtol/--atol are used by the adaptive solvers and sampled only");
  return o;
}

}  // namespace

void AddModelOptions(CLI::App* sub, ModelArgs* args) {
  for (std::string_view flag : kPendulumRequired) {
    if (CLI::Option* opt = sub->get_option_no_throw(std::string(flag)); opt != nullptr)
      opt->required(false);
  }
  sub->add_option("--model", args->model,
                  "Model to run (see `obsverify models`): " + KnownModels() +
                      ", or a model file's path (ending in .toml or holding '/') [pendulum]");
  for (const Model* m : Models()) {
    if (m->name == kPendulumModel) continue;
    // A flag the loop options have already (--scheme, --nu) is read from their option.
    for (const ParameterRow& row : m->parameters)
      if (sub->get_option_no_throw(Dashed(row.flag)) != nullptr)
        args->params.by_flag[std::string(row.flag)];
    AddParameterOptions(sub, m->parameters, &args->params);
  }
}

const Model& ArgsModel(const ModelArgs& args) {
  if (IsModelFilePath(args.model)) {
    std::string error;
    const Model* m = ResolveModel(args.model, "", &error);
    if (m == nullptr) throw UsageError(error);
    return *m;
  }
  const Model* m = FindModel(args.model);
  if (m == nullptr)
    throw UsageError("--model: unknown model '" + args.model + "' (" + KnownModels() + ")");
  return *m;
}

bool IsPendulumRun(const ModelArgs& args) {
  if (args.model == kPendulumModel) return true;
  return ArgsModel(args).name == kPendulumModel;
}

void LoadCommandLineModels(std::span<const std::string_view> args) {
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string_view a = args[i];
    if (a == "--") break;
    std::string_view word;
    if (a == "--model" && i + 1 < args.size()) {
      word = args[++i];
    } else if (a.starts_with("--model=")) {
      word = a.substr(8);
    }
    if (!IsModelFilePath(word)) continue;
    std::string error;
    const Model* m = ResolveModel(word, "", &error);
    // The loader refuses a row named like a solver option or like `model`
    // (solvers/systems/file_model.cc).
    if (m == nullptr) throw UsageError(error);
  }
}

void RequirePendulumOptions(const CLI::App& sub, const ModelArgs& args) {
  // args.params holds values only for the flags that other models alone have.
  for (const auto& [flag, value] : args.params.by_flag) {
    if (value.has_value())
      throw UsageError(Dashed(flag) +
                       " is not a parameter of model 'pendulum' (see `obsverify models`)");
  }
  for (std::string_view flag : kPendulumRequired) {
    const CLI::Option* opt = sub.get_option_no_throw(std::string(flag));
    if (opt != nullptr && opt->count() == 0) throw UsageError(std::string(flag) + " is required");
  }
}

std::string InModelFlagWords(const Model& model, const std::string& message) {
  std::vector<std::string> flags;
  flags.reserve(model.parameters.size());
  for (const ParameterRow& r : model.parameters) flags.push_back(Dashed(r.flag));
  std::vector<FieldName> names;
  for (std::size_t i = 0; i < flags.size(); ++i)
    names.push_back({model.parameters[i].name, flags[i]});
  return InFlagWords(RenameFields(message, names), kSolverFields);
}

ModelRun BuildModelRun(const CLI::App& sub, const ModelArgs& args,
                       std::span<const std::string_view> command_flags, Notes* notes,
                       bool require_step) {
  const Model& model = ArgsModel(args);
  for (const CLI::Option* opt : sub.get_options()) {
    if (opt->count() == 0) continue;
    const std::string name = opt->get_name();
    if (name == "--help" || Contains(kSolverFlags, name) || Contains(command_flags, name) ||
        IsRowOf(model, name))
      continue;
    if (name == "--arith") {
      // --arith is the pendulum's realisation option; a model with realisations of its own
      // chooses them with its row (a model file's --realisation).
      if (!model.capabilities.realisations || model.ParameterIndex("realisation") < 0)
        throw UsageError(MissingCapability(model, "arithmetic realisations", false, "--arith"));
      const ParameterRow& row = model.parameters[model.ParameterIndex("realisation")];
      throw UsageError("--arith is the pendulum's; model '" + std::string(model.name) +
                       "' chooses its realisation with --" + std::string(row.flag) + " (" +
                       std::string(row.choices) + ")");
    }
    throw UsageError(name + " is not a parameter of model '" + std::string(model.name) +
                     "' (see `obsverify models`)");
  }
  ParameterArgs params = args.params;
  for (auto& [flag, value] : params.by_flag) {
    if (!value) value = GivenText(sub, Dashed(flag));
  }
  ModelRun run{model.make(), SolverOptions(sub, notes)};
  ApplyParameterArgs(params, run.config.get(), notes);
  std::string error;
  if (!run.config->IsValid(&error)) throw UsageError(InModelFlagWords(model, error));
  // A capability the solver needs is refused before the step is looked at (converge sets it).
  if (const std::string missing = MissingSolverCapability(model, run.options); !missing.empty())
    throw UsageError(missing);
  if (!require_step && std::isnan(run.options.dt)) return run;
  FitGrid(&run.options, notes);
  if (!run.options.IsValid(&error)) throw UsageError(InModelFlagWords(model, error));
  if (!run.config->FitsOptions(run.options, &error))
    throw UsageError(InFlagWords(error, kSolverFields));
  return run;
}

void FitGrid(SimulationOptions* o, Notes* notes) {
  const SolverInfo* info = FindSolver(o->solver);
  if (info == nullptr || !info->fixed_step || !(std::isfinite(o->dt) && o->dt > 0) ||
      !(std::isfinite(o->T) && o->T > 0) || !(o->T / o->dt <= 1e9))
    return;  // IsValid() words what is wrong
  if (GridSteps(o->T, o->dt) < 0) {
    const double T = std::floor(o->T / o->dt) * o->dt;
    notes->push_back(
        fmt::format("--T = {} is not a whole number of steps of --dt = {}: the run "
                    "ends at the last grid point, T = {}",
                    ShortestNumber(o->T), ShortestNumber(o->dt), ShortestNumber(T)));
    o->T = T;
  }
  if (std::isfinite(o->t_from) && o->t_from > 0 && GridSteps(o->t_from, o->dt) < 0) {
    const double from = std::ceil(o->t_from / o->dt) * o->dt;
    notes->push_back(
        fmt::format("--from = {} is not a whole number of steps of --dt = {}: the "
                    "window starts at the next grid point, {}",
                    ShortestNumber(o->t_from), ShortestNumber(o->dt), ShortestNumber(from)));
    o->t_from = from;
  }
}

}  // namespace obsverify::cli
