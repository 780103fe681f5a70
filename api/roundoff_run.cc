#include "api/roundoff_run.h"

#include <fmt/format.h>

#include <limits>
#include <map>
#include <memory>
#include <tuple>

#include "api/errors.h"
#include "api/loop_run.h"
#include "api/number_syntax.h"
#include "models/field_message.h"
#include "reports/result_json.h"
#include "reports/study_json.h"
#include "solvers/loop/simulate.h"
#include "solvers/metric_names.h"
#include "studies/distributed_for.h"
#include "studies/member_batches.h"
#include "studies/result_codec.h"
#include "studies/roundoff.h"
#include "verify/verdict.h"

namespace obsverify::api {

// The reports library's JSON of a configuration and an ensemble.
using reports::ConfigJson;
using reports::EnsembleJson;
using reports::NumberOrNull;

namespace {

// Why an ensemble has no summary: without its unperturbed run, or without a single member that
// finished, it has nothing to compare (and no class: "round-off sensitive" would be made up).
std::string NoEnsembleReason(const std::vector<SimulationResult>& results) {
  const SimulationResult& base = results[0];
  if (base.status == SimulationStatus::kDiverged)
    return fmt::format("the unperturbed run diverged at t = {:g} s ({})", base.diverged_at,
                       base.message);
  if (!base.ok())
    return fmt::format("the unperturbed run {} at t = {:g} s ({})", StatusName(base.status),
                       base.t_end, base.message);
  for (std::size_t i = 1; i < results.size(); ++i)
    if (results[i].ok()) return {};
  return fmt::format("all {} members failed or diverged", results.size() - 1);
}

// Every comma-separated entry, empty ones included ("ulp," has two, the second refused), as
// the number lists are split (docs/cli.md §1).
std::vector<std::string> Split(const std::string& text) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = text.find(',', start);
    out.push_back(text.substr(start, comma == std::string::npos ? comma : comma - start));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

// --kick-states, --kick-sizes, --kick-signs: the shapes of the kicks during the run.
KickShapes ParseKickShapes(const std::string& states, const std::string& sizes,
                           const std::string& signs) {
  KickShapes k;
  k.states.clear();
  k.sizes.clear();
  k.signs.clear();
  for (const std::string& name : Split(states)) {
    const auto s = ParseKickState(name);
    if (!s) throw UsageError("--kick-states: unknown state '" + name + "' (x1, x2, eo, xh2)");
    k.states.push_back(*s);
  }
  for (const std::string& m : Split(sizes))
    k.sizes.push_back(m == "ulp" ? 0.0 : ParseNumber("--kick-sizes", m));
  for (const std::string& s : Split(signs)) {
    if (s != "+" && s != "-") throw UsageError("--kick-signs: '" + s + "' is not + or -");
    k.signs.push_back(s == "+" ? 1.0 : -1.0);
  }
  std::string error;
  if (!k.IsValid(&error)) throw UsageError(error);
  return k;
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
  o.departure_points = a.departure_points;
  if (a.kick_times_given || !a.kick_times.empty())
    for (const std::string& t : Split(a.kick_times))
      o.kick_times.push_back(ParseNumber("--kick-times", t));
  o.departure_shapes = ParseKickShapes(a.kick_states, a.kick_sizes, a.kick_signs);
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
    if (k.kick.active()) {
      row["kick_time"] = k.kick.t;
      row["kick_state"] = std::string(KickStateName(k.kick.state));
      row["kick_size"] = k.kick.size == 0 ? nlohmann::json("ulp") : nlohmann::json(k.kick.size);
      row["kick_sign"] = k.kick.sign;
    }
    for (const char* name : kMetricNames) row[name] = NumberOrNull(MetricOf(results[i], name));
    if (!match.empty()) row["matches"] = MatchesJointly(results[i], match);
    m.push_back(row);
  }
  return m;
}

// --explain: the departure windows of this run where one kick reproduces every --match figure
// to its printed digits.
Explanation ExplainMatch(const RoundoffRun& run, const RoundoffOptions& ro,
                         const RoundoffArgs& args) {
  if (run.match.empty()) throw UsageError("--explain needs --match (the figures to explain)");
  ExplainRun r{"run", run.config, run.options, {}};
  for (const auto& [metric, p] : run.match)
    r.figures.push_back({metric, metric, p.value, p.last_digit_unit});
  ExplainOptions eo;
  eo.shapes = ro.departure_shapes;
  eo.coarse_step = args.coarse_step;
  eo.threads = args.threads;
  try {
    return ExplainByDeparture({r}, eo);
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("--explain: ") + e.what());
  }
}

nlohmann::json ExplanationJson(const Explanation& e) {
  nlohmann::json j = {{"explained", e.Explained()},
                      {"description", e.Describe()},
                      {"members", e.members},
                      {"resolution", e.resolution},
                      {"shapes", nlohmann::json::array()}};
  for (const ShapeExplanation& s : e.shapes) {
    nlohmann::json w = nlohmann::json::array();
    for (const Window& x : s.windows) w.push_back({x.lo, x.hi});
    nlohmann::json best = nlohmann::json::array();
    for (const FigureMatch& f : s.best)
      best.push_back({{"id", f.id},
                      {"published", f.published},
                      {"value", NumberOrNull(f.value)},
                      {"digits", f.printed},
                      {"agreeing", f.agreeing}});
    j["shapes"].push_back({{"shape", s.shape.Label()},
                           {"windows", w},
                           {"best_t", NumberOrNull(s.best_t)},
                           {"best", best}});
  }
  return j;
}

}  // namespace

