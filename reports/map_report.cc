#include "reports/map_report.h"

#include <fmt/format.h>

#include <cmath>
#include <functional>
#include <limits>

#include "models/field_message.h"
#include "reports/study_json.h"

namespace obsverify::reports {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The round-off classes as categories, in a fixed order with fixed colours.
constexpr RoundoffClass kClasses[] = {RoundoffClass::kRobust, RoundoffClass::kSingular,
                                      RoundoffClass::kMultimodal, RoundoffClass::kChaotic};
constexpr const char* kClassColors[] = {"#1b9e77", "#7570b3", "#d95f02", "#e7298a"};

nlohmann::json Optional(const std::optional<double>& v) {
  return v ? NumberOrNull(*v) : nlohmann::json(nullptr);
}

std::string Cell(const std::optional<double>& v) { return v ? ShortestNumber(*v) : ""; }

std::string Short(double v) { return fmt::format("{:.4g}", v); }

std::string Quantity(const MapSpec& s) {
  const MapOptions& o = s.options;
  const std::string fig = o.over ? o.metric + " ratio" : o.metric;
  return o.value == MapValue::kClass ? "round-off class of " + fig : fig;
}

std::string ModesText(const FigureAnalysis& a) {
  std::string s;
  for (const Mode& m : a.modes)
    s += (s.empty() ? "" : "; ") +
         fmt::format("{}..{} ({:.0f}%)", Short(m.lo), Short(m.hi), 100 * m.fraction);
  return s;
}

Heatmap Frame(const MapSpec& spec, const MapResult& r, const std::string& what) {
  Heatmap h;
  h.title = (spec.title.empty() ? spec.label : spec.title) + " (" + what + ")";
  h.xlabel = spec.xlabel.empty() ? spec.options.x.key : spec.xlabel;
  h.ylabel = spec.ylabel.empty() ? spec.options.y.key : spec.ylabel;
  for (double x : r.xs) h.xticks.push_back(Short(x));
  for (double y : r.ys) h.yticks.push_back(Short(y));
  for (const MapPoint& p : r.points)
    h.cell_tooltip.push_back(fmt::format("{} = {}, {} = {}: {}", spec.options.x.key,
                                         ShortestNumber(p.x), spec.options.y.key,
                                         ShortestNumber(p.y), p.ok ? what : "failed: " + p.reason));
  return h;
}

Heatmap ValueMap(const MapSpec& spec, const MapResult& r, bool generic) {
  Heatmap h = Frame(spec, r, generic ? "generic value over the round-off ensemble" : "exact run");
  h.legend_title = Quantity(spec);
  h.log_color = spec.log_color;
  for (std::size_t k = 0; k < r.points.size(); ++k) {
    const MapPoint& p = r.points[k];
    const std::optional<double>& v = generic ? p.generic : p.exact;
    h.values.push_back(v.value_or(kNaN));
    h.cell_text.push_back(v ? Short(*v) : "failed");
    if (v) h.cell_tooltip[k].append(" ").append(ShortestNumber(*v));
  }
  return h;
}

Heatmap ClassMap(const MapSpec& spec, const MapResult& r) {
  Heatmap h = Frame(spec, r, "round-off class");
  h.legend_title = "round-off class of " +
                   (spec.options.over ? spec.options.metric + " ratio" : spec.options.metric);
  for (int c = 0; c < 4; ++c) {
    h.category_names.emplace_back(RoundoffClassName(kClasses[c]));
    h.category_colors.emplace_back(kClassColors[c]);
  }
  for (std::size_t k = 0; k < r.points.size(); ++k) {
    const MapPoint& p = r.points[k];
    int c = -1;
    for (int i = 0; i < 4; ++i)
      if (p.ok && p.cls == kClasses[i]) c = i;
    h.category.push_back(c);
    h.cell_text.push_back(c >= 0 ? std::string(RoundoffClassName(p.cls)) : "failed");
    if (p.ok && p.analysis) h.cell_tooltip[k].append(" ").append(p.analysis->Describe());
  }
  return h;
}

// One grid of a map as text: rows y from the largest, columns x.
std::string Grid(const MapSpec& spec, const MapResult& r, const std::string& title,
                 const std::function<std::string(const MapPoint&)>& cell) {
  std::string s =
      title + "\n" + fmt::format("{:>14}", spec.options.y.key + " \\ " + spec.options.x.key);
  for (double x : r.xs) s += fmt::format(" {:>11}", Short(x));
  s += "\n";
  for (std::size_t iy = r.ys.size(); iy-- > 0;) {
    s += fmt::format("{:>14}", Short(r.ys[iy]));
    for (std::size_t ix = 0; ix < r.xs.size(); ++ix)
      s += fmt::format(" {:>11}", cell(r.At(ix, iy)));
    s += "\n";
  }
  return s;
}

}  // namespace

