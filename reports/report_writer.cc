#include "reports/report_writer.h"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <stdexcept>

#include "replay/rig_synth.h"
#include "reports/claims_json.h"
#include "reports/convergence_json.h"
#include "reports/gnuplot.h"
#include "reports/report_document.h"
#include "reports/study_json.h"
#include "solvers/simulate.h"
#include "studies/convergence.h"
#include "studies/parallel_for.h"
#include "studies/roundoff.h"
#include "studies/spectrum.h"
#include "studies/work_precision.h"
#include "verify/verifier.h"

namespace obsverify::cli {
namespace {

namespace fs = std::filesystem;

std::string Num(double x) {
  if (!std::isfinite(x)) return "-";
  return fmt::format("{:.5g}", x);
}
std::string Num(const std::optional<double>& x) { return x ? Num(*x) : "-"; }
std::string Dev(const Judgement& j, const PublishedValue& p) {
  if (!j.measured || p.kind != PublishedValue::Kind::kValue || p.value == 0) return "";
  return fmt::format("{:+.2f}%", 100.0 * (*j.measured - p.value) / std::abs(p.value));
}
std::string VerdictCell(const Judgement& j) {
  std::string v(VerdictName(j.verdict));
  if (j.verdict == Verdict::kDiffers && j.ratio) v += fmt::format(" (x{:.3g})", *j.ratio);
  return v;
}

// Published metrics in the paper's column order (ISE, ITAE, ISC), then the rest.
std::vector<std::pair<std::string, const PublishedValue*>> InPaperOrder(
    const std::map<std::string, PublishedValue>& published) {
  std::vector<std::pair<std::string, const PublishedValue*>> out;
  auto rank = [](const std::string& m) {
    for (int i = 0; const char* k : {"ise", "itae", "isc"}) {
      if (m == k || m.starts_with(std::string(k) + ".")) return i;
      ++i;
    }
    return 3;
  };
  for (const auto& [m, p] : published) out.push_back({m, &p});
  std::stable_sort(out.begin(), out.end(),
                   [&](const auto& a, const auto& b) { return rank(a.first) < rank(b.first); });
  return out;
}

void WriteFile(const fs::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary);
  out << text;
  if (!out) throw std::runtime_error("cannot write " + p.string());
}

// --- the study tables -------------------------------------------------------------------

std::string EnsembleText(const EnsembleSummary& e, const std::string& metric) {
  const Spread& s = metric == "ise" ? e.ise : metric == "itae" ? e.itae : e.isc;
  return fmt::format("round-off ensemble ({}): median {} [{}, {}]{}", e.members, Num(s.median),
                     Num(s.min), Num(s.max), s.base_inside ? "" : "; exact start outside");
}

void StudySection(ReportDocument& doc, const StudyResults& s) {
  const Study& st = *s.study;
  doc.Heading(2, (st.where.empty() ? st.id : st.where) + ": " + st.title);
  if (!st.description.empty()) doc.Paragraph(st.description);
  if (!s.runs.empty()) {
    ReportTable t;
    t.caption = "Runs (" + fs::path(st.path).filename().string() + ")";
    t.header = {"run", "metric", "paper", "ours", "deviation", "verdict", "note"};
    t.verdict_column = 5;
    t.csv = st.id + "_runs.csv";
    for (std::size_t i = 0; i < s.runs.size(); ++i) {
      const StudyRun& run = st.runs[i];
      const RunOutcome& o = s.runs[i];
      if (!o.result.ok()) {
        t.rows.push_back({run.label, "", "", "", "", std::string(StatusName(o.result.status)),
                          o.result.message});
        continue;
      }
      if (run.published.empty()) {
        for (const char* m : {"ise", "itae", "isc"})
          t.rows.push_back({run.label, m, "", Num(o.Metric(m, nullptr)), "", "", ""});
        continue;
      }
      for (const auto& [metric, pubp] : InPaperOrder(run.published)) {
        const PublishedValue& pub = *pubp;
        const auto m = o.Metric(metric, nullptr);
        const Judgement j = JudgeCell(pub, m);
        std::string note;
        const std::string base = metric.substr(0, metric.find('.'));
        if (o.ensemble && (base == "ise" || base == "itae" || base == "isc"))
          note = EnsembleText(*o.ensemble, base);
        t.rows.push_back({run.label, metric, pub.text, Num(m), Dev(j, pub), VerdictCell(j),
                          note.empty() ? run.note : note});
      }
    }
    doc.Table(std::move(t));
  }
  if (!s.rig_runs.empty()) {
    ReportTable t;
    t.caption = "Synthesised rig runs (" + fs::path(st.path).filename().string() +
                "): NOT the authors' hardware";
    t.header = {"run",   "metric", "paper (hardware)", "synthesised mean", "std over seeds",
                "seeds", "verdict"};
    t.verdict_column = 6;
    t.csv = st.id + "_rig_runs.csv";
    for (std::size_t i = 0; i < s.rig_runs.size(); ++i) {
      const RigRunSpec& g = st.rig_runs[i];
      const RigRunOutcome& o = s.rig_runs[i];
      for (const auto& [metric, pub] : InPaperOrder(g.published)) {
        t.rows.push_back({g.label, metric, pub->text, Num(o.Metric(metric, nullptr)),
                          Num(o.Metric(metric + ".stddev", nullptr)),
                          std::to_string(g.seeds.size()),
                          "not-checkable (synthesised, not the rig's logs)"});
      }
    }
    doc.Table(std::move(t));
  }
  if (!s.derived.empty()) {
    ReportTable t;
    t.caption = "Derived quantities";
    t.header = {"quantity", "how measured", "paper", "ours", "deviation", "verdict", "note"};
    t.verdict_column = 5;
    t.csv = st.id + "_derived.csv";
    for (std::size_t i = 0; i < s.derived.size(); ++i) {
      const DerivedRow& d = st.derived[i];
      const DerivedOutcome& o = s.derived[i];
      std::string pub, dev, verdict;
      if (d.published) {
        const Judgement j = JudgeCell(*d.published, o.value);
        pub = d.published->text;
        dev = Dev(j, *d.published);
        verdict = VerdictCell(j);
      }
      std::string measure = d.measure.Describe();
      if (measure.size() > 70) measure = measure.substr(0, 67) + "...";
      t.rows.push_back(
          {d.label, measure, pub, Num(o.value), dev, verdict, o.error.empty() ? d.note : o.error});
    }
    doc.Table(std::move(t));
  }
}

// --- convergence ------------------------------------------------------------------------

struct Ladder {
  const ConvergenceSpec* spec;
  ConvergenceReport report;
};

void ConvergenceSection(ReportDocument& doc, const std::vector<Ladder>& ladders,
                        const fs::path& dir, int* failed) {
  if (ladders.empty()) return;
  doc.Heading(2, "Step convergence of explicit Euler");
  doc.Paragraph(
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
    const ConvergenceReport& r = l.report;
    ReportTable t;
    t.caption = "Ladder " + l.spec->label;
    t.header = {"h (s)",  "status", "ISE", "change", "p", "ITAE",
                "change", "p",      "ISC", "change", "p"};
    t.csv = "convergence_" + l.spec->id + ".csv";
    for (const ConvergenceRow& row : r.rows) {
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
    doc.Table(std::move(t));
    WriteFile(dir / "tables" / ("convergence_" + l.spec->id + ".json"), ConvergenceJson(r).dump(2));
    for (int m = 0; m < 3; ++m) {
      const MetricConvergence& mc = r.metrics[m];
      summary.rows.push_back(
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
  doc.Table(std::move(summary));
  if (!ladders.empty() && !ladders.front().report.reference.available)
    doc.Paragraph("Reference: " + ladders.front().report.reference.note + ".");
  for (int m : {0, 2}) {
    Plot p;
    p.file = std::string("convergence_") + kMetricNames[m];
    p.title =
        fmt::format("Explicit Euler: relative change of {} per halving of h", kMetricNames[m]);
    p.xlabel = "h (s)";
    p.ylabel = "|f(h/2) - f(h)| / |f(h/2)|";
    p.logx = p.logy = true;
    p.extra = "set key bottom right";
    double hmin = 1, hmax = 0;
    for (const Ladder& l : ladders) {
      PlotSeries s;
      s.title = l.spec->label;
      s.style = "linespoints";
      for (std::size_t i = 1; i < l.report.rows.size(); ++i) {
        const ConvergenceRow& row = l.report.rows[i];
        if (!row.change[m] || !row.result.ok()) continue;
        s.x.push_back(l.report.rows[i - 1].h);
        s.y.push_back(std::abs(*row.change[m] / MetricValue(row.result.metrics, m)));
        hmin = std::min(hmin, l.report.rows[i - 1].h);
        hmax = std::max(hmax, l.report.rows[i - 1].h);
      }
      p.series.push_back(s);
    }
    // A slope-one guide through the middle of the range.
    PlotSeries guide;
    guide.title = "slope 1 (first order)";
    guide.style = "lines dt 2 lc rgb 'black'";
    guide.x = {hmin, hmax};
    guide.y = {1e-3 * hmin / hmax, 1e-3};
    p.series.push_back(guide);
    const std::string err = RenderPlot(p, (dir / "plots").string());
    if (err.empty()) {
      doc.Figure("plots/" + p.file + ".svg", p.title + ", per scheme (log-log).");
    } else {
      ++*failed;
      doc.Paragraph("Plot " + p.file + " not rendered: " + err);
    }
  }
}

// --- time responses and spectrum --------------------------------------------------------

struct Trace {
  std::string label;
  std::vector<double> t, e1, u, xt2;
  double h = 0;
  double t_from = 0;
};

Trace Record(const std::string& label, const LoopConfig& c, const SimulationOptions& o) {
  Trace tr;
  tr.label = label;
  tr.h = o.dt;
  Recording rec;
  rec.every = 0;
  rec.sink = [&tr](const TrajectorySample& s) {
    tr.t.push_back(s.t);
    tr.e1.push_back(s.out.e1);
    tr.u.push_back(s.out.u);
    tr.xt2.push_back(s.out.v - s.x[1]);
  };
  SimulationOptions full = o;
  full.t_from = 0;  // the traces always start at 0
  Simulate(c, full, &rec);
  return tr;
}

PlotSeries Series(const Trace& tr, const std::vector<double>& y, double t_max) {
  PlotSeries s;
  s.title = tr.label;
  for (std::size_t i = 0; i < tr.t.size() && tr.t[i] <= t_max; ++i) {
    s.x.push_back(tr.t[i]);
    s.y.push_back(y[i]);
  }
  return s;
}

void TraceFigure(ReportDocument& doc, const fs::path& dir, const std::string& file,
                 const std::string& title, const std::string& ylabel,
                 const std::vector<PlotSeries>& series, const std::string& caption, int* failed) {
  Plot p;
  p.file = file;
  p.title = title;
  p.xlabel = "t (s)";
  p.ylabel = ylabel;
  p.series = series;
  const std::string err = RenderPlot(p, (dir / "plots").string());
  if (err.empty()) {
    doc.Figure("plots/" + file + ".svg", caption);
  } else {
    ++*failed;
    doc.Paragraph("Plot " + file + " not rendered: " + err);
  }
}

// --- the claims table -------------------------------------------------------------------

ReportTable ClaimsTable(const Verification& v) {
  ReportTable t;
  t.caption = "Every claim with its verdict (data/claims.toml)";
  t.header = {"id",        "where",   "quantity", "paper", "ours",
              "deviation", "verdict", "expected", "note"};
  t.verdict_column = 6;
  t.csv = "claims.csv";
  for (const ClaimResult& r : v.results()) {
    const Claim& c = *r.claim;
    t.rows.push_back(
        {c.id, c.where, c.quantity, c.published.text, Num(r.judgement.measured),
         Dev(r.judgement, c.published), VerdictCell(r.judgement),
         std::string(ExpectationName(c.expect)) + (r.unexpected() ? " (does not)" : ""), r.note});
  }
  return t;
}

const StudyRun* FindRun(const Verification& v, std::string_view study, std::string_view run) {
  for (const Study& s : v.studies())
    if (s.id == study) return s.FindRun(run);
  return nullptr;
}

// Work-precision diagram of the smooth I&I loop, on a 10 s horizon so that the
// report stays fast; `obsverify workprecision` runs the full 60 s ladder, `sampled` included
// (it restarts the plant solver every sample and is left out here for time).
void WorkPrecisionSection(ReportDocument& doc, const fs::path& dir, int* failed) {
  WorkPrecisionOptions o;
  o.config.scheme = Scheme::kIi;
  o.T = 10;
  o.repeats = 3;
  o.dts = {1e-3, 5e-4, 2.5e-4, 1.25e-4};
  o.rtols = {1e-4, 1e-6, 1e-8};
  o.solvers = {"euler", "rk4", "dopri5", "cash-karp54", "rosenbrock4", "cvode-bdf", "cvode-adams"};
  std::string error;
  if (!o.IsValid(&error)) {
    doc.Paragraph("Work-precision not run: " + error);
    return;
  }
  const WorkPrecisionResult r = RunWorkPrecision(o);
  doc.Heading(2, "Work-precision of the solvers (I&I loop, (1600, 1100), T = 10 s)");
  doc.Paragraph("Error of ISE against a tight reference (" + r.reference +
                ") over the median wall time of one run, one run per point on a shared "
                "machine: compare solvers within this run, not across machines. Reproduce "
                "with `obsverify workprecision --T 10`.");
  ReportTable t;
  t.caption = "Work-precision points";
  t.header = {"solver",          "h",     "rtol", "ISE error", "ISC error", "seconds",
              "RHS evaluations", "status"};
  t.csv = "work_precision.csv";
  Plot p;
  p.file = "work_precision";
  p.title = "Work-precision, I&I loop";
  p.xlabel = "median wall time per run (s)";
  p.ylabel = "relative ISE error";
  p.logx = p.logy = true;
  p.extra = "set key outside right";
  for (const WorkPrecisionPoint& pt : r.points) {
    t.rows.push_back({pt.solver, pt.dt > 0 ? Num(pt.dt) : "", pt.rtol > 0 ? Num(pt.rtol) : "",
                      Num(pt.ise_error), Num(pt.isc_error), Num(pt.median_seconds),
                      std::to_string(pt.stats.rhs_evals), std::string(StatusName(pt.status))});
    if (p.series.empty() || p.series.back().title != pt.solver) {
      PlotSeries s;
      s.title = pt.solver;
      s.style = "linespoints";
      p.series.push_back(s);
    }
    // A log axis cannot show an exact zero: such a point is in the table only.
    if (pt.ise_error > 0 && pt.median_seconds > 0 && pt.status == SimulationStatus::kOk) {
      p.series.back().x.push_back(pt.median_seconds);
      p.series.back().y.push_back(pt.ise_error);
    }
  }
  doc.Table(std::move(t));
  // The same points against RHS evaluations: a cost that does not depend on machine load.
  Plot q = p;
  q.file = "work_precision_rhs";
  q.xlabel = "right-hand-side evaluations per run";
  for (PlotSeries& s : q.series) s.x.clear(), s.y.clear();
  std::size_t series = 0;
  for (std::size_t i = 0; i < r.points.size(); ++i) {
    const WorkPrecisionPoint& pt = r.points[i];
    if (i > 0 && pt.solver != r.points[i - 1].solver) ++series;
    if (pt.ise_error > 0 && pt.status == SimulationStatus::kOk) {
      q.series[series].x.push_back(static_cast<double>(pt.stats.rhs_evals));
      q.series[series].y.push_back(pt.ise_error);
    }
  }
  for (const auto& [plot, caption] :
       {std::pair{&p, "Work-precision: ISE error against median wall time per run."},
        std::pair{&q, "Work-precision: ISE error against RHS evaluations per run."}}) {
    const std::string err = RenderPlot(*plot, (dir / "plots").string());
    if (err.empty()) {
      doc.Figure("plots/" + plot->file + ".svg", caption);
    } else {
      ++*failed;
      doc.Paragraph("Plot " + plot->file + " not rendered: " + err);
    }
  }
}

void PrepareDir(const fs::path& out) {
  std::error_code ec;
  if (!fs::exists(out, ec)) return;
  if (!fs::is_directory(out, ec))
    throw std::runtime_error(out.string() + " exists and is not a folder");
  const bool ours = fs::exists(out / "report.md", ec) || fs::is_empty(out, ec);
  if (!ours)
    throw std::runtime_error("refusing to replace " + out.string() +
                             ": it is not an obsverify report folder (no report.md)");
}

}  // namespace

ReproduceSummary Reproduce(const ReproduceOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const fs::path out = options.out_dir;
  PrepareDir(out);
  const RunnerOptions runner{options.threads, options.progress};
  std::unique_ptr<Verification> v = Verification::Run(options.data_dir, runner);

  // Staging folder beside the target, renamed into place when complete.
  const fs::path stage =
      out.parent_path() / (out.filename().string() + ".partial-" + std::to_string(getpid()));
  fs::remove_all(stage);
  fs::create_directories(stage / "tables");
  fs::create_directories(stage / "plots");

  ReportDocument doc;
  int failed = 0;
  const VerificationSummary sum = v->Summary();
  doc.Paragraph(
      "Re-computation of every table of \"A Fair Comparison of Sliding-Mode and "
      "Immersion-and-Invariance Observers\" with obsverify: the published value beside ours, "
      "the deviation, and a verdict by the tolerance rule max(1% relative, one unit in the last "
      "printed digit). Explicit Euler throughout unless a section says otherwise. Verdicts are "
      "measured on every run; nothing is hard-coded.");
  doc.Heading(2, "Summary");
  doc.Paragraph(fmt::format(
      "{} claims: {} reproduced, {} reproduced-generic (the exact run sits on an invariant; the "
      "value that survives round-off matches), {} realisation (one mode of a round-off "
      "ensemble), {} differ, {} not checkable here. {} claims do not give the verdict we "
      "expected (listed in the claims table).",
      sum.total, sum.reproduced, sum.reproduced_generic, sum.realisation, sum.differs,
      sum.not_checkable, sum.unexpected));
  doc.Paragraph(
      "Why the I&I figures differ: the paper's I&I observer is built from Proposition 1 of "
      "Cervantes-Perez et al., which is not published. Ours realises the paper's error equation "
      "(iierr) exactly (docs/model.md §1.5) with thh(0) = (0, 0); it is not necessarily the "
      "authors' "
      "observer, so its figures are measured and shown but not expected to match.");
  doc.Paragraph(
      "Why the exact-start sign rows differ: with an exact prior and start the sign STA keeps "
      "eo = 0 (sign(0) = 0), so it equals the boundary layer. The round-off ensembles (the sign "
      "runs repeated with xh2(0) moved by +-1..4 eps) show what the figure is once the surface "
      "is left; where the published value falls inside that ensemble it is a round-off "
      "realisation, not a property of the configuration.");

  // Studies in the paper's order, then any others.
  const std::vector<std::string> order = {"poles",  "table1", "table2", "kp_eff",  "table3",
                                          "table4", "table5", "table6", "hardware"};
  std::vector<const StudyResults*> sorted;
  for (const std::string& id : order)
    if (const StudyResults* s = v->study_set().Find(id)) sorted.push_back(s);
  for (const StudyResults& s : v->study_set().results())
    if (std::find(order.begin(), order.end(), s.study->id) == order.end()) sorted.push_back(&s);

  for (const StudyResults* s : sorted) {
    if (s->runs.empty() && s->derived.empty() && s->rig_runs.empty()) continue;
    StudySection(doc, *s);
    WriteFile(stage / "tables" / (s->study->id + ".json"), StudyResultsJson(*s).dump(2));
  }

  // Round-off ensembles across all studies.
  {
    ReportTable t;
    t.caption =
        "Round-off sensitivity: runs repeated with xh2(0) + k eps max(|xh2(0)|, 1), k = "
        "+-1..N/2";
    t.header = {"run", "metric", "exact start", "ensemble median",
                "min", "max",    "paper",       "round-off sensitive"};
    t.csv = "roundoff.csv";
    for (const StudyResults* s : sorted) {
      for (std::size_t i = 0; i < s->runs.size(); ++i) {
        const RunOutcome& o = s->runs[i];
        if (!o.ensemble) continue;
        const StudyRun& run = s->study->runs[i];
        const std::pair<const char*, const Spread*> rows[] = {
            {"ise", &o.ensemble->ise}, {"itae", &o.ensemble->itae}, {"isc", &o.ensemble->isc}};
        for (const auto& [m, sp] : rows) {
          const auto it = run.published.find(m);
          t.rows.push_back({s->study->id + "/" + run.id, m, Num(sp->base), Num(sp->median),
                            Num(sp->min), Num(sp->max),
                            it == run.published.end() ? "" : it->second.text,
                            o.ensemble->sensitive ? "yes" : "no"});
        }
      }
    }
    if (!t.rows.empty()) {
      doc.Heading(2, "Round-off sensitivity of the sign STA");
      doc.Paragraph(
          "A figure that moves when the initial observer error is moved by a few units of "
          "round-off is a property of the arithmetic, not of the method. Reproduce one with "
          "`obsverify roundoff --scheme sta-sign --kp 2500 --kv 100 --L 20 --dt 1e-3`.");
      doc.Table(std::move(t));
    }
  }

  // Convergence ladders (each runs its steps in parallel).
  std::vector<Ladder> ladders;
  for (const Study& s : v->studies())
    for (const ConvergenceSpec& c : s.convergence) ladders.push_back({&c, {}});
  ParallelFor(static_cast<long>(ladders.size()), options.threads, [&](long i) {
    const ConvergenceSpec& c = *ladders[i].spec;
    ConvergenceOptions co;
    co.dts = c.dts;
    co.reference_solver = c.reference_solver;
    co.threads = 1;  // the ladders themselves run in parallel
    ladders[i].report = RunConvergence(c.config, c.options, co);
  });
  ConvergenceSection(doc, ladders, stage, &failed);
  WorkPrecisionSection(doc, stage, &failed);

  // Time responses of Panels A and B, and the control spectrum.
  struct TraceSpec {
    const char* run;
    const char* label;
    bool perturb;
  };
  const std::vector<TraceSpec> panel_a = {{"A_ii", "I&I", false},
                                          {"A_bl", "STA + b.l.", false},
                                          {"A_sign", "STA + sign, xh2(0) + 1 eps", true}};
  const std::vector<TraceSpec> panel_b = {{"B_ii", "I&I (1600, 400)", false},
                                          {"B_bl", "STA + b.l. (6400, 160)", false},
                                          {"B_sign", "STA + sign (6400, 160)", false}};
  std::vector<std::pair<const TraceSpec*, const StudyRun*>> jobs;
  for (const auto* set : {&panel_a, &panel_b})
    for (const TraceSpec& t : *set)
      if (const StudyRun* r = FindRun(*v, "table6", t.run)) jobs.push_back({&t, r});
  std::vector<Trace> traces(jobs.size());
  ParallelFor(static_cast<long>(jobs.size()), options.threads, [&](long i) {
    LoopConfig c = jobs[i].second->config;
    if (jobs[i].first->perturb) c.xh2_0 += std::numeric_limits<double>::epsilon();
    traces[i] = Record(jobs[i].first->label, c, jobs[i].second->options);
  });
  if (!traces.empty()) {
    doc.Heading(2, "Time responses (Table 6, Panels A and B, h = 1 ms)");
    std::vector<PlotSeries> a_e1, a_u, b_e1, b_u, a_xt, b_xt;
    for (std::size_t i = 0; i < traces.size(); ++i) {
      const bool is_a = std::string_view(jobs[i].first->run).starts_with("A_");
      (is_a ? a_e1 : b_e1).push_back(Series(traces[i], traces[i].e1, 3.0));
      (is_a ? a_u : b_u).push_back(Series(traces[i], traces[i].u, 0.5));
      (is_a ? a_xt : b_xt).push_back(Series(traces[i], traces[i].xt2, 0.5));
    }
    TraceFigure(doc, stage, "panel_a_e1", "Panel A: tracking error e1(t)", "e1 (rad)", a_e1,
                "Panel A, e1(t) over the first 3 s. The sign STA is shown started 1 eps off its "
                "surface (started exactly on it, it coincides with the boundary layer).",
                &failed);
    TraceFigure(doc, stage, "panel_a_u", "Panel A: control u(t)", "u (N m)", a_u,
                "Panel A, u(t) over the first 0.5 s (saturation at +-200).", &failed);
    TraceFigure(doc, stage, "panel_b_e1", "Panel B: tracking error e1(t)", "e1 (rad)", b_e1,
                "Panel B, e1(t) over the first 3 s.", &failed);
    TraceFigure(doc, stage, "panel_b_u", "Panel B: control u(t)", "u (N m)", b_u,
                "Panel B, u(t) over the first 0.5 s.", &failed);
    std::vector<PlotSeries> xt = b_xt;
    for (const PlotSeries& s : a_xt) xt.push_back(s);
    for (std::size_t i = 0; i < xt.size(); ++i)
      xt[i].title = (i < b_xt.size() ? "B: " : "A: ") + xt[i].title;
    TraceFigure(doc, stage, "observer_error", "Velocity observer error xh2 - x2", "rad/s", xt,
                "Velocity observer error xh2 - x2 over the first 0.5 s, Panels A (exact start) "
                "and B (STA from xh2(0) = 2 rad/s with the prior (0.01, 0.01)).",
                &failed);

    // Spectrum of u from t = 2 s (the paper's spectrum figure uses the same window).
    ReportTable bands;
    bands.caption =
        "Energy of u by frequency band, Panel B runs, t >= 2 s, h = 1 ms (simulation; the "
        "paper's spectrum figure is of the hardware rig at 2 ms)";
    bands.csv = "spectrum_bands.csv";
    bands.header = {"run"};
    Plot sp;
    sp.file = "spectrum";
    sp.title = "Power spectrum of u (Panel B, t >= 2 s)";
    sp.xlabel = "f (Hz)";
    sp.ylabel = "fraction of energy per Hz";
    sp.logx = true;
    sp.logy = true;
    sp.extra = "set key bottom left";
    // The paper's bands plus the two in between, and for the plot a log-spaced comb of narrow
    // bands: one spectrum helper (studies/spectrum.h) for both.
    const double h = traces.front().h, fn = 0.5 / h;
    std::vector<FrequencyBand> paper = PaperBands(h);
    const std::vector<FrequencyBand> b = {paper[0],
                                          {"5_20hz", 5.0, 20.0},
                                          paper[1],
                                          {"100hz_0.8fn", 100.0, paper[2].lo_hz},
                                          paper[2]};
    for (const FrequencyBand& fb : b) bands.header.push_back(fb.name);
    std::vector<FrequencyBand> comb;
    const int kComb = 90;
    const double f0 = 0.05;
    for (int k = 0; k < kComb; ++k) {
      const double lo = f0 * std::pow(fn / f0, static_cast<double>(k) / kComb);
      const double hi = f0 * std::pow(fn / f0, static_cast<double>(k + 1) / kComb);
      comb.push_back({"", lo, hi});
    }
    for (std::size_t i = 0; i < traces.size(); ++i) {
      if (!std::string_view(jobs[i].first->run).starts_with("B_")) continue;
      const Trace& tr = traces[i];
      std::vector<double> u;
      for (std::size_t k = 0; k < tr.t.size(); ++k)
        if (tr.t[k] >= 2.0 - 1e-9) u.push_back(tr.u[k]);
      if (u.size() < 2) continue;
      const SpectrumBands s = BandEnergies(u, tr.h, b);
      std::vector<std::string> row{tr.label};
      for (const BandEnergy& e : s.bands) row.push_back(fmt::format("{:.2f}%", 100 * e.fraction));
      bands.rows.push_back(row);
      const SpectrumBands c = BandEnergies(u, tr.h, comb);
      PlotSeries ps;
      ps.title = tr.label;
      ps.style = "linespoints pt 7 ps 0.4";
      for (const BandEnergy& e : c.bands) {
        if (e.fraction <= 0) continue;
        // Energy density: fraction per Hz at the band's geometric centre.
        ps.x.push_back(std::sqrt(e.band.lo_hz * e.band.hi_hz));
        ps.y.push_back(e.fraction / (e.band.hi_hz - e.band.lo_hz));
      }
      sp.series.push_back(ps);
    }
    doc.Heading(2, "Control spectrum");
    doc.Paragraph(
        "Energy of u over [2 s, 60 s] by band (studies/spectrum.h: one FFT, Parseval, DC "
        "included). 'Near Nyquist' is [0.8 f_N, f_N], a reading: the paper does not define it. "
        "The plot sums the same spectrum over log-spaced bands.");
    doc.Table(std::move(bands));
    const std::string err = RenderPlot(sp, (stage / "plots").string());
    if (err.empty()) {
      doc.Figure("plots/spectrum.svg", "Power spectrum of u for the Panel B runs (t >= 2 s).");
    } else {
      ++failed;
      doc.Paragraph("Plot spectrum not rendered: " + err);
    }
  }

  // Figure 2 of the paper (spectrum of the hardware control) on synthesised rig runs.
  {
    struct SpecRun {
      Scheme scheme;
      const char* label;
      std::array<const char*, 3> paper;  // below 5 Hz, 20-100 Hz, near Nyquist (%)
    };
    const SpecRun runs[] = {{Scheme::kStaSign, "STA + signum, L = 40", {"87.5", "7.8", "3.6"}},
                            {Scheme::kIi, "I&I", {"99.1", "", ""}}};
    ReportTable t;
    t.caption =
        "Figure 2 on synthesised rig runs (400, 40), seed 1, duty from t = 2 s: energy by band, "
        "% (NOT the authors' hardware)";
    t.header = {"run", "band", "paper (hardware)", "synthesised", "verdict"};
    t.verdict_column = 4;
    t.csv = "spectrum_rig_synth.csv";
    std::vector<SynthesisedTrackingRun> logs(2);
    ParallelFor(2, options.threads, [&](long i) {
      RigSynthOptions o;
      o.experiment = RigExperiment::kTracking;
      o.scheme = runs[i].scheme;
      logs[i] = SynthesiseTrackingRun(o);
    });
    for (int i = 0; i < 2; ++i) {
      const RigLog& log = logs[i].log;
      if (log.size() < 2) continue;
      const double h = log.t[1] - log.t[0];
      std::vector<double> duty;
      for (std::size_t k = 0; k < log.size(); ++k)
        if (log.t[k] >= 2.0 - 1e-9) duty.push_back(log.duty[k]);
      const SpectrumBands b = BandEnergies(duty, h, PaperBands(h));
      for (std::size_t k = 0; k < b.bands.size() && k < 3; ++k) {
        t.rows.push_back({runs[i].label, b.bands[k].band.name, runs[i].paper[k],
                          fmt::format("{:.1f}", 100 * b.bands[k].fraction),
                          "not-checkable (synthesised)"});
      }
    }
    doc.Heading(2, "Figure 2 (control spectrum) on synthesised rig runs");
    doc.Table(std::move(t));
  }

  doc.Heading(2, "Hardware (Section 9): what can and cannot be checked");
  doc.Paragraph(
      "The measured hardware figures (Tables 7 and 8, the spectrum figure) need the authors' rig "
      "logs, which are not published: they are claims marked not-checkable. The arithmetic "
      "around them (encoder quantum, gains, damping ratios, poles, time constants) is checked "
      "in the hardware arithmetic table, and the 'Tables 7 and 8' section shows the same "
      "protocol on synthesised rig runs, labelled as such, for orientation only.");

  doc.Heading(2, "All claims");
  doc.Table(ClaimsTable(*v));
  WriteFile(stage / "tables" / "claims.json", ClaimsJson(*v).dump(2));

  // CSV of every table that names one.
  for (const ReportBlock& b : doc.blocks())
    if (b.kind == ReportBlock::Kind::kTable && !b.table.csv.empty())
      WriteFile(stage / "tables" / b.table.csv, Csv(b.table));

  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  doc.Paragraph(
      fmt::format("Computed in {:.2f} s on {} threads.", seconds, ResolveThreads(options.threads)));
  const std::string title = "obsverify: the paper's tables recomputed";
  WriteFile(stage / "report.md", doc.Markdown(title));
  WriteFile(stage / "report.html", doc.Html(title));

  std::error_code ec;
  fs::remove_all(out, ec);
  if (!out.parent_path().empty()) fs::create_directories(out.parent_path());
  fs::rename(stage, out);

  ReproduceSummary r;
  r.out_dir = out.string();
  r.tables = doc.tables();
  r.figures = doc.figures();
  r.plots_failed = failed;
  r.claims = sum.total;
  r.reproduced = sum.reproduced;
  r.differs = sum.differs;
  r.not_checkable = sum.not_checkable;
  r.seconds = seconds;
  return r;
}

}  // namespace obsverify::cli
