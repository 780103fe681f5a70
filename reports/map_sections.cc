// The report's parameter maps: for each [[map]] with report = true, its heatmaps (written as
// SVG here, no gnuplot needed), a table of the shown value on the grid, and the map's CSV and
// JSON under tables/.
#include <fmt/format.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "reports/map_report.h"
#include "reports/report_sections.h"

namespace obsverify::reports {
namespace {

std::string Short(double v) { return fmt::format("{:.4g}", v); }

// The grid of the value the map is about: the class, else the generic value with ensembles,
// else the exact run's.
ReportTable GridTable(const MapSpec& spec, const MapResult& r) {
  const MapOptions& o = spec.options;
  ReportTable t;
  const bool cls = o.value == MapValue::kClass, generic = !cls && o.Ensembles();
  t.caption = spec.label + (cls       ? ": round-off class"
                            : generic ? ": generic value"
                                      : ": exact run");
  t.header = {o.y.key + " \\ " + o.x.key};
  for (double x : r.xs) t.header.push_back(Short(x));
  for (std::size_t iy = r.ys.size(); iy-- > 0;) {
    std::vector<std::string> row{Short(r.ys[iy])};
    for (std::size_t ix = 0; ix < r.xs.size(); ++ix) {
      const MapPoint& p = r.At(ix, iy);
      const std::optional<double>& v = generic ? p.generic : p.exact;
      row.push_back(!p.ok ? "failed"
                    : cls ? std::string(RoundoffClassName(p.cls))
                    : v   ? Short(*v)
                          : "");
    }
    t.rows.push_back(std::move(row));
  }
  return t;
}

void MapSection(ReportContext& ctx, const StudyResults& s, const MapSpec& spec,
                const MapResult& r) {
  if (!spec.section.empty() && spec.section != ctx.section) {
    ctx.doc.Heading(2, spec.section);
    ctx.section = spec.section;
  } else if (spec.section.empty()) {
    ctx.doc.Heading(2, "Map: " + spec.label);
  }
  if (!spec.description.empty()) ctx.doc.Paragraph(spec.description);
  const std::string base = "map_" + s.study->id + "_" + spec.id;
  if (!r.ran) {
    ctx.doc.Paragraph("Map " + spec.id + " not computed: " + r.reason);
    return;
  }
  for (const auto& [suffix, heatmap] : MapHeatmaps(spec, r)) {
    const std::string file = base + "_" + suffix + ".svg";
    std::ofstream out(ctx.plots_dir / file, std::ios::binary);
    out << HeatmapSvg(heatmap);
    out.close();
    if (!out) {
      ++ctx.plots_failed;
      ctx.doc.Paragraph("Plot " + file + " not written: " + std::strerror(errno) + ".");
      continue;
    }
    std::string caption = heatmap.title + ".";
    if (!spec.caption.empty()) caption += " " + spec.caption;
    if (r.failed > 0)
      caption += fmt::format(" {} of {} points failed (grey; the CSV gives the reasons).", r.failed,
                             r.points.size());
    ctx.doc.Figure("plots/" + file, caption);
  }
  ctx.doc.Table(GridTable(spec, r));
  ctx.doc.Paragraph(fmt::format(
      "{} simulations. Every point: tables/{}.csv and tables/{}.json; recompute with "
      "`obsverify map` on the study file {}.",
      r.simulations, base, base, std::filesystem::path(s.study->path).filename().string()));
  ctx.json_files.push_back({base + ".json", MapJson(s.study->id, spec, r).dump(2)});
  ctx.json_files.push_back({base + ".csv", Csv(MapPointsTable({{&spec, &r}}))});
}

}  // namespace

void MapSections(ReportContext& ctx) {
  for (const StudyResults* s : ctx.studies)
    for (std::size_t i = 0; i < s->study->maps.size() && i < s->maps.size(); ++i)
      if (s->study->maps[i].report) MapSection(ctx, *s, s->study->maps[i], s->maps[i]);
}

}  // namespace obsverify::reports
