#include "reports/model_sections.h"

#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>

#include "models/field_message.h"
#include "reports/parameter_json.h"
#include "reports/report_sections.h"
#include "reports/study_json.h"
#include "reports/svg_heatmap.h"

namespace obsverify::reports {
namespace {

nlohmann::json Value(std::optional<double> v) {
  return v && std::isfinite(*v) ? nlohmann::json(*v) : nlohmann::json();
}

std::string Num(std::optional<double> v) {
  return v && !std::isnan(*v) ? fmt::format("{:.6g}", *v) : "-";
}

// A parameter's value as text, by the row's type.
std::string RowText(const ModelConfig& c, int row) {
  switch (c.model().parameters[row].type) {
    case ParameterType::kChoice:
      return c.GetText(row);
    case ParameterType::kPair: {
      const auto p = c.GetPair(row);
      return ShortestNumber(p[0]) + "," + ShortestNumber(p[1]);
    }
    default:
      return ShortestNumber(c.GetReal(row));
  }
}

struct Setting {
  std::string key;
  std::function<std::string(const ModelConfig&, const SimulationOptions&)> text;
};

// The rows and solver options of a model, as (key, text of a run's value).
std::vector<Setting> Settings(const Model& model) {
  std::vector<Setting> out;
  for (int i = 0; i < static_cast<int>(model.parameters.size()); ++i)
    out.push_back({std::string(model.parameters[i].key),
                   [i](const ModelConfig& c, const SimulationOptions&) { return RowText(c, i); }});
  out.push_back(
      {"solver", [](const ModelConfig&, const SimulationOptions& o) { return o.solver; }});
  out.push_back(
      {"dt", [](const ModelConfig&, const SimulationOptions& o) { return ShortestNumber(o.dt); }});
  out.push_back(
      {"T", [](const ModelConfig&, const SimulationOptions& o) { return ShortestNumber(o.T); }});
  out.push_back({"from", [](const ModelConfig&, const SimulationOptions& o) {
                   return ShortestNumber(o.t_from);
                 }});
  return out;
}

// Per run, "key = value" of every setting whose value is not the same in all the study's runs
// of that model.
std::vector<std::string> Differing(const Study& st, const Model& model) {
  const std::vector<Setting> settings = Settings(model);
  std::vector<std::string> out;
  std::vector<const ModelRunSpec*> runs;
  for (const ModelRunSpec& r : st.model_runs)
    if (&r.config->model() == &model) runs.push_back(&r);
  for (const ModelRunSpec* r : runs) {
    std::string cell;
    for (const Setting& s : settings) {
      const std::string mine = s.text(*r->config, r->options);
      bool same = true;
      for (const ModelRunSpec* o : runs) same &= s.text(*o->config, o->options) == mine;
      if (!same) cell += (cell.empty() ? "" : ", ") + s.key + " = " + mine;
    }
    out.push_back(cell);
  }
  return out;
}

nlohmann::json OptionsJson(const SimulationOptions& o) {
  return {{"solver", o.solver},
          {"dt", Value(o.dt)},
          {"T", o.T},
          {"from", o.t_from},
          {"sup_from", Value(o.sup_from)}};
}

nlohmann::json MetricsJson(const Model& model, const ModelRunResult& r) {
  nlohmann::json j = nlohmann::json::object();
  for (std::size_t k = 0; k < model.metrics.size(); ++k)
    j[std::string(model.metrics[k].name)] =
        r.ok() && k < r.metrics.size() ? Value(r.metrics[k]) : nlohmann::json();
  return j;
}

nlohmann::json EnsembleJson(const Model& model, const ModelRunOutcome& o) {
  if (!o.ensemble) return nullptr;
  nlohmann::json metrics = nlohmann::json::object();
  for (std::size_t k = 0; k < model.metrics.size(); ++k) {
    const auto& s = o.ensemble->metrics[k];
    if (!s) continue;
    metrics[std::string(model.metrics[k].name)] = {
        {"min", s->min},
        {"median", s->median},
        {"max", s->max},
        {"spread", s->spread},
        {"class", std::string(RoundoffClassName(s->analysis.cls))},
        {"analysis", FigureAnalysisJson(s->analysis)}};
  }
  return {{"members", o.ensemble->members},
          {"failed", o.ensemble->failed},
          {"sensitive", o.ensemble->sensitive},
          {"note", o.ensemble_note},
          {"metrics", metrics}};
}

// What a run and a ladder both say of themselves: id, label, model, scheme, parameters, options.
template <class Spec>
nlohmann::json EntryJson(const Spec& spec) {
  return {{"id", spec.id},
          {"label", spec.label},
          {"model", std::string(spec.config->model().name)},
          {"scheme", spec.config->scheme()},
          {"parameters", ParametersJson(*spec.config)},
          {"options", OptionsJson(spec.options)}};
}

nlohmann::json RunJson(const ModelRunSpec& spec, const ModelRunOutcome& o) {
  const Model& model = spec.config->model();
  nlohmann::json published = nlohmann::json::object();
  for (const auto& [name, pub] : spec.published) {
    const std::optional<double> m = o.Metric(model, name, nullptr);
    const Judgement j = JudgeCell(pub, m);
    published[name] = {{"paper", pub.text},
                       {"measured", Value(m)},
                       {"verdict", std::string(VerdictName(j.verdict))}};
  }
  nlohmann::json j = EntryJson(spec);
  j["status"] = std::string(StatusName(o.result.status));
  j["message"] = o.result.message;
  j["note"] = o.result.note;
  j["metrics"] = MetricsJson(model, o.result);
  j["on_invariant"] = o.result.on_invariant;
  j["published"] = published;
  j["roundoff"] = EnsembleJson(model, o);
  return j;
}

nlohmann::json LadderJson(const ModelLadderSpec& spec, const ModelLadderOutcome& o) {
  const Model& model = spec.config->model();
  nlohmann::json steps = nlohmann::json::array();
  for (std::size_t i = 0; i < o.runs.size(); ++i) {
    nlohmann::json order = nlohmann::json::object();
    for (std::size_t k = 0; k < model.metrics.size(); ++k)
      order[std::string(model.metrics[k].name)] = Value(o.Order(spec, static_cast<int>(k), i));
    steps.push_back({{"dt", spec.dts[i]},
                     {"status", std::string(StatusName(o.runs[i].status))},
                     {"metrics", MetricsJson(model, o.runs[i])},
                     {"order_to_next", order}});
  }
  nlohmann::json j = EntryJson(spec);
  j["steps"] = steps;
  return j;
}

nlohmann::json MapJsonOf(const ModelMapSpec& spec, const MapResult& m) {
  const Model& model = spec.options.config->model();
  nlohmann::json points = nlohmann::json::array();
  for (const MapPoint& p : m.points)
    points.push_back(
        {{"x", p.x}, {"y", p.y}, {"ok", p.ok}, {"value", Value(p.exact)}, {"reason", p.reason}});
  return {{"id", spec.id},
          {"label", spec.label},
          {"model", std::string(model.name)},
          {"x", spec.options.x.key},
          {"y", spec.options.y.key},
          {"metric", std::string(model.metrics[spec.options.metric].name)},
          {"divide_by_axes", spec.options.divide_by_axes},
          {"xs", m.xs},
          {"ys", m.ys},
          {"failed", m.failed},
          {"points", points}};
}

// The models of a study's runs, in order of first use.
std::vector<const Model*> RunModels(const Study& st) {
  std::vector<const Model*> out;
  for (const ModelRunSpec& r : st.model_runs)
    if (std::find(out.begin(), out.end(), &r.config->model()) == out.end())
      out.push_back(&r.config->model());
  return out;
}

// The published cells of a run with their verdicts: "x_pp: paper 0.0300, reproduced".
std::string PublishedCell(const ModelRunSpec& spec, const ModelRunOutcome& o) {
  std::string cell;
  for (const auto& [name, pub] : spec.published) {
    const Judgement j = JudgeCell(pub, o.Metric(spec.config->model(), name, nullptr));
    cell += fmt::format("{}{}: paper {}, {}", cell.empty() ? "" : "; ", name, pub.text,
                        VerdictName(j.verdict));
  }
  return cell;
}

std::string EnsembleCell(const Model& model, const ModelRunOutcome& o) {
  if (!o.ensemble) return "";
  std::string cell = fmt::format("{} members", o.ensemble->members);
  for (std::size_t k = 0; k < model.metrics.size(); ++k)
    if (const auto& m = o.ensemble->metrics[k])
      cell += fmt::format("; {} {}", model.metrics[k].name, RoundoffClassName(m->analysis.cls));
  if (!o.ensemble_note.empty()) cell += " (" + o.ensemble_note + ")";
  return cell;
}

ReportTable ModelRunsTable(const StudyResults& s, const Model& model) {
  const Study& st = *s.study;
  ReportTable t;
  t.caption = fmt::format("Runs of model {} ({})", model.name, st.id);
  t.header = {"run", "scheme", "settings that differ", "status"};
  for (const MetricInfo& m : model.metrics) t.header.emplace_back(m.name);
  t.header.insert(t.header.end(), {"published", "round-off ensemble"});
  t.csv = st.id + "_" + std::string(model.name) + "_runs.csv";
  const std::vector<std::string> differing = Differing(st, model);
  std::size_t n = 0;
  for (std::size_t i = 0; i < st.model_runs.size(); ++i) {
    const ModelRunSpec& spec = st.model_runs[i];
    if (&spec.config->model() != &model) continue;
    const ModelRunOutcome& o = s.model_runs[i];
    std::vector<std::string> row{spec.label, spec.config->scheme(), differing[n++],
                                 std::string(StatusName(o.result.status))};
    for (std::size_t k = 0; k < model.metrics.size(); ++k)
      row.push_back(o.result.ok() && k < o.result.metrics.size() ? Num(o.result.metrics[k]) : "-");
    row.push_back(PublishedCell(spec, o));
    row.push_back(EnsembleCell(model, o));
    t.rows.push_back(std::move(row));
  }
  return t;
}

ReportTable ModelLadderTable(const ModelLadderSpec& spec, const ModelLadderOutcome& o) {
  const Model& model = spec.config->model();
  ReportTable t;
  t.caption = fmt::format(
      "Ladder {} (model {}, scheme {}): each metric and its observed order "
      "to the next step",
      spec.label, model.name, spec.config->scheme());
  t.header = {"h (s)", "status"};
  for (const MetricInfo& m : model.metrics) {
    t.header.emplace_back(m.name);
    t.header.emplace_back("p");
  }
  t.csv = "ladder_" + spec.id + ".csv";
  for (std::size_t i = 0; i < o.runs.size(); ++i) {
    std::vector<std::string> row{ShortestNumber(spec.dts[i]),
                                 std::string(StatusName(o.runs[i].status))};
    for (std::size_t k = 0; k < model.metrics.size(); ++k) {
      row.push_back(o.runs[i].ok() ? Num(o.runs[i].metrics[k]) : "-");
      const auto p = o.Order(spec, static_cast<int>(k), i);
      row.push_back(p ? fmt::format("{:.3f}", *p) : "");
    }
    t.rows.push_back(std::move(row));
  }
  return t;
}

ReportTable ModelMapTable(const ModelMapSpec& spec, const MapResult& m) {
  const Model& model = spec.options.config->model();
  ReportTable t;
  const std::string metric(model.metrics[spec.options.metric].name);
  t.caption = fmt::format("Map {} (model {}): {}{} over ({}, {})", spec.label, model.name, metric,
                          spec.options.divide_by_axes
                              ? " / (" + spec.options.x.key + " " + spec.options.y.key + ")"
                              : "",
                          spec.options.x.key, spec.options.y.key);
  t.header = {spec.ylabel + " \\ " + spec.xlabel};
  for (double x : m.xs) t.header.push_back(ShortestNumber(x));
  for (std::size_t iy = 0; iy < m.ys.size(); ++iy) {
    std::vector<std::string> row{ShortestNumber(m.ys[iy])};
    for (std::size_t ix = 0; ix < m.xs.size(); ++ix) {
      const MapPoint& p = m.At(ix, iy);
      row.push_back(p.ok ? Num(p.exact) : "failed");
    }
    t.rows.push_back(std::move(row));
  }
  return t;
}

std::string Short(double v) { return fmt::format("{:.4g}", v); }

// The map as a heatmap: the shown value per cell, failed points grey.
Heatmap ModelMapHeatmap(const ModelMapSpec& spec, const MapResult& m) {
  const ModelMapOptions& o = spec.options;
  Heatmap h;
  h.title = spec.label + " (model " + std::string(o.config->model().name) + ")";
  h.xlabel = spec.xlabel.empty() ? o.x.key : spec.xlabel;
  h.ylabel = spec.ylabel.empty() ? o.y.key : spec.ylabel;
  h.legend_title = ModelMapValueName(o);
  for (double x : m.xs) h.xticks.push_back(Short(x));
  for (double y : m.ys) h.yticks.push_back(Short(y));
  for (const MapPoint& p : m.points) {
    const bool value = p.ok && p.exact;
    h.values.push_back(value ? *p.exact : std::numeric_limits<double>::quiet_NaN());
    h.cell_text.push_back(value ? Short(*p.exact) : "failed");
    h.cell_tooltip.push_back(fmt::format("{} = {}, {} = {}: {}", o.x.key, ShortestNumber(p.x),
                                         o.y.key, ShortestNumber(p.y),
                                         value ? ShortestNumber(*p.exact) : "failed: " + p.reason));
  }
  return h;
}

// A map in the report: its heatmap, its grid and its points as CSV.
void ModelMapEntry(ReportContext& ctx, const StudyResults& s, const ModelMapSpec& spec,
                   const MapResult& m) {
  if (!spec.description.empty()) ctx.doc.Paragraph(spec.description);
  const std::string base = "map_" + s.study->id + "_" + spec.id;
  const std::string file = base + ".svg";
  const Heatmap heatmap = ModelMapHeatmap(spec, m);
  std::ofstream out(ctx.plots_dir / file, std::ios::binary);
  out << HeatmapSvg(heatmap);
  out.close();
  if (out) {
    std::string caption = heatmap.title + ": " + ModelMapValueName(spec.options);
    if (m.failed > 0)
      caption += fmt::format(" ({} of {} points failed, grey; the CSV gives the reasons)", m.failed,
                             m.points.size());
    ctx.doc.Figure("plots/" + file, caption + ".");
  } else {
    ++ctx.plots_failed;
    ctx.doc.Paragraph("Plot " + file + " not written: " + std::strerror(errno) + ".");
  }
  ctx.doc.Table(ModelMapTable(spec, m));
  ctx.doc.Paragraph(fmt::format(
      "{} simulations. Every point: tables/{}.csv; recompute with `obsverify map` on the study "
      "file {}.",
      m.simulations, base, std::filesystem::path(s.study->path).filename().string()));
  ctx.json_files.push_back({base + ".csv", Csv(ModelMapPointsTable({{&spec, &m}}))});
}

std::vector<ReportTable> ModelTables(const StudyResults& s) {
  std::vector<ReportTable> out;
  for (const Model* model : RunModels(*s.study)) out.push_back(ModelRunsTable(s, *model));
  for (std::size_t i = 0; i < s.study->model_ladders.size(); ++i)
    out.push_back(ModelLadderTable(s.study->model_ladders[i], s.model_ladders[i]));
  for (std::size_t i = 0; i < s.study->model_maps.size(); ++i)
    out.push_back(ModelMapTable(s.study->model_maps[i], s.model_maps[i]));
  return out;
}

// A table in aligned columns for the terminal.
std::string TableText(const ReportTable& t) {
  std::vector<std::size_t> width(t.header.size());
  for (std::size_t c = 0; c < t.header.size(); ++c) width[c] = t.header[c].size();
  for (const auto& row : t.rows)
    for (std::size_t c = 0; c < row.size() && c < width.size(); ++c)
      width[c] = std::max(width[c], row[c].size());
  std::string out = t.caption + "\n";
  const auto line = [&](const std::vector<std::string>& cells) {
    for (std::size_t c = 0; c < cells.size(); ++c)
      out += fmt::format("{:<{}}{}", cells[c], width[c], c + 1 < cells.size() ? "  " : "");
    out += "\n";
  };
  line(t.header);
  for (const auto& row : t.rows) line(row);
  return out;
}

}  // namespace

bool HasModelEntries(const Study& s) {
  return !s.model_runs.empty() || !s.model_ladders.empty() || !s.model_maps.empty();
}

nlohmann::json ModelEntriesJson(const StudyResults& s) {
  const Study& st = *s.study;
  nlohmann::json runs = nlohmann::json::array(), ladders = nlohmann::json::array(),
                 maps = nlohmann::json::array();
  for (std::size_t i = 0; i < st.model_runs.size() && i < s.model_runs.size(); ++i)
    runs.push_back(RunJson(st.model_runs[i], s.model_runs[i]));
  for (std::size_t i = 0; i < st.model_ladders.size() && i < s.model_ladders.size(); ++i)
    ladders.push_back(LadderJson(st.model_ladders[i], s.model_ladders[i]));
  for (std::size_t i = 0; i < st.model_maps.size() && i < s.model_maps.size(); ++i)
    maps.push_back(MapJsonOf(st.model_maps[i], s.model_maps[i]));
  return {{"model_runs", runs}, {"model_ladders", ladders}, {"model_maps", maps}};
}

void AddModelEntriesJson(const StudyResults& s, nlohmann::json* study) {
  if (!HasModelEntries(*s.study)) return;
  nlohmann::json entries = ModelEntriesJson(s);
  for (const char* key : {"model_runs", "model_ladders", "model_maps"})
    (*study)[key] = std::move(entries[key]);
}

nlohmann::json ModelMapJson(const std::string& study, const ModelMapSpec& spec,
                            const MapResult& map) {
  nlohmann::json j = MapJsonOf(spec, map);
  j["study"] = study;
  return j;
}

std::string ModelMapText(const ModelMapSpec& spec, const MapResult& map) {
  return TableText(ModelMapTable(spec, map));
}

nlohmann::json ModelRunOutcomeJson(const ModelRunSpec& spec, const ModelRunOutcome& outcome) {
  return RunJson(spec, outcome);
}

std::string ModelEnsembleText(const Model& model, const ModelRunOutcome& o) {
  ReportTable t;
  t.caption = o.ensemble ? fmt::format("Round-off ensemble of model {}: {} members, {} failed",
                                       model.name, o.ensemble->members, o.ensemble->failed)
                         : "No round-off ensemble";
  t.header = {"metric", "exact", "min", "median", "max", "spread", "class"};
  for (std::size_t k = 0; o.ensemble && k < model.metrics.size(); ++k) {
    const auto& s = o.ensemble->metrics[k];
    if (!s) {
      t.rows.push_back({std::string(model.metrics[k].name), "-", "-", "-", "-", "-", "-"});
      continue;
    }
    t.rows.push_back({std::string(model.metrics[k].name), Num(s->exact), Num(s->min),
                      Num(s->median), Num(s->max), Num(s->spread),
                      std::string(RoundoffClassName(s->analysis.cls))});
  }
  return TableText(t);
}

std::string ModelEntriesText(const StudyResults& s) {
  std::string out;
  for (const ReportTable& t : ModelTables(s)) out.append("\n").append(TableText(t));
  return out;
}

std::vector<std::string> ModelMapCsvHeader(const ModelMapSpec& spec) {
  const ModelMapOptions& o = spec.options;
  const Model& model = o.config->model();
  return {"map",    ModelMapAxisName(model, o.x), ModelMapAxisName(model, o.y),
          "status", ModelMapValueName(o),         "reason"};
}

ReportTable ModelMapPointsTable(
    const std::vector<std::pair<const ModelMapSpec*, const MapResult*>>& maps) {
  ReportTable t;
  if (maps.empty()) return t;
  t.header = ModelMapCsvHeader(*maps[0].first);
  for (const auto& [spec, m] : maps)
    for (const MapPoint& p : m->points) {
      const bool value = p.ok && p.exact;
      t.rows.push_back({spec->id, ShortestNumber(p.x), ShortestNumber(p.y), p.ok ? "ok" : "failed",
                        value ? ShortestNumber(*p.exact) : "", p.reason});
    }
  return t;
}

void ModelStudyEntries(ReportContext& ctx, const StudyResults& s) {
  const Study& st = *s.study;
  if (!HasModelEntries(st)) return;
  for (const Model* model : RunModels(st)) ctx.doc.Table(ModelRunsTable(s, *model));
  for (std::size_t i = 0; i < st.model_ladders.size() && i < s.model_ladders.size(); ++i)
    ctx.doc.Table(ModelLadderTable(st.model_ladders[i], s.model_ladders[i]));
  for (std::size_t i = 0; i < st.model_maps.size() && i < s.model_maps.size(); ++i)
    ModelMapEntry(ctx, s, st.model_maps[i], s.model_maps[i]);
  ctx.json_files.push_back({st.id + "_model.json", ModelEntriesJson(s).dump(2)});
}

}  // namespace obsverify::reports
