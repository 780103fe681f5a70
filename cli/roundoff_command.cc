// obsverify roundoff: the round-off sensitivity ensemble of one configuration
// (studies/roundoff.h): is this figure a property of the configuration or of the arithmetic?
#include <fmt/format.h>

#include <memory>

#include "cli/cli_util.h"
#include "cli/commands.h"
#include "cli/loop_options.h"
#include "models/field_message.h"
#include "reports/result_json.h"
#include "reports/study_json.h"
#include "solvers/metric_names.h"
#include "solvers/simulate.h"
#include "studies/parallel_for.h"
#include "studies/roundoff.h"

namespace obsverify::cli {
namespace {

// Without its unperturbed run an ensemble has nothing to be compared with.
void PrintFailedBase(const LoopConfig& config, const SimulationOptions& options,
                     const SimulationResult& base, bool json) {
  if (json) {
    PrintJson({{"config", ConfigJson(config, options)},
               {"status", std::string(StatusName(base.status))},
               {"message", base.message},
               {"t_end", base.t_end}});
    return;
  }
  fmt::print("round-off ensemble: the unperturbed run failed at t = {:g} s ({}): no ensemble\n",
             base.t_end, base.message);
}

}  // namespace

void RegisterRoundoff(CLI::App& app, Action* action) {
  struct Args : LoopArgs {
    int members = 16;
    double scale = 1.0;
    int threads = 0;
    bool json = false;
  };
  auto args = std::make_shared<Args>();
  CLI::App* sub = app.add_subcommand(
      "roundoff", "Round-off ensemble: move xh2(0) by +-k eps max(|xh2(0)|, scale), k = 1..N/2");
  AddLoopOptions(sub, args.get());
  sub->add_option("--members", args->members, "Ensemble size, even [16]");
  sub->add_option("--scale", args->scale, "Scale s of the perturbation k eps s, rad/s [1]");
  sub->add_option("--threads", args->threads, "Worker threads [hardware concurrency]");
  sub->add_flag("--json", args->json, "Print one JSON object instead of a table");
  sub->callback([args, action] {
    *action = [args]() {
      if (args->threads < 0)
        throw UsageError(FieldMessage("--threads", args->threads, "must be >= 0"));
      if (args->members < 2 || args->members % 2 != 0 || args->members > 10000)
        throw UsageError(
            FieldMessage("--members", args->members, "must be an even number in [2, 10000]"));
      if (!(std::isfinite(args->scale) && args->scale > 0))
        throw UsageError(FieldMessage("--scale", args->scale, "must be > 0"));
      const auto [config, options] = BuildLoop(*args);
      const RoundoffOptions ro{args->members, args->scale};
      const std::vector<LoopConfig> members = RoundoffMembers(config, ro);
      std::vector<SimulationResult> results(members.size() + 1);
      ParallelFor(static_cast<long>(results.size()), args->threads, [&](long i) {
        results[i] = Simulate(i == 0 ? config : members[i - 1], options);
      });
      // A numerical outcome, not bad input: reported as a result with exit 1, as simulate does.
      if (results[0].status == SimulationStatus::kFailed) {
        PrintFailedBase(config, options, results[0], args->json);
        return kExitFailure;
      }
      const EnsembleSummary e = SummariseEnsemble(results[0], std::span(results).subspan(1));
      if (args->json) {
        nlohmann::json j = EnsembleJson(e);
        j["config"] = ConfigJson(config, options);
        j["status"] = std::string(StatusName(results[0].status));
        nlohmann::json m = nlohmann::json::array();
        for (std::size_t i = 1; i < results.size(); ++i) {
          nlohmann::json run{{"delta", RoundoffPerturbation(config, ro, static_cast<int>(i - 1))},
                             {"status", std::string(StatusName(results[i].status))}};
          for (int k = 0; k < kMetricCount; ++k)
            run[kMetricNames[k]] = NumberOrNull(MetricValue(results[i].metrics, k));
          m.push_back(run);
        }
        j["runs"] = m;
        PrintJson(j);
        return 0;
      }
      fmt::print("round-off ensemble: {} members, xh2(0) + k eps s, s = {:g}, k = +-1..{}\n",
                 e.members, std::max(std::abs(config.xh2_0), ro.scale), e.members / 2);
      fmt::print("  {:<5} {:>14} {:>14} {:>14} {:>14} {:>10}  {}\n", "", "unperturbed", "median",
                 "min", "max", "spread", "");
      const std::pair<const char*, const Spread*> rows[] = {
          {"ISE", &e.ise}, {"ITAE", &e.itae}, {"ISC", &e.isc}};
      for (const auto& [name, s] : rows) {
        fmt::print("  {:<5} {:>14.8g} {:>14.8g} {:>14.8g} {:>14.8g} {:>10.2e}  {}\n", name, s->base,
                   s->median, s->min, s->max, s->spread,
                   s->base_inside ? "" : "unperturbed outside the ensemble");
      }
      fmt::print("  {}{}\n",
                 e.sensitive ? "round-off sensitive: this figure is a property of the arithmetic"
                             : "not round-off sensitive",
                 e.failed > 0 ? fmt::format(" ({} members failed)", e.failed) : "");
      return 0;
    };
  });
}

}  // namespace obsverify::cli