nlohmann::json MapJson(const std::string& study, const MapSpec& spec, const MapResult& r) {
  const MapOptions& o = spec.options;
  nlohmann::json grid = nlohmann::json::array();
  for (const MapPoint& p : r.points) {
    nlohmann::json j = {
        {"x", p.x},
        {"y", p.y},
        {"ok", p.ok},
        {"reason", p.ok ? nlohmann::json(nullptr) : nlohmann::json(p.reason)},
        {"exact", Optional(p.exact)},
        {"generic", Optional(p.generic)},
        {"class", p.ok && p.cls != RoundoffClass::kNone
                      ? nlohmann::json(std::string(RoundoffClassName(p.cls)))
                      : nlohmann::json(nullptr)},
        {"ensemble", p.analysis ? FigureAnalysisJson(*p.analysis) : nlohmann::json(nullptr)}};
    if (p.ok && !p.ensemble_reason.empty() && o.Ensembles())
      j["ensemble_reason"] = p.ensemble_reason;
    grid.push_back(std::move(j));
  }
  return {{"id", spec.id},
          {"label", spec.label},
          {"study", study},
          {"x", {{"key", o.x.key}, {"values", o.x.values}}},
          {"y", {{"key", o.y.key}, {"values", o.y.values}}},
          {"metric", o.metric},
          {"value", std::string(MapValueName(o.value))},
          {"ratio", o.over.has_value()},
          {"points", std::string(MapPointsName(o.points))},
          {"ran", r.ran},
          {"reason", r.ran ? nlohmann::json(nullptr) : nlohmann::json(r.reason)},
          {"simulations", r.simulations},
          {"failed", r.failed},
          {"grid", grid}};
}

ReportTable MapPointsTable(const std::vector<std::pair<const MapSpec*, const MapResult*>>& maps) {
  ReportTable t;
  t.header = {"map",     "x_key", "x",       "y_key",          "y",     "status", "exact",
              "generic", "class", "members", "failed_members", "modes", "reason"};
  for (const auto& [spec, r] : maps) {
    for (const MapPoint& p : r->points) {
      const FigureAnalysis* a = p.analysis ? &*p.analysis : nullptr;
      t.rows.push_back(
          {spec->id, spec->options.x.key, ShortestNumber(p.x), spec->options.y.key,
           ShortestNumber(p.y), p.ok ? "ok" : "failed", Cell(p.exact), Cell(p.generic),
           p.ok && p.cls != RoundoffClass::kNone ? std::string(RoundoffClassName(p.cls)) : "",
           a ? std::to_string(a->members) : "", a ? std::to_string(a->failed) : "",
           a ? ModesText(*a) : "", p.reason});
    }
  }
  return t;
}

std::vector<std::pair<std::string, Heatmap>> MapHeatmaps(const MapSpec& spec, const MapResult& r) {
  std::vector<std::pair<std::string, Heatmap>> out;
  if (!r.ran) return out;
  const MapOptions& o = spec.options;
  if (o.value != MapValue::kClass) {
    if (o.points != MapPoints::kEnsemble) out.emplace_back("exact", ValueMap(spec, r, false));
    if (o.Ensembles()) out.emplace_back("generic", ValueMap(spec, r, true));
  }
  if (o.Ensembles()) out.emplace_back("class", ClassMap(spec, r));
  return out;
}

std::string MapText(const MapSpec& spec, const MapResult& r) {
  const MapOptions& o = spec.options;
  std::string s = fmt::format("map {}: {} over ({}, {}), points {}", spec.id, Quantity(spec),
                              o.x.key, o.y.key, MapPointsName(o.points));
  if (!r.ran) return s + ": not run: " + r.reason + "\n";
  s += fmt::format(", {} simulations, {} of {} points failed\n", r.simulations, r.failed,
                   r.points.size());
  const auto value = [](const std::optional<double>& v) { return v ? Short(*v) : "failed"; };
  if (o.value != MapValue::kClass && o.points != MapPoints::kEnsemble)
    s += Grid(spec, r, "exact run:", [&](const MapPoint& p) { return value(p.exact); });
  if (o.value != MapValue::kClass && o.Ensembles())
    s += Grid(spec, r, "generic value over the round-off ensemble:", [&](const MapPoint& p) {
      return value(p.generic);
    });
  if (o.Ensembles())
    s += Grid(spec, r, "round-off class:", [](const MapPoint& p) {
      return p.ok ? std::string(RoundoffClassName(p.cls)) : std::string("failed");
    });
  for (const MapPoint& p : r.points)
    if (!p.ok)
      s += fmt::format("failed: {} = {}, {} = {}: {}\n", o.x.key, ShortestNumber(p.x), o.y.key,
                       ShortestNumber(p.y), p.reason);
  return s;
}

}  // namespace obsverify::reports
