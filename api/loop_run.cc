#include "api/loop_run.h"

#include <cmath>
#include <memory>

#include "models/loop_parameters.h"
#include "models/parameter_fields.h"
#include "solvers/loop/simulate.h"
#include "solvers/option_parameters.h"
#include "solvers/solver_registry.h"
#include "solvers/systems/pendulum_model.h"

namespace obsverify::api {
namespace {

// A ladder command (converge) sets the step through --dts.
constexpr FieldName kLadderFlags[] = {
    {"SimulationOptions::dt", "--dts step"},
    {"LoopConfig::layer_h", "--dts step"},
    {"ConvergenceOptions::dts", "--dts"},
    {"ConvergenceOptions::reference_solver", "--reference-solver"},
};

// The notes of rows of other schemes in the words the loop's options have always used: the
// three STA schemes are "the STA schemes", and the I&I start is named beside the STA prior.
void LoopNoteWords(Notes* notes, std::size_t first) {
  static constexpr std::string_view kStaList = "--scheme sta-sign, sta-bl, sta-implicit";
  for (std::size_t i = first; i < notes->size(); ++i) {
    std::string& n = (*notes)[i];
    if (const auto at = n.find(kStaList); at != std::string::npos)
      n.replace(at, kStaList.size(), "the STA schemes");
    if (n.starts_with("--prior ")) n += " (the I&I start is --thh-0)";
  }
}

// The rules that span rows of the two tables.
void CheckAcrossRows(const ParameterArgs& args, const LoopConfig& c, const SimulationOptions& o,
                     Notes* notes) {
  if (IsSta(c.scheme) && !args.Given("L"))
    throw UsageError("--L is required for --scheme " + std::string(SchemeName(c.scheme)));
  if (args.Given("plant-solver") && ParseSolver(o.solver) != SolverId::kSampled)
    notes->push_back("--plant-solver is used by --solver sampled only");
  if (const SolverInfo* info = FindSolver(o.solver); info != nullptr && !info->uses_tolerances) {
    if (args.Given("rtol") || args.Given("atol"))
      notes->push_back("--rtol/--atol are used by the adaptive solvers and sampled only");
  }
  // The vector realisation is the STA lane kernel's (solvers/loop/lane_euler_sta.h).
  if (o.arithmetic == Arithmetic::kVector && !IsSta(c.scheme))
    throw UsageError(
        "--arith vector is defined for the STA schemes (sta-sign, sta-bl, "
        "sta-implicit), not for --scheme " +
        std::string(SchemeName(c.scheme)));
}

}  // namespace

std::span<const ParameterRow> LoopRows() {
  static const std::vector<ParameterRow> rows = [] {
    std::vector<ParameterRow> all = PendulumModel().parameters;
    const std::vector<ParameterRow>& options = OptionsTable().parameters;
    all.insert(all.end(), options.begin(), options.end());
    return all;
  }();
  return rows;
}

std::string InLoopFlagWords(const std::string& message, bool ladder) {
  static const FieldWords loop(LoopFields(), LoopRows(), true, "--");
  static const FieldWords options(OptionFields(), LoopRows(), true, "--");
  std::string out = message;
  if (ladder) out = RenameFields(std::move(out), kLadderFlags);
  return loop.Rename(options.Rename(std::move(out)));
}

std::pair<LoopConfig, SimulationOptions> BuildLoop(const ParameterArgs& args, Notes* notes,
                                                   bool require_step) {
  const std::unique_ptr<ModelConfig> loop = PendulumModel().make();
  const std::unique_ptr<ModelConfig> options = OptionsTable().make();
  ModelConfig* const both[] = {loop.get(), options.get()};
  const std::size_t first_note = notes->size();
  ApplyParameterArgs(args, both, notes);
  LoopNoteWords(notes, first_note);
  const LoopConfig c = LoopOf(*loop);
  const SimulationOptions o = OptionsOf(*options);
  CheckAcrossRows(args, c, o, notes);
  // Without a step of its own, the caller validates the whole configuration once per step it
  // runs (the grid and the boundary-layer width depend on the step).
  if (!require_step && std::isnan(o.dt)) return {c, o};
  std::string error;
  if (!o.IsValid(&error)) throw UsageError(InLoopFlagWords(error));
  const LoopConfig resolved = ResolveConfig(c, o);
  if (!resolved.IsValid(&error)) throw UsageError(InLoopFlagWords(error));
  return {resolved, o};
}

double TrajectoryEvery(const std::optional<double>& every, bool trajectory, Notes* notes) {
  if (!every) return 0.0;
  if (!trajectory) {
    notes->push_back("--every is used with --trajectory only");
    return 0.0;
  }
  // Not finite, the recording would wait for a sample time it never reaches.
  if (!(std::isfinite(*every) && *every > 0))
    throw UsageError("--every must be > 0 (seconds between trajectory rows)");
  return *every;
}

}  // namespace obsverify::api
