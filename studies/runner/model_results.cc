#include "studies/runner/model_results.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "studies/convergence.h"

namespace obsverify {
namespace {

std::optional<double> MetricOf(const Model& model, const ModelRunResult& r, std::string_view name,
                               std::string* why) {
  const int k = model.MetricIndex(name);
  if (k < 0) {
    if (why)
      *why =
          "unknown metric '" + std::string(name) + "' of model '" + std::string(model.name) + "'";
    return std::nullopt;
  }
  if (!r.ok()) {
    if (why) *why = "the run " + std::string(StatusName(r.status)) + ": " + r.message;
    return std::nullopt;
  }
  if (k >= static_cast<int>(r.metrics.size()) || std::isnan(r.metrics[k])) {
    if (why) *why = "metric '" + std::string(name) + "' is not defined for this run";
    return std::nullopt;
  }
  return r.metrics[k];
}

}  // namespace

std::optional<double> ModelRunOutcome::Metric(const Model& model, std::string_view name,
                                              std::string* why, int member) const {
  if (member >= 0 && member < static_cast<int>(member_results.size()) &&
      model.MetricIndex(name) >= 0)
    return MetricOf(model, member_results[member], name, why);
  if (model.MetricIndex(name) >= 0) return MetricOf(model, result, name, why);
  const auto dot = name.find('.');
  if (dot != std::string_view::npos && ensemble) {
    const int k = model.MetricIndex(name.substr(0, dot));
    if (k >= 0 && ensemble->metrics[k])
      if (auto v = SpreadStat(*ensemble->metrics[k], name.substr(dot + 1))) return v;
  }
  if (why)
    *why = "unknown metric '" + std::string(name) + "' of model '" + std::string(model.name) + "'" +
           (ensemble ? "" : " (a run without an ensemble has no statistics)");
  return std::nullopt;
}

std::optional<double> ModelLadderOutcome::Order(const ModelLadderSpec& spec, int metric,
                                                std::size_t i) const {
  if (i + 1 >= runs.size() || !runs[i].ok() || !runs[i + 1].ok()) return std::nullopt;
  const double a = runs[i].metrics[metric], b = runs[i + 1].metrics[metric];
  if (!(a > 0 && b > 0)) return std::nullopt;
  return std::log(a / b) / std::log(spec.dts[i] / spec.dts[i + 1]);
}

// The three-grid estimates of the finest three steps (studies/convergence.h,
// ThreeGridConvergence): the observed order p = log(|f3 - f2| / |f2 - f1|) / log r for a
// constant ratio r, or the Richardson extrapolate f1 + (f1 - f2) / (r^p - 1).
std::optional<double> ModelLadderOutcome::ThreeGrid(const ModelLadderSpec& spec, int metric,
                                                    bool richardson, std::string* why) const {
  const std::size_t n = runs.size();
  if (n < 3) {
    if (why) *why = "a three-grid estimate needs a ladder of three steps or more";
    return std::nullopt;
  }
  for (std::size_t i = n - 3; i < n; ++i) {
    if (!runs[i].ok()) {
      if (why) *why = "a step of the ladder failed";
      return std::nullopt;
    }
  }
  const double f1 = runs[n - 1].metrics[metric], f2 = runs[n - 2].metrics[metric],
               f3 = runs[n - 3].metrics[metric];
  const MetricConvergence c = ThreeGridConvergence(f1, f2, f3, spec.dts[n - 2] / spec.dts[n - 1],
                                                   spec.dts[n - 3] / spec.dts[n - 2]);
  const std::optional<double> v = richardson ? c.richardson : c.order.p;
  if (!v && why)
    *why = "no three-grid estimate: " +
           (c.order.note.empty() ? std::string("undefined") : c.order.note);
  return v;
}

std::optional<double> ModelLadderOutcome::Metric(const ModelLadderSpec& spec, std::string_view name,
                                                 std::string* why) const {
  const Model& model = spec.config->model();
  const auto dot = name.find('.');
  const int k = dot == std::string_view::npos ? -1 : model.MetricIndex(name.substr(0, dot));
  const std::string_view what = dot == std::string_view::npos ? "" : name.substr(dot + 1);
  const std::size_t n = runs.size();
  const bool three_grid = what == "observed_order" || what == "richardson";
  if (k < 0 || (what != "order" && what != "ratio" && what != "finest" && !three_grid) || n < 2) {
    if (why)
      *why =
          "a ladder gives '<metric>.order', '.ratio', '.finest', '.observed_order' or "
          "'.richardson', not '" +
          std::string(name) + "'";
    return std::nullopt;
  }
  if (three_grid) return ThreeGrid(spec, k, what == "richardson", why);
  if (!runs[n - 1].ok() || !runs[n - 2].ok()) {
    if (why) *why = "a step of the ladder failed";
    return std::nullopt;
  }
  const double fine = runs[n - 1].metrics[k], coarse = runs[n - 2].metrics[k];
  std::optional<double> v;
  if (what == "finest") v = fine;
  if (what == "ratio" && fine != 0) v = coarse / fine;
  if (what == "order") v = Order(spec, k, n - 2);
  if (!v && why) *why = fmt::format("'{}' is undefined (a value is not positive)", name);
  return v;
}

std::optional<double> ModelMapStat(const MapResult& map, std::string_view stat, std::string* why) {
  if (stat != "min" && stat != "max") {
    if (why) *why = "a map gives '.min' or '.max', not '." + std::string(stat) + "'";
    return std::nullopt;
  }
  std::optional<double> v;
  for (const MapPoint& p : map.points) {
    if (!p.ok || !p.exact) {
      if (why) *why = "a point of the map failed: " + p.reason;
      return std::nullopt;
    }
    v = !v ? *p.exact : stat == "min" ? std::min(*v, *p.exact) : std::max(*v, *p.exact);
  }
  if (!v && why) *why = "the map has no points";
  return v;
}

WorkCount ModelEntriesWork(const Study& s) {
  WorkCount w;
  for (const ModelRunSpec& run : s.model_runs) {
    double n = 1;
    if (run.roundoff)
      n += static_cast<double>(
          ModelRoundoffMembers(run.config->model(), run.roundoff_options).size());
    w.Add(n, run.options);
  }
  for (const ModelLadderSpec& l : s.model_ladders)
    for (double h : l.dts) {
      SimulationOptions o = l.options;
      o.dt = h;
      w.Add(1, o);
    }
  for (const ModelMapSpec& m : s.model_maps) w.Add(ModelMapWork(m.options));
  return w;
}

}  // namespace obsverify
