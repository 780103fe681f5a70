// The convergence ladders and the work-precision sweeps of the report.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "reports/convergence_json.h"
#include "reports/report_sections.h"
#include "reports/section_cells.h"

namespace obsverify::reports {
namespace {

// --- convergence ------------------------------------------------------------------------

struct Ladder {
  const ConvergenceSpec* spec;
  const ConvergenceReport* report;
};

ReportTable LadderTable(const Ladder& l) {
  ReportTable t;
  t.caption = "Ladder " + l.spec->label;
  t.header = {"h (s)", "status", "ISE", "change", "p", "ITAE", "change", "p", "ISC", "change", "p"};
  t.csv = "convergence_" + l.spec->id + ".csv";
  for (const ConvergenceRow& row : l.report->rows) {
    std::vector<std::string> cells{fmt::format("{:g}", row.h),
                                   std::string(StatusName(row.result.status))};
    for (int m = 0; m < 3; ++m) {
      cells.push_back(row.result.ok() ? fmt::format("{:.7g}", MetricValue(row.result.metrics, m))
                                      : "-");
      cells.push_back(row.change[m] ? fmt::format("{:+.3e}", *row.change[m]) : "");
      cells.push_back(row.order[m] ? fmt::format("{:.2f}", *row.order[m]) : "");
    }
    t.rows.push_back(cells);
  }
  return t;
}

void AddSummaryRows(const Ladder& l, ReportTable* summary) {
  const ConvergenceReport& r = *l.report;
  for (int m = 0; m < 3; ++m) {
    const MetricConvergence& mc = r.metrics[m];
    summary->rows.push_back(
        {l.spec->label, kMetricNames[m],
         r.rows.back().result.ok()
             ? fmt::format("{:.7g}", MetricValue(r.rows.back().result.metrics, m))
             : "-",
         mc.order.p ? fmt::format("{:.3f}", *mc.order.p) : "-",
         mc.richardson ? fmt::format("{:.7g}", *mc.richardson) : "-",
         mc.gci ? fmt::format("{:.2e}", *mc.gci) : "-",
         r.reference.available ? fmt::format("{:.7g}", MetricValue(r.reference.result.metrics, m))
                               : "not available",
         mc.order.note});
  }
}

// Relative change of metric m per halving against h, one series per ladder, with a slope-one
// guide through the middle of the range.
Plot ConvergencePlot(const std::vector<Ladder>& ladders, int m) {
  Plot p;
  p.file = std::string("convergence_") + kMetricNames[m];
  p.title = fmt::format("Explicit Euler: relative change of {} per halving of h", kMetricNames[m]);
  p.xlabel = "h (s)";
  p.ylabel = "|f(h/2) - f(h)| / |f(h/2)|";
  p.logx = p.logy = true;
  p.extra = "set key bottom right";
  double hmin = 1, hmax = 0;
  for (const Ladder& l : ladders) {
    PlotSeries s;
    s.title = l.spec->label;
    s.style = "linespoints";
    const std::vector<ConvergenceRow>& rows = l.report->rows;
    for (std::size_t i = 1; i < rows.size(); ++i) {
      if (!rows[i].change[m] || !rows[i].result.ok()) continue;
      s.x.push_back(rows[i - 1].h);
      s.y.push_back(std::abs(*rows[i].change[m] / MetricValue(rows[i].result.metrics, m)));
      hmin = std::min(hmin, rows[i - 1].h);
      hmax = std::max(hmax, rows[i - 1].h);
    }
    p.series.push_back(s);
  }
  PlotSeries guide;
  guide.title = "slope 1 (first order)";
  guide.style = "lines dt 2 lc rgb 'black'";
  guide.x = {hmin, hmax};
  guide.y = {1e-3 * hmin / hmax, 1e-3};
  p.series.push_back(guide);
  return p;
}

// --- work-precision ---------------------------------------------------------------------

ReportTable WorkPrecisionTable(const WorkPrecisionSpec& w, const WorkPrecisionResult& r) {
  ReportTable t;
  t.caption = "Work-precision points";
  t.header = {"solver",          "h",     "rtol", "ISE error", "ISC error", "seconds",
              "RHS evaluations", "status"};
  t.csv = w.id + ".csv";
  for (const WorkPrecisionPoint& pt : r.points)
    t.rows.push_back({pt.solver, pt.dt > 0 ? Num(pt.dt) : "", pt.rtol > 0 ? Num(pt.rtol) : "",
                      Num(pt.ise_error), Num(pt.isc_error), Num(pt.median_seconds),
                      std::to_string(pt.stats.rhs_evals), std::string(StatusName(pt.status))});
  return t;
}

// ISE error against a cost, one series per solver; a log axis cannot show an exact zero, so
// such a point is in the table only.
Plot WorkPrecisionPlot(const WorkPrecisionSpec& w, const WorkPrecisionResult& r, bool by_rhs) {
  Plot p;
  p.file = by_rhs ? w.id + "_rhs" : w.id;
  p.title = "Work-precision, " + w.label;
  p.xlabel = by_rhs ? "right-hand-side evaluations per run" : "median wall time per run (s)";
  p.ylabel = "relative ISE error";
  p.logx = p.logy = true;
  p.extra = "set key outside right";
  for (const WorkPrecisionPoint& pt : r.points) {
    if (p.series.empty() || p.series.back().title != pt.solver) {
      PlotSeries s;
      s.title = pt.solver;
      s.style = "linespoints";
      p.series.push_back(s);
    }
    const double cost = by_rhs ? static_cast<double>(pt.stats.rhs_evals) : pt.median_seconds;
    if (pt.ise_error > 0 && cost > 0 && pt.status == SimulationStatus::kOk) {
      p.series.back().x.push_back(cost);
      p.series.back().y.push_back(pt.ise_error);
    }
  }
  return p;
}

void WorkPrecisionSection(ReportContext& ctx, const WorkPrecisionSpec& w,
                          const WorkPrecisionResult& r) {
  ctx.doc.Heading(2, fmt::format("Work-precision of the solvers ({}, ({:g}, {:g}), T = {:g} s)",
                                 w.label, w.config.gains.kp, w.config.gains.kv, w.T));
  ctx.doc.Paragraph("Error of ISE against a tight reference (" + r.reference +
                    ") over the median wall time of one run, one run per point on a shared "
                    "machine: compare solvers within this run, not across machines. Reproduce "
                    "with `obsverify workprecision --T " +
                    fmt::format("{:g}", w.T) + "`.");
  ctx.doc.Table(WorkPrecisionTable(w, r));
  AddPlot(ctx, WorkPrecisionPlot(w, r, false),
          "Work-precision: ISE error against median wall time per run.");
  AddPlot(ctx, WorkPrecisionPlot(w, r, true),
          "Work-precision: ISE error against RHS evaluations per run.");
}

}  // namespace

void ConvergenceSection(ReportContext& ctx) {
  std::vector<Ladder> ladders;
  for (const StudyResults* s : ctx.studies)
    for (std::size_t i = 0; i < s->convergence.size(); ++i)
      ladders.push_back({&s->study->convergence[i], &s->convergence[i]});
  if (ladders.empty()) return;
  ctx.doc.Heading(2, "Step convergence of explicit Euler");
  ctx.doc.Paragraph(
      "Each configuration at a ladder of steps h (halving). Observed order p from the three "
      "finest steps (Celik et al. 2008), Richardson extrapolate f1 + (f1 - f2)/(r^p - 1), and "
      "the fine-grid GCI = 1.25 |e21/f1| / (r^p - 1) (Roache). The plots show the relative "
      "change of a metric per halving against h: a straight line of slope p is order p.");
  ReportTable summary;
  summary.caption = "Observed order, Richardson extrapolate and GCI per ladder";
  summary.header = {"ladder",     "metric", "value at finest h", "p",
                    "Richardson", "GCI",    "reference",         "note"};
  summary.csv = "convergence_summary.csv";
  for (const Ladder& l : ladders) {
    ctx.doc.Table(LadderTable(l));
    ctx.json_files.push_back(
        {"convergence_" + l.spec->id + ".json", ConvergenceJson(*l.report).dump(2)});
    AddSummaryRows(l, &summary);
  }
  ctx.doc.Table(std::move(summary));
  if (!ladders.front().report->reference.available)
    ctx.doc.Paragraph("Reference: " + ladders.front().report->reference.note + ".");
  for (int m : {0, 2})
    AddPlot(ctx, ConvergencePlot(ladders, m),
            fmt::format("Explicit Euler: relative change of {} per halving of h, per scheme "
                        "(log-log).",
                        kMetricNames[m]));
}

void WorkPrecisionSections(ReportContext& ctx) {
  for (const StudyResults* s : ctx.studies)
    for (std::size_t i = 0; i < s->work_precision.size(); ++i)
      WorkPrecisionSection(ctx, s->study->work_precision[i], s->work_precision[i]);
}

}  // namespace obsverify::reports
