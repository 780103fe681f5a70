// obsverify roundoff: the round-off ensemble of one configuration (studies/roundoff.h) and the
// classification of each figure: is it a property of the configuration or of the arithmetic?
#include <fmt/format.h>

#include <limits>
#include <map>
#include <memory>
#include <sstream>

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
#include "studies/watched_run.h"
#include "verify/verdict.h"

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

struct RoundoffArgs : LoopArgs {
  std::string realisations = "plain,fused,order-b,order-c";
  std::string kicks = "eo,x2,xh2";
  std::string magnitudes = "ulp,1e-15,1e-14,1e-13,1e-12";
  double scale = 1.0;
  std::string match;  // "ise=0.02988,isc=3651"
  int threads = 0;
  bool json = false;
};

std::vector<std::string> Split(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream in(text);
  for (std::string item; std::getline(in, item, ',');) out.push_back(item);
  return out;
}

RoundoffOptions ParseRoundoffOptions(const RoundoffArgs& a) {
  RoundoffOptions o;
  o.realisations.clear();
  for (const std::string& name : Split(a.realisations)) {
    const auto r = ParseArithmetic(name);
    if (!r) throw UsageError("--realisations: unknown realisation '" + name + "'");
    o.realisations.push_back(*r);
  }
  o.targets.clear();
  for (const std::string& name : Split(a.kicks)) {
    const auto t = ParseKickTarget(name);
    if (!t) throw UsageError("--kicks: unknown target '" + name + "' (eo, x2, xh2)");
    o.targets.push_back(*t);
  }
  o.magnitudes.clear();
  for (const std::string& m : Split(a.magnitudes))
    o.magnitudes.push_back(m == "ulp" ? 0.0 : ParseNumber("--magnitudes", m));
  o.scale = a.scale;
  std::string error;
  if (!o.IsValid(&error)) throw UsageError(error);
  return o;
}

// "ise=0.02988,isc=3651": the figures a member must reproduce jointly (the default tolerance).
std::map<std::string, PublishedValue> ParseMatch(const std::string& text) {
  std::map<std::string, PublishedValue> out;
  if (text.empty()) return out;
  for (const std::string& item : Split(text)) {
    const auto eq = item.find('=');
    const std::string metric = item.substr(0, eq);
    if (eq == std::string::npos || !MetricIndex(metric))
      throw UsageError("--match: '" + item + "' is not ise=V, itae=V or isc=V");
    std::string error;
    const auto p = ParsePublished(item.substr(eq + 1), &error);
    if (!p || p->kind != PublishedValue::Kind::kValue) throw UsageError("--match: " + error);
    out[metric] = *p;
  }
  return out;
}

double MetricOf(const SimulationResult& r, const std::string& metric) {
  const double* v = FindMetric(r.metrics, metric);
  return r.ok() && v != nullptr ? *v : std::numeric_limits<double>::quiet_NaN();
}

bool Matches(const SimulationResult& r, const std::map<std::string, PublishedValue>& match) {
  for (const auto& [metric, p] : match) {
    if (Judge(p, Tolerance{}, MetricOf(r, metric)).verdict != Verdict::kReproduced) return false;
  }
  return !match.empty();
}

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
    if (Matches(results[i], match)) joint.push_back(members[i - 1].Label());
  fmt::print("  members reproducing --match jointly: {} of {}{}\n", joint.size(), e.members,
             joint.empty() ? "" : ": ");
  for (const std::string& l : joint) fmt::print("    {}\n", l);
}

nlohmann::json EnsembleRunsJson(const std::vector<RoundoffMember>& members,
                                const std::vector<SimulationResult>& results,
                                const std::map<std::string, PublishedValue>& match) {
  nlohmann::json m = nlohmann::json::array();
  for (std::size_t i = 1; i < results.size(); ++i) {
    const RoundoffMember& k = members[i - 1];
    nlohmann::json row = {{"label", k.Label()},
                          {"arithmetic", std::string(ArithmeticName(k.arithmetic))},
                          {"target", std::string(KickTargetName(k.target))},
                          {"delta", k.delta},
                          {"status", std::string(StatusName(results[i].status))}};
    for (const char* name : kMetricNames) row[name] = NumberOrNull(MetricOf(results[i], name));
    if (!match.empty()) row["matches"] = Matches(results[i], match);
    m.push_back(row);
  }
  return m;
}

int RunRoundoff(const RoundoffArgs& args) {
  if (args.threads < 0) throw UsageError(FieldMessage("--threads", args.threads, "must be >= 0"));
  const auto [config, options] = BuildLoop(args);
  const RoundoffOptions ro = ParseRoundoffOptions(args);
  const auto match = ParseMatch(args.match);
  std::vector<std::string> skipped;
  const std::vector<RoundoffMember> members = RoundoffMembers(config, options, ro, &skipped);
  std::vector<SimulationResult> results(members.size() + 1);
  std::vector<char> on_invariant(members.size() + 1);
  ParallelFor(static_cast<long>(results.size()), args.threads, [&](long i) {
    const WatchedRun w =
        i == 0 ? SimulateWatched(config, options)
               : SimulateWatched(members[i - 1].Apply(config), members[i - 1].Apply(options));
    results[i] = w.result;
    on_invariant[i] = w.on_invariant;
  });
  // A numerical outcome, not bad input: reported as a result with exit 1, as simulate does.
  if (results[0].status == SimulationStatus::kFailed) {
    PrintFailedBase(config, options, results[0], args.json);
    return kExitFailure;
  }
  const EnsembleSummary e = SummariseEnsemble(results[0], std::span(results).subspan(1),
                                              std::span(on_invariant).subspan(1));
  if (!args.json) {
    PrintTable(e, members, results, match, skipped);
    return 0;
  }
  nlohmann::json j = EnsembleJson(e);
  j["config"] = ConfigJson(config, options);
  j["status"] = std::string(StatusName(results[0].status));
  j["skipped"] = skipped;
  j["invariant"] = on_invariant[0] ? nlohmann::json("eo = 0 throughout") : nlohmann::json();
  j["runs"] = EnsembleRunsJson(members, results, match);
  for (std::size_t i = 1; i < results.size(); ++i)
    j["runs"][i - 1]["on_invariant"] = on_invariant[i] != 0;
  PrintJson(j);
  return 0;
}

}  // namespace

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
  sub->add_option("--match", args->match,
                  "Figures a member must reproduce jointly, e.g. ise=0.02988,isc=3651");
  sub->add_option("--threads", args->threads, "Worker threads [hardware concurrency]");
  sub->add_flag("--json", args->json, "Print one JSON object instead of a table");
  sub->callback([args, action] { *action = [args]() { return RunRoundoff(*args); }; });
}

}  // namespace obsverify::cli
