// obsverify roundoff: the round-off ensemble of one configuration (studies/roundoff.h) and the
// classification of each figure: is it a property of the configuration or of the arithmetic?
#include "cli/roundoff_command.h"

#include <fmt/format.h>

#include <map>
#include <memory>

#include "cli/cli_util.h"
#include "cli/commands.h"
#include "cli/loop_options.h"
#include "cli/model_roundoff.h"
#include "studies/roundoff.h"

namespace obsverify::cli {

namespace {

void PrintTable(const EnsembleSummary& e, const std::vector<RoundoffMember>& members,
                const std::vector<SimulationResult>& results,
                const std::map<std::string, PublishedValue>& match,
                const std::vector<std::string>& skipped) {
  fmt::print("round-off ensemble: {} members", e.members);
  for (const std::string& s : skipped) fmt::print(" (skipped {})", s);
  fmt::print("\n");
  const std::pair<const char*, const FigureAnalysis*> rows[] = {
      {"ISE", &e.ise_modes}, {"ITAE", &e.itae_modes}, {"ISC", &e.isc_modes}};
  for (const auto& [name, a] : rows) {
    fmt::print("  {:<5} {}\n", name, a->Describe(8));
    fmt::print("        {}\n", RoundoffClassMeaning(a->cls));
  }
  if (match.empty()) return;
  std::vector<std::string> joint;
  for (std::size_t i = 1; i < results.size(); ++i)
    if (MatchesJointly(results[i], match)) joint.push_back(members[i - 1].Label());
  fmt::print("  members reproducing --match jointly: {} of {}{}\n", joint.size(), e.members,
             joint.empty() ? "" : ": ");
  for (const std::string& l : joint) fmt::print("    {}\n", l);
}

int RunRoundoff(const RoundoffArgs& args) {
  const RoundoffRun run = ComputeRoundoff(args);
  const bool failed = !run.summary;
  if (args.json) {
    PrintJson(RoundoffJson(run));
  } else if (failed) {
    fmt::print("round-off ensemble: failed: {}: no ensemble\n", run.failure);
  } else {
    PrintTable(*run.summary, run.members, run.results, run.match, run.skipped);
  }
  if (run.explanation && !args.json)
    fmt::print("  departure windows ({} members, to one step of {:g} s): {}\n",
               run.explanation->members, run.explanation->resolution, run.explanation->Describe());
  // An ensemble without a summary is a numerical outcome, not bad input: exit 1, as a failed
  // simulate run.
  PrintNotes(run.notes);
  return failed ? kExitFailure : 0;
}

}  // namespace

void AddWorkLimitOptions(CLI::App* sub, WorkLimits* limits) {
  sub->add_option(
      "--max-runs", limits->runs,
      "Most simulations, refused before anything runs [" + std::to_string(kDefaultMaxRuns) + "]");
  sub->add_option("--max-total-steps", limits->total_steps,
                  "Most steps in all, T / dt summed over the simulations [" +
                      std::to_string(kDefaultMaxTotalSteps) + "]");
}

void RegisterRoundoff(CLI::App& app, Action* action) {
  auto args = std::make_shared<RoundoffArgs>();
  CLI::App* sub = app.add_subcommand(
      "roundoff",
      "Round-off ensemble: kicks of eo(0), x2(0), xh2(0) from 1 ulp to 1e-12 under every "
      "arithmetic realisation; the modes and the classification of ISE, ITAE, ISC");
  AddLoopOptions(sub, args.get());
  sub->add_option("--realisations", args->realisations,
                  "Arithmetic realisations of the members [" + args->realisations + "]");
  sub->add_option("--kicks", args->kicks, "Kicked initial values [" + args->kicks + "]");
  sub->add_option("--magnitudes", args->magnitudes,
                  "Kick sizes, 'ulp' = eps max(|value|, scale) [" + args->magnitudes + "]");
  sub->add_option("--scale", args->scale, "Scale of a one-ulp kick, rad or rad/s [1]");
  sub->add_option("--departure-points", args->departure_points,
                  "Members kicked during the run at j T / N, j = 0..N-1 (runs that start on "
                  "the invariant; 0: none) [10]");
  CLI::Option* kick_times =
      sub->add_option("--kick-times", args->kick_times,
                      "Departure times in seconds, e.g. 3.3,3.4 (replaces --departure-points)");
  sub->add_option("--kick-states", args->kick_states,
                  "States kicked during the run: x1 | x2 | eo | xh2 [xh2]");
  sub->add_option("--kick-sizes", args->kick_sizes,
                  "Sizes of the kicks during the run, 'ulp' = eps max(|value|, 1) [1e-15]");
  sub->add_option("--kick-signs", args->kick_signs, "Signs of the kicks during the run [+,-]");
  sub->add_option("--match", args->match,
                  "Figures a member must reproduce jointly, e.g. ise=0.02988,isc=3651");
  sub->add_flag("--explain", args->explain,
                "With --match: the departure windows where one kick reproduces every figure to "
                "its printed digits (coarse grid, then eight-way bisection to one step)");
  sub->add_option("--coarse-step", args->coarse_step,
                  "Coarse grid of departure times of --explain, in seconds [0.1]");
  sub->add_option("--threads", args->threads, "Worker threads [hardware concurrency]");
  AddWorkLimitOptions(sub, &args->limits);
  sub->add_flag("--json", args->json, "Print one JSON object instead of a table");
  auto model = std::make_shared<ModelArgs>();
  AddModelOptions(sub, model.get());
  sub->callback([sub, args, model, action, kick_times] {
    args->kick_times_given = kick_times->count() > 0;
    // Decided in the action, so that an unknown --model is one line of error like any other.
    *action = WithNotes([sub, args, model](Notes* notes) {
      if (!IsPendulumRun(*model)) return RunModelRoundoff(*sub, *model, *args, notes);
      RequirePendulumOptions(*sub, *model);
      return RunRoundoff(*args);
    });
  });
}

}  // namespace obsverify::cli
