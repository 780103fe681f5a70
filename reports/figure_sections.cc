// The [[figure]], [[spectrum]] and [[sweep_plot]] entries of the report.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "reports/report_sections.h"
#include "reports/section_cells.h"
#include "studies/spec/toml_reader.h"

namespace obsverify::reports {
namespace {

// Figure entries with the same `section` share one heading.
void SectionHeading(ReportContext& ctx, const std::string& section) {
  if (section.empty() || section == ctx.section) return;
  ctx.doc.Heading(2, section);
  ctx.section = section;
}

// --- traces, figures and spectra --------------------------------------------------------

const TraceOutcome& TraceOf(const StudyResults& s, const std::string& id) {
  return *s.FindTrace(id);  // ids were checked when the study was loaded
}

std::string TraceLabel(const StudyResults& s, const std::string& id) {
  return s.study->FindTrace(id)->label;
}

PlotSeries Series(const std::string& title, const TraceOutcome& tr, const std::string& signal,
                  double until) {
  PlotSeries s;
  s.title = title;
  const auto it = tr.signals.find(signal);
  if (it == tr.signals.end()) return s;
  for (std::size_t i = 0; i < tr.t.size() && (until <= 0 || tr.t[i] <= until); ++i) {
    s.x.push_back(tr.t[i]);
    s.y.push_back(it->second[i]);
  }
  return s;
}

void FigureSection(ReportContext& ctx, const StudyResults& s, const FigureSpec& f) {
  SectionHeading(ctx, f.section);
  Plot p;
  p.file = f.id;
  p.title = f.title;
  p.xlabel = "t (s)";
  p.ylabel = f.ylabel;
  for (std::size_t i = 0; i < f.traces.size(); ++i) {
    const std::string title = f.labels.empty() ? TraceLabel(s, f.traces[i]) : f.labels[i];
    p.series.push_back(Series(title, TraceOf(s, f.traces[i]), f.signal, f.until));
  }
  AddPlot(ctx, p, f.caption);
}

// One row per trace, one column per band.
ReportTable BandsTable(const StudyResults& s, const SpectrumSpec& sp, const SpectrumOutcome& o) {
  ReportTable t;
  t.caption = sp.caption;
  t.csv = sp.id + ".csv";
  t.header = {"run"};
  for (const BandSpec& b : sp.bands) t.header.push_back(b.name);
  for (std::size_t i = 0; i < sp.traces.size(); ++i) {
    if (!o.bands[i]) continue;
    std::vector<std::string> row{TraceLabel(s, sp.traces[i])};
    for (const BandEnergy& e : o.bands[i]->bands)
      row.push_back(fmt::format("{:.{}f}%", 100 * e.fraction, sp.decimals));
    t.rows.push_back(row);
  }
  return t;
}

const ClaimResult* FindClaim(const Verification& v, const std::string& id) {
  for (const ClaimResult& r : v.results())
    if (r.claim->id == id) return &r;
  return nullptr;
}

// A synthesised trace is never judged; a simulated one by the claim's own tolerance.
std::vector<std::string> BandCells(const ReportContext& ctx, const SpectrumSpec& sp,
                                   const TraceOutcome& tr, const std::string& claim_id,
                                   double percent) {
  std::string paper, verdict = tr.synthesised ? "not-checkable (synthesised)" : "";
  if (!claim_id.empty()) {
    const Claim& c = *FindClaim(*ctx.verification, claim_id)->claim;  // CheckSpectrumClaims
    paper = c.published.text;
    if (!tr.synthesised) verdict = VerdictCell(Judge(c.published, c.tolerance, percent));
  }
  return {paper, fmt::format("{:.{}f}", percent, sp.decimals), verdict};
}

// One row per (trace, band), beside the paper's figures named by the spectrum's claims.
ReportTable ClaimsBandsTable(const ReportContext& ctx, const StudyResults& s,
                             const SpectrumSpec& sp, const SpectrumOutcome& o) {
  const bool synthesised = std::any_of(sp.traces.begin(), sp.traces.end(),
                                       [&](const auto& id) { return TraceOf(s, id).synthesised; });
  ReportTable t;
  t.caption = sp.caption;
  t.header = {"run", "band", synthesised ? "paper (hardware)" : "paper",
              synthesised ? "synthesised" : "ours", "verdict"};
  t.verdict_column = 4;
  t.csv = sp.id + ".csv";
  for (std::size_t i = 0; i < sp.traces.size(); ++i) {
    if (!o.bands[i]) continue;
    const auto claims = sp.claims.find(sp.traces[i]);
    for (const BandEnergy& e : o.bands[i]->bands) {
      std::string claim;
      if (claims != sp.claims.end() && claims->second.contains(e.band.name))
        claim = claims->second.at(e.band.name);
      std::vector<std::string> row{TraceLabel(s, sp.traces[i]), e.band.name};
      for (std::string& c : BandCells(ctx, sp, TraceOf(s, sp.traces[i]), claim, 100 * e.fraction))
        row.push_back(std::move(c));
      t.rows.push_back(std::move(row));
    }
  }
  return t;
}

// Energy density (fraction per Hz) at each narrow band's geometric centre.
Plot CombPlot(const StudyResults& s, const SpectrumSpec& sp, const SpectrumOutcome& o) {
  Plot p;
  p.file = sp.plot;
  p.title = sp.title;
  p.xlabel = "f (Hz)";
  p.ylabel = "fraction of energy per Hz";
  p.logx = p.logy = true;
  p.extra = "set key bottom left";
  for (std::size_t i = 0; i < sp.traces.size(); ++i) {
    if (!o.comb[i]) continue;
    PlotSeries ps;
    ps.title = TraceLabel(s, sp.traces[i]);
    ps.style = "linespoints pt 7 ps 0.4";
    for (const BandEnergy& e : o.comb[i]->bands) {
      if (e.fraction <= 0) continue;
      ps.x.push_back(std::sqrt(e.band.lo_hz * e.band.hi_hz));
      ps.y.push_back(e.fraction / (e.band.hi_hz - e.band.lo_hz));
    }
    p.series.push_back(ps);
  }
  return p;
}

void SpectrumSection(ReportContext& ctx, const StudyResults& s, const SpectrumSpec& sp,
                     const SpectrumOutcome& o) {
  SectionHeading(ctx, sp.section);
  if (!sp.description.empty()) ctx.doc.Paragraph(sp.description);
  ctx.doc.Table(sp.claims.empty() ? BandsTable(s, sp, o) : ClaimsBandsTable(ctx, s, sp, o));
  if (sp.comb > 0) AddPlot(ctx, CombPlot(s, sp, o), sp.plot_caption);
}

double SweepParameter(const StudyRun& run, const std::string& x) {
  if (x == "dt") return run.options.dt;
  if (x == "kp") return run.config.gains.kp;
  if (x == "kv") return run.config.gains.kv;
  if (x == "L") return run.config.L;
  return run.config.nu;  // "nu": the parser admits no other name
}

std::optional<double> SweepMetric(const StudyResults& s, const std::string& id,
                                  const std::string& y) {
  for (std::size_t i = 0; i < s.study->runs.size(); ++i)
    if (s.study->runs[i].id == id) return s.runs[i].Metric(y, nullptr);
  return std::nullopt;
}

// A value a log axis cannot show (a sup that is exactly 0, for instance) is left out, and the
// caption says how many were.
void SweepPlotSection(ReportContext& ctx, const StudyResults& s, const SweepPlotSpec& sp) {
  SectionHeading(ctx, sp.section);
  if (!sp.description.empty()) ctx.doc.Paragraph(sp.description);
  Plot p;
  p.file = sp.id;
  p.title = sp.title;
  p.xlabel = sp.xlabel.empty() ? sp.x : sp.xlabel;
  p.ylabel = sp.ylabel.empty() ? sp.y : sp.ylabel;
  p.logx = sp.logx;
  p.logy = sp.logy;
  int left_out = 0;
  double lo = 0, hi = 0;
  for (std::size_t i = 0; i < sp.series.size(); ++i) {
    PlotSeries ps;
    ps.title = sp.labels.empty() ? s.study->FindRun(sp.series[i].front())->label : sp.labels[i];
    ps.style = "linespoints";
    for (const std::string& id : sp.series[i]) {
      const double x = SweepParameter(*s.study->FindRun(id), sp.x);
      const std::optional<double> y = SweepMetric(s, id, sp.y);
      if (!y || !std::isfinite(*y) || (sp.logy && !(*y > 0)) || (sp.logx && !(x > 0))) {
        ++left_out;
        continue;
      }
      lo = (lo == 0 && hi == 0) ? x : std::min(lo, x);
      hi = std::max(hi, x);
      ps.x.push_back(x);
      ps.y.push_back(*y);
    }
    if (!ps.x.empty()) p.series.push_back(std::move(ps));  // gnuplot refuses an empty series
  }
  if (!sp.reference.empty()) {
    const std::optional<double> y = SweepMetric(s, sp.reference, sp.y);
    if (y && std::isfinite(*y) && (!sp.logy || *y > 0) && hi > 0) {
      PlotSeries ref;
      ref.title = s.study->FindRun(sp.reference)->label;
      ref.x = {lo, hi};
      ref.y = {*y, *y};
      ref.style = "lines dashtype 2 linecolor rgb 'black'";
      p.series.push_back(std::move(ref));
    }
  }
  std::string caption = sp.caption;
  if (left_out > 0) {
    if (!caption.empty()) caption += ' ';
    caption +=
        std::to_string(left_out) + " point(s) not shown: no value, or not positive on a log axis.";
  }
  AddPlot(ctx, p, caption);
}

}  // namespace

void CheckSpectrumClaims(const Verification& v) {
  for (const Study& s : v.studies())
    for (const SpectrumSpec& sp : s.spectra)
      for (const auto& [trace, bands] : sp.claims)
        for (const auto& [band, id] : bands)
          if (FindClaim(v, id) == nullptr)
            throw DataFileError(s.path + ": spectrum '" + sp.id + "': claims." + trace + "." +
                                band + ": no claim '" + id + "' in claims.toml");
}

void FigureSections(ReportContext& ctx) {
  for (const StudyResults* s : ctx.studies)
    for (const FigureSpec& f : s->study->figures) FigureSection(ctx, *s, f);
}

void SweepPlotSections(ReportContext& ctx) {
  for (const StudyResults* s : ctx.studies)
    for (const SweepPlotSpec& sp : s->study->sweep_plots) SweepPlotSection(ctx, *s, sp);
}

void SpectrumSections(ReportContext& ctx) {
  for (const StudyResults* s : ctx.studies)
    for (std::size_t i = 0; i < s->spectra.size(); ++i)
      SpectrumSection(ctx, *s, s->study->spectra[i], s->spectra[i]);
}

}  // namespace obsverify::reports