bool MatchesJointly(const SimulationResult& r, const std::map<std::string, PublishedValue>& match) {
  for (const auto& [metric, p] : match) {
    if (Judge(p, Tolerance{}, MetricOf(r, metric)).verdict != Verdict::kReproduced) return false;
  }
  return !match.empty();
}

RoundoffRun ComputeRoundoff(const RoundoffArgs& args) {
  if (args.threads < 0) throw UsageError(FieldMessage("--threads", args.threads, "must be >= 0"));
  RoundoffRun run;
  std::tie(run.config, run.options) = BuildLoop(args.parameters, &run.notes);
  const RoundoffOptions ro = ParseRoundoffOptions(args);
  for (double t : ro.kick_times)
    if (KickStep(t, run.options.dt) < 0 ||
        KickStep(t, run.options.dt) >= GridSteps(run.options.T, run.options.dt))
      throw UsageError(fmt::format("--kick-times: {:g} s is not before the last step of T = {:g} s",
                                   t, run.options.T));
  run.match = ParseMatch(args.match);
  if (args.explain && run.match.empty())
    throw UsageError("--explain needs --match (the figures to explain)");
  // Counted before a member is built: the exact run and every member, each T / dt steps.
  WorkCount work;
  work.Add(1 + RoundoffMemberCount(run.config, run.options, ro), run.options);
  std::string why;
  if (!args.limits.IsValid(&why)) throw UsageError(why);
  if (!WithinLimits(work, args.limits, &why)) throw UsageError("the ensemble needs " + why);
  run.members = RoundoffMembers(run.config, run.options, ro, &run.skipped);
  // The exact run, then the members batch by batch (studies/member_batches.h: lanes where they
  // are bit-identical to the scalar loop), over the ranks of an MPI run too
  // (studies/distributed_for.h). The invariant is a path fact of every run
  // (solvers/integrators/path_metrics.h): no recording needed.
  const std::vector<MemberBatch> batches = BatchMembers(run.config, run.options, run.members);
  std::vector<std::vector<SimulationResult>> unit_out;
  DistributedFor(
      static_cast<long>(batches.size()) + 1, args.threads, unit_out,
      [&](long i) {
        if (i == 0) return std::vector<SimulationResult>{Simulate(run.config, run.options)};
        return RunMemberBatch(run.config, run.options, run.members, batches[i - 1]);
      },
      {}, args.stop);
  run.results.resize(run.members.size() + 1);
  run.results[0] = std::move(unit_out[0][0]);
  for (std::size_t u = 0; u < batches.size(); ++u)
    for (std::size_t k = 0; k < batches[u].members.size(); ++k)
      run.results[1 + batches[u].members[k]] = std::move(unit_out[u + 1][k]);
  run.on_invariant.resize(run.results.size());
  for (std::size_t i = 0; i < run.results.size(); ++i)
    run.on_invariant[i] = run.results[i].ok() && run.results[i].path.on_invariant;
  run.failure = NoEnsembleReason(run.results);
  if (run.failure.empty())
    run.summary = SummariseEnsemble(run.results[0], std::span(run.results).subspan(1),
                                    std::span(run.on_invariant).subspan(1));
  if (args.explain) run.explanation = ExplainMatch(run, ro, args);
  return run;
}

nlohmann::json RoundoffJson(const RoundoffRun& run) {
  const SimulationResult& base = run.results[0];
  if (!run.summary)
    return {{"config", ConfigJson(run.config, run.options)},
            {"status", "failed"},
            {"base_status", std::string(StatusName(base.status))},
            {"message", run.failure},
            {"t_end", base.t_end}};
  nlohmann::json j = EnsembleJson(*run.summary);
  j["config"] = ConfigJson(run.config, run.options);
  j["status"] = std::string(StatusName(base.status));
  j["skipped"] = run.skipped;
  j["invariant"] = run.on_invariant[0] ? nlohmann::json("eo = 0 throughout") : nlohmann::json();
  j["runs"] = EnsembleRunsJson(run.members, run.results, run.match);
  for (std::size_t i = 1; i < run.results.size(); ++i) {
    nlohmann::json& row = j["runs"][i - 1];
    const PathMetrics& p = run.results[i].path;
    row["on_invariant"] = run.on_invariant[i] != 0;
    row["departed_at"] = NumberOrNull(p.departed_at);
    row["eo_departed_at"] = NumberOrNull(p.eo_departed_at);
    row["time_off_invariant"] = NumberOrNull(p.time_off_invariant);
  }
  if (run.explanation) j["explanation"] = ExplanationJson(*run.explanation);
  return j;
}

}  // namespace obsverify::api
