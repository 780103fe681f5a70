#include "reports/study_json.h"

#include <fmt/format.h>

#include <cmath>

#include "reports/result_json.h"
#include "solvers/loop/simulate.h"
#include "solvers/metric_names.h"

namespace obsverify::reports {

nlohmann::json NumberOrNull(double x) {
  return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json();
}

Judgement JudgeCell(const PublishedValue& published, std::optional<double> measured) {
  return Judge(published, Tolerance{}, measured);
}

namespace {

nlohmann::json SpreadJson(const Spread& s) {
  return {{"base", NumberOrNull(s.base)},     {"median", NumberOrNull(s.median)},
          {"min", NumberOrNull(s.min)},       {"max", NumberOrNull(s.max)},
          {"mean", NumberOrNull(s.mean)},     {"stddev", NumberOrNull(s.stddev)},
          {"spread", NumberOrNull(s.spread)}, {"base_inside", s.base_inside}};
}

nlohmann::json Optional(const std::optional<double>& x) {
  return x ? NumberOrNull(*x) : nlohmann::json();
}

}  // namespace

nlohmann::json FigureAnalysisJson(const FigureAnalysis& a) {
  nlohmann::json modes = nlohmann::json::array();
  for (const Mode& m : a.modes)
    modes.push_back({{"lo", NumberOrNull(m.lo)},
                     {"hi", NumberOrNull(m.hi)},
                     {"median", NumberOrNull(m.median)},
                     {"count", m.count},
                     {"fraction", NumberOrNull(m.fraction)}});
  return {{"class", std::string(RoundoffClassName(a.cls))},
          {"exact", NumberOrNull(a.exact)},
          {"members", a.members},
          {"failed", a.failed},
          {"on_invariant", a.on_invariant},
          {"exact_mode", a.exact_mode},
          {"majority_mode", a.majority_mode},
          {"modes", modes}};
}

nlohmann::json EnsembleJson(const EnsembleSummary& e) {
  nlohmann::json j = {{"members", e.members},       {"failed", e.failed},
                      {"sensitive", e.sensitive},   {"ise", SpreadJson(e.ise)},
                      {"itae", SpreadJson(e.itae)}, {"isc", SpreadJson(e.isc)}};
  j["ise"]["classification"] = FigureAnalysisJson(e.ise_modes);
  j["itae"]["classification"] = FigureAnalysisJson(e.itae_modes);
  j["isc"]["classification"] = FigureAnalysisJson(e.isc_modes);
  return j;
}

namespace {

nlohmann::json RunsJson(const StudyResults& s) {
  nlohmann::json runs = nlohmann::json::array();
  for (std::size_t i = 0; i < s.runs.size(); ++i) {
    const StudyRun& run = s.study->runs[i];
    const RunOutcome& o = s.runs[i];
    nlohmann::json j =
        SimulationJson(ResolveConfig(run.config, run.options), run.options, o.result);
    j["id"] = run.id;
    j["label"] = run.label;
    j["saturated_samples"] = o.saturated_samples;
    if (!run.note.empty()) j["note"] = run.note;
    if (o.ensemble) j["roundoff"] = EnsembleJson(*o.ensemble);
    if (!o.kick_sweep.empty()) {
      nlohmann::json sweep = nlohmann::json::array();
      for (std::size_t k = 0; k < o.kick_sweep.size(); ++k) {
        nlohmann::json p = {{"target", std::string(KickTargetName(run.kick_sweep_target))},
                            {"delta", run.kick_sweep[k]},
                            {"status", std::string(StatusName(o.kick_sweep[k].status))}};
        for (int m = 0; m < kMetricCount; ++m)
          p[kMetricNames[m]] = o.kick_sweep[k].ok()
                                   ? NumberOrNull(MetricValue(o.kick_sweep[k].metrics, m))
                                   : nlohmann::json();
        sweep.push_back(p);
      }
      j["kick_sweep"] = sweep;
    }
    nlohmann::json cells = nlohmann::json::object();
    for (const auto& [metric, pub] : run.published) {
      const auto m = o.Metric(metric, nullptr);
      const Judgement jd = JudgeCell(pub, m);
      cells[metric] = {{"published", pub.text},
                       {"measured", Optional(m)},
                       {"ratio", Optional(jd.ratio)},
                       {"verdict", std::string(VerdictName(jd.verdict))}};
    }
    j["published"] = cells;
    runs.push_back(j);
  }
  return runs;
}

nlohmann::json DerivedJson(const StudyResults& s) {
  nlohmann::json derived = nlohmann::json::array();
  for (std::size_t i = 0; i < s.derived.size(); ++i) {
    const DerivedRow& d = s.study->derived[i];
    const DerivedOutcome& o = s.derived[i];
    nlohmann::json j = {{"id", d.id},
                        {"label", d.label},
                        {"measure", d.measure.Describe()},
                        {"measured", Optional(o.value)}};
    if (!o.error.empty()) j["error"] = o.error;
    if (d.published) {
      const Judgement jd = JudgeCell(*d.published, o.value);
      j["published"] = d.published->text;
      j["ratio"] = Optional(jd.ratio);
      j["verdict"] = std::string(VerdictName(jd.verdict));
    }
    if (!d.note.empty()) j["note"] = d.note;
    derived.push_back(j);
  }
  return derived;
}

nlohmann::json RigRunsJson(const StudyResults& s) {
  nlohmann::json rig = nlohmann::json::array();
  for (std::size_t i = 0; i < s.rig_runs.size(); ++i) {
    const RigRunSpec& g = s.study->rig_runs[i];
    const RigRunOutcome& o = s.rig_runs[i];
    nlohmann::json seeds = nlohmann::json::array();
    for (const Metrics& m : o.per_seed)
      seeds.push_back({{"ise", NumberOrNull(m.ise)},
                       {"itae", NumberOrNull(m.itae)},
                       {"isc", NumberOrNull(m.isc)}});
    nlohmann::json pub = nlohmann::json::object();
    for (const auto& [metric, p] : g.published) pub[metric] = p.text;
    rig.push_back({{"id", g.id},
                   {"label", g.label},
                   {"synthesised", true},
                   {"scheme", std::string(SchemeName(g.scheme))},
                   {"kp", g.gains.kp},
                   {"kv", g.gains.kv},
                   {"L", g.L},
                   {"seeds", g.seeds},
                   {"mean",
                    {{"ise", NumberOrNull(o.mean.ise)},
                     {"itae", NumberOrNull(o.mean.itae)},
                     {"isc", NumberOrNull(o.mean.isc)}}},
                   {"stddev",
                    {{"ise", NumberOrNull(o.stddev.ise)},
                     {"itae", NumberOrNull(o.stddev.itae)},
                     {"isc", NumberOrNull(o.stddev.isc)}}},
                   {"per_seed", seeds},
                   {"published", pub}});
  }
  return rig;
}

nlohmann::json DepartureSweepsJson(const StudyResults& s) {
  nlohmann::json out = nlohmann::json::array();
  for (std::size_t i = 0; i < s.departures.size(); ++i) {
    const DepartureSweepSpec& d = s.study->departure_sweeps[i];
    nlohmann::json sweeps = nlohmann::json::array();
    for (std::size_t k = 0; k < s.departures[i].sweeps.size(); ++k) {
      const DepartureSweepResult& r = s.departures[i].sweeps[k];
      const ChatteringFit& f = s.departures[i].fits[k];
      nlohmann::json points = nlohmann::json::array();
      for (std::size_t p = 0; p < r.t.size(); ++p) {
        nlohmann::json q = {{"t_d", r.t[p]}, {"status", std::string(StatusName(r.runs[p].status))}};
        for (int m = 0; m < kMetricCount; ++m)
          q[kMetricNames[m]] =
              r.runs[p].ok() ? NumberOrNull(MetricValue(r.runs[p].metrics, m)) : nlohmann::json();
        q["eo_departed_at"] = NumberOrNull(r.runs[p].path.eo_departed_at);
        q["time_off_invariant"] = NumberOrNull(r.runs[p].path.time_off_invariant);
        points.push_back(q);
      }
      sweeps.push_back({{"shape", r.shape.Label()},
                        {"chattering_power", NumberOrNull(f.power)},
                        {"fit_residual", NumberOrNull(f.residual)},
                        {"fit_points", f.points},
                        {"points", points}});
    }
    out.push_back({{"id", d.id},
                   {"label", d.label},
                   {"run", d.run},
                   {"fit_from", d.fit_from},
                   {"sweeps", sweeps}});
  }
  return out;
}

}  // namespace

nlohmann::json StudyResultsJson(const StudyResults& s) {
  const nlohmann::json runs = RunsJson(s), derived = DerivedJson(s), rig = RigRunsJson(s);
  nlohmann::json j = {{"study", s.study->id},
                      {"title", s.study->title},
                      {"where", s.study->where},
                      {"file", s.study->path},
                      {"runs", runs},
                      {"derived", derived},
                      {"rig_runs", rig}};
  // Only where the study has departure sweeps, so the other studies' JSON is unchanged.
  if (!s.departures.empty()) j["departure_sweeps"] = DepartureSweepsJson(s);
  return j;
}

std::string StudyText(const StudyResults& s) {
  std::string out = fmt::format("{} — {}\n", s.study->where.empty() ? s.study->id : s.study->where,
                                s.study->title);
  for (std::size_t i = 0; i < s.runs.size(); ++i) {
    const StudyRun& run = s.study->runs[i];
    const RunOutcome& o = s.runs[i];
    out += fmt::format("  {:<34} {:<8}", run.label, StatusName(o.result.status));
    if (o.result.ok()) {
      out += fmt::format(" ISE {:<11.5g} ITAE {:<10.5g} ISC {:<9.6g}", o.result.metrics.ise,
                         o.result.metrics.itae, o.result.metrics.isc);
    } else {
      out += " " + o.result.message;
    }
    out += "\n";
    for (const auto& [metric, pub] : run.published) {
      const auto m = o.Metric(metric, nullptr);
      const Judgement jd = JudgeCell(pub, m);
      out += fmt::format("      {:<14} paper {:<10} ours {:<12} {}\n", metric, pub.text,
                         m ? fmt::format("{:.6g}", *m) : "-", VerdictName(jd.verdict));
    }
    if (o.ensemble) {
      const EnsembleSummary& e = *o.ensemble;
      out += fmt::format(
          "      round-off ensemble ({} members): ISC median {:.6g} [{:.6g}, {:.6g}], ISE "
          "median {:.5g}; {}\n",
          e.members, e.isc.median, e.isc.min, e.isc.max, e.ise.median,
          e.sensitive ? "round-off sensitive" : "not sensitive");
    }
  }
  for (std::size_t i = 0; i < s.rig_runs.size(); ++i) {
    const RigRunSpec& g = s.study->rig_runs[i];
    const RigRunOutcome& o = s.rig_runs[i];
    out += fmt::format("  {:<44} synthesised over {} seeds\n", g.label, g.seeds.size());
    for (const auto& [metric, p] : g.published) {
      const auto m = o.Metric(metric, nullptr);
      const auto sd = o.Metric(metric + ".stddev", nullptr);
      out += fmt::format("      {:<6} paper {:<9} synthesised {:.5g} +- {:.2g}\n", metric, p.text,
                         m.value_or(NAN), sd.value_or(NAN));
    }
  }
  for (std::size_t i = 0; i < s.derived.size(); ++i) {
    const DerivedRow& d = s.study->derived[i];
    const DerivedOutcome& o = s.derived[i];
    out += fmt::format("  {:<34} {:<12}", d.label, o.value ? fmt::format("{:.6g}", *o.value) : "-");
    if (d.published) {
      out += fmt::format(" paper {:<10} {}", d.published->text,
                         VerdictName(JudgeCell(*d.published, o.value).verdict));
    }
    if (!o.error.empty()) out += "  (" + o.error + ")";
    out += "\n";
  }
  return out;
}

}  // namespace obsverify::reports
