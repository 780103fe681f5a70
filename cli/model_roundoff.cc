#include "cli/model_roundoff.h"

#include <fmt/format.h>

#include "reports/model_sections.h"
#include "studies/distributed_for.h"
#include "studies/model_codec.h"

namespace obsverify::cli {
namespace {

std::vector<double> Magnitudes(const std::string& text) {
  std::vector<double> out;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t comma = std::min(text.find(',', start), text.size());
    const std::string word = text.substr(start, comma - start);
    out.push_back(word == "ulp" ? 0.0 : ParseNumber("--magnitudes", word));
    start = comma + 1;
  }
  return out;
}

}  // namespace

int RunModelRoundoff(const CLI::App& sub, const ModelArgs& model, const RoundoffArgs& a,
                     Notes* notes) {
  static constexpr std::string_view kFlags[] = {"--json",       "--threads",  "--scale",
                                                "--magnitudes", "--max-runs", "--max-total-steps"};
  const ModelRun run = BuildModelRun(sub, model, kFlags, notes);
  if (a.threads < 0) throw UsageError("--threads must be >= 0");
  ModelRoundoffOptions o;
  o.scale = a.scale;
  o.magnitudes = Magnitudes(a.magnitudes);
  std::string why;
  if (!o.IsValid(&why)) throw UsageError(why);
  ModelRunSpec spec;
  spec.id = "roundoff";
  spec.label = "roundoff";
  spec.config = run.config->Clone();
  spec.options = run.options;
  spec.roundoff = true;
  spec.roundoff_options = o;
  const Model& m = spec.config->model();
  ModelRunOutcome outcome;
  outcome.members = ModelRoundoffMembers(m, o, &outcome.ensemble_note);
  if (!outcome.ensemble_note.empty()) notes->push_back(outcome.ensemble_note);
  WorkCount work;
  work.Add(1 + static_cast<double>(outcome.members.size()), run.options);
  if (!a.limits.IsValid(&why) || !WithinLimits(work, a.limits, &why))
    throw UsageError("the ensemble needs " + why);
  std::vector<ModelRunResult> results;
  DistributedFor(
      static_cast<long>(outcome.members.size() + 1), a.threads, results,
      [&](long i) {
        if (i == 0) return spec.config->Simulate(spec.options);
        return outcome.members[i - 1].Apply(*spec.config, o.scale)->Simulate(spec.options);
      },
      {}, a.stop);
  outcome.result = results.front();
  outcome.member_results.assign(results.begin() + 1, results.end());
  outcome.ensemble = SummariseModelEnsemble(m, outcome.result, outcome.member_results);
  if (a.json) {
    PrintJson(reports::ModelRunOutcomeJson(spec, outcome));
  } else {
    fmt::print("model {}, scheme {}: exact run {}\n{}", m.name, spec.config->scheme(),
               StatusName(outcome.result.status), reports::ModelEnsembleText(m, outcome));
  }
  return outcome.result.status == SimulationStatus::kFailed ? 1 : 0;
}

}  // namespace obsverify::cli
