// obsverify converge: one configuration over a ladder of steps (studies/convergence.h).
#include <fmt/format.h>

#include <memory>

#include "cli/cli_util.h"
#include "cli/commands.h"
#include "cli/loop_options.h"
#include "reports/convergence_json.h"
#include "solvers/solver_registry.h"

namespace obsverify::cli {

using reports::ConvergenceJson;
using reports::ConvergenceText;

namespace {

// --reference is the reference trajectory here as in every loop command; a solver name (or
// none) there means the reference solver, whose option is --reference-solver.
void RefuseSolverAsReference(const std::string& reference) {
  if (reference == "none" || FindSolver(reference) != nullptr)
    throw UsageError(
        "converge: --reference is the reference trajectory (paper, multisine); the reference "
        "solver is --reference-solver");
}

}  // namespace

void RegisterConverge(CLI::App& app, Action* action) {
  struct Args : LoopArgs {
    std::string dts = "1e-3,5e-4,2.5e-4,1.25e-4";
    std::string reference_solver = "cvode-bdf";
    int threads = 0;
    bool json = false;
  };
  auto args = std::make_shared<Args>();
  CLI::App* sub = app.add_subcommand(
      "converge", "Step convergence of one configuration: order, Richardson, GCI, reference");
  AddLoopOptions(sub, args.get(), /*with_dt=*/false);
  sub->add_option("--dts", args->dts, "Ladder of steps h, comma-separated [1e-3,...,1.25e-4]");
  sub->add_option("--reference-solver", args->reference_solver,
                  "Continuous-time reference solver, or 'none' [cvode-bdf]");
  sub->add_option("--threads", args->threads, "Worker threads [hardware concurrency]");
  sub->add_flag("--json", args->json, "Print one JSON object instead of a table");
  sub->callback([args, action] {
    *action = WithNotes([args](Notes* notes) {
      if (const auto it = args->parameters.by_flag.find("reference");
          it != args->parameters.by_flag.end() && it->second)
        RefuseSolverAsReference(*it->second);
      if (args->threads < 0) throw UsageError("--threads must be >= 0");
      LoopArgs loop = *args;
      auto [config, options] = BuildLoop(loop, notes, /*require_step=*/false);
      ConvergenceOptions co;
      co.dts = ParseNumbers("--dts", args->dts);
      co.reference_solver = args->reference_solver == "none" ? "" : args->reference_solver;
      co.threads = args->threads;
      std::string error;
      if (!ValidateConvergence(config, options, co, &error))
        throw UsageError(InLoopFlagWords(error, /*ladder=*/true));
      const ConvergenceReport r = RunConvergence(config, options, co);
      if (args->json) {
        PrintJson(ConvergenceJson(r));
      } else {
        fmt::print("{}", ConvergenceText(r));
      }
      return 0;
    });
  });
}

}  // namespace obsverify::cli
