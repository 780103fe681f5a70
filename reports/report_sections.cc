#include "reports/report_sections.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "reports/claims_json.h"
#include "reports/convergence_json.h"
#include "reports/dashboard.h"
#include "reports/matrix_section.h"
#include "reports/model_sections.h"
#include "reports/section_cells.h"
#include "reports/study_json.h"
#include "reports/svg_strip.h"
#include "studies/spec/toml_reader.h"

namespace obsverify::reports {
namespace {

namespace fs = std::filesystem;

std::string Dev(const Judgement& j, const PublishedValue& p) {
  if (!j.measured || p.kind != PublishedValue::Kind::kValue || p.value == 0) return "";
  return fmt::format("{:+.2f}%", 100.0 * (*j.measured - p.value) / std::abs(p.value));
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

std::string FileName(const Study& st) { return fs::path(st.path).filename().string(); }

// --- the study tables -------------------------------------------------------------------

std::string EnsembleText(const EnsembleSummary& e, const std::string& metric) {
  const EnsembleModes modes = ModesOf(e);
  const FigureAnalysis* a = FindMetric(modes, metric);
  return a == nullptr ? "" : "round-off: " + a->Describe();
}

// Appends `cells` with the "claim" cell of `reference` inserted at `column`, linked to the
// first claim's row.
void AddRow(ReportTable* t, std::vector<std::string> cells, int column,
            const ClaimsByReference& claims, const std::string& reference) {
  ClaimCell claim = ClaimCellOf(claims, reference);
  cells.insert(cells.begin() + column, std::move(claim.text));
  ReportRowMeta meta;
  if (!claim.href.empty()) meta.links.push_back({column, std::move(claim.href)});
  t->rows.push_back(std::move(cells));
  t->meta.push_back(std::move(meta));
}

void AddRunRows(const std::string& study, const StudyRun& run, const RunOutcome& o,
                const ClaimsByReference& claims, ReportTable* t) {
  const std::string ref = study + "/" + run.id + ".";
  if (!o.result.ok()) {
    AddRow(t,
           {run.label, "", "", "", "", std::string(StatusName(o.result.status)), o.result.message},
           2, {}, "");
    return;
  }
  if (run.published.empty()) {
    for (const char* m : {"ise", "itae", "isc"})
      AddRow(t, {run.label, m, "", Num(o.Metric(m, nullptr)), "", "", ""}, 2, claims, ref + m);
    return;
  }
  for (const auto& [metric, pub] : InPaperOrder(run.published)) {
    const auto m = o.Metric(metric, nullptr);
    const Judgement j = JudgeCell(*pub, m);
    std::string note;
    const std::string base = metric.substr(0, metric.find('.'));
    if (o.ensemble && (base == "ise" || base == "itae" || base == "isc"))
      note = EnsembleText(*o.ensemble, base);
    AddRow(t,
           {run.label, metric, pub->text, Num(m), Dev(j, *pub), VerdictCell(j),
            note.empty() ? run.note : note},
           2, claims, ref + metric);
  }
}

// The "claim" column names the claims measured by exactly a row's run.metric (IndexClaims).
ReportTable RunsTable(const StudyResults& s, const ClaimsByReference& claims) {
  ReportTable t;
  t.caption = "Runs (" + FileName(*s.study) + ")";
  t.header = {"run", "metric", "claim", "paper", "ours", "deviation", "verdict", "note"};
  t.verdict_column = 6;
  t.csv = s.study->id + "_runs.csv";
  for (std::size_t i = 0; i < s.runs.size(); ++i)
    AddRunRows(s.study->id, s.study->runs[i], s.runs[i], claims, &t);
  return t;
}

ReportTable RigRunsTable(const StudyResults& s, const ClaimsByReference& claims) {
  ReportTable t;
  t.caption = "Synthesised rig runs (" + FileName(*s.study) + "): NOT the authors' hardware";
  t.header = {"run",   "metric", "claim", "paper (hardware)", "synthesised mean", "std over seeds",
              "seeds", "verdict"};
  t.verdict_column = 7;
  t.csv = s.study->id + "_rig_runs.csv";
  for (std::size_t i = 0; i < s.rig_runs.size(); ++i) {
    const RigRunSpec& g = s.study->rig_runs[i];
    const RigRunOutcome& o = s.rig_runs[i];
    for (const auto& [metric, pub] : InPaperOrder(g.published)) {
      AddRow(&t,
             {g.label, metric, pub->text, Num(o.Metric(metric, nullptr)),
              Num(o.Metric(metric + ".stddev", nullptr)), std::to_string(g.seeds.size()),
              "not-checkable (synthesised, not the rig's logs)"},
             2, claims, s.study->id + "/" + g.id + "." + metric);
    }
  }
  return t;
}

ReportTable DerivedTable(const StudyResults& s, const ClaimsByReference& claims) {
  ReportTable t;
  t.caption = "Derived quantities";
  t.header = {"quantity", "claim", "how measured", "paper", "ours", "deviation", "verdict", "note"};
  t.verdict_column = 6;
  t.csv = s.study->id + "_derived.csv";
  for (std::size_t i = 0; i < s.derived.size(); ++i) {
    const DerivedRow& d = s.study->derived[i];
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
    AddRow(&t,
           {d.label, measure, pub, Num(o.value), dev, verdict, o.error.empty() ? d.note : o.error},
           1, claims, s.study->id + "/" + d.id);
  }
  return t;
}

void StudySection(ReportContext& ctx, const StudyResults& s, const ClaimsByReference& claims) {
  const Study& st = *s.study;
  const std::string anchor =
      ctx.doc.Heading(2, (st.where.empty() ? st.id : st.where) + ": " + st.title, st.id);
  ctx.study_anchors.push_back({st.id, st.where, anchor});
  if (!st.description.empty()) ctx.doc.Paragraph(st.description);
  if (!s.runs.empty()) ctx.doc.Table(RunsTable(s, claims));
  if (!s.rig_runs.empty()) ctx.doc.Table(RigRunsTable(s, claims));
  ModelStudyEntries(ctx, s);  // entries on other models, before the rows derived from them
  MatrixEntries(ctx, s);
  if (!s.derived.empty()) ctx.doc.Table(DerivedTable(s, claims));
  ctx.json_files.push_back({st.id + ".json", StudyResultsJson(s).dump(2)});
}

std::string ModeList(const FigureAnalysis& a) {
  std::string out;
  for (const Mode& m : a.modes)
    out += (out.empty() ? "" : "; ") +
           fmt::format("{}..{} ({:.0f}%)", Num(m.lo), Num(m.hi), 100 * m.fraction);
  return out;
}

// Metric k over run i's ensemble, for its strip (reports/svg_strip.h).
Strip EnsembleStrip(const StudyRun& run, const RunOutcome& o, const FigureAnalysis& a, int k) {
  Strip st;
  for (const SimulationResult& m : o.member_results)
    if (m.ok()) st.members.push_back(MetricValue(m.metrics, k));
  if (o.result.ok()) st.exact = a.exact;
  if (const auto it = run.published.find(kMetricNames[k]); it != run.published.end()) {
    st.paper_text = it->second.text;
    if (it->second.kind == PublishedValue::Kind::kValue) st.paper = it->second.value;
  }
  return st;
}

std::string MemberRange(const Strip& st) {
  if (st.members.empty()) return "";
  const auto [lo, hi] = std::minmax_element(st.members.begin(), st.members.end());
  return Num(*lo) == Num(*hi) ? Num(*lo) : Num(*lo) + ".." + Num(*hi);
}

// One row per figure of every ensemble: with its modes in `full` (tables/roundoff.csv), with
// its strip instead in `page` (the page's table).
void AddEnsembleRows(const StudyResults& s, ReportTable* full, ReportTable* page) {
  for (std::size_t i = 0; i < s.runs.size(); ++i) {
    const RunOutcome& o = s.runs[i];
    if (!o.ensemble) continue;
    const StudyRun& run = s.study->runs[i];
    const EnsembleModes modes = ModesOf(*o.ensemble);
    for (int k = 0; k < kMetricCount; ++k) {
      const FigureAnalysis& a = MetricField(modes, k);
      const auto it = run.published.find(kMetricNames[k]);
      const std::string id = s.study->id + "/" + run.id;
      const std::string exact = o.on_invariant ? Num(a.exact) + " (on eo = 0)" : Num(a.exact);
      const std::string cls(RoundoffClassName(a.cls));
      const std::string generic = a.Generic() ? Num(*a.Generic()) : "";
      const std::string paper = it == run.published.end() ? "" : it->second.text;
      full->rows.push_back({id, kMetricNames[k], exact, cls, ModeList(a), generic, paper});
      const Strip strip = EnsembleStrip(run, o, a, k);
      page->rows.push_back({id, kMetricNames[k], exact, cls, generic, paper, MemberRange(strip)});
      ReportRowMeta meta;
      meta.svgs.push_back({6, StripSvg(strip)});
      page->meta.push_back(std::move(meta));
    }
  }
}

// The size of the largest round-off ensemble (docs/study_format.md, "Round-off ensembles").
int LargestEnsemble(const ReportContext& ctx) {
  std::size_t n = 0;
  for (const StudyResults* s : ctx.studies)
    for (const RunOutcome& run : s->runs) n = std::max(n, run.members.size());
  return static_cast<int>(n);
}

// The tolerance rule and where the verdicts come from: the part of the intro every project
// shares.
constexpr std::string_view kToleranceRule =
    "a verdict by the tolerance rule of one unit in the last printed digit (a looser tolerance "
    "only where a claim names why).";
constexpr std::string_view kMeasured = "Verdicts are measured on every run; nothing is hard-coded.";

// The paragraphs about the paper's own observers, after the summary.
void PaperNotes(ReportContext& ctx) {
  ctx.doc.Paragraph(
      "Why the I&I figures differ: the paper's I&I observer is built from Proposition 1 of "
      "Cervantes-Perez et al., which is not published. Ours realises the paper's error equation "
      "(iierr) exactly (docs/model.md §1.6) with thh(0) = (0, 0); it is not necessarily the "
      "authors' observer, so its figures are measured and shown but not expected to match.");
  ctx.doc.Paragraph(fmt::format(
      "Why the exact start is not the whole story: with an exact prior and start both STA "
      "variants keep eo = 0 bit for bit (sign(0) = 0) and collapse onto the nominal loop, a "
      "non-generic invariant. Every STA figure under Euler is therefore also computed over a "
      "round-off ensemble of {} members (kicks of eo(0), x2(0), xh2(0) from one ulp to 1e-12, "
      "and the arithmetic realisations plain, fused, order-b, order-c) and classified as "
      "robust, singular, multimodal or chaotic; see the section on invariants and "
      "realisations.",
      LargestEnsemble(ctx)));
}

// The singular point against the generic plateau: a figure of the run with one initial value
// kicked by each size of its kick_sweep, the exact run and the paper as lines.
void KickSweepPlot(ReportContext& ctx, const StudyResults& s, std::size_t i, int metric) {
  const StudyRun& run = s.study->runs[i];
  const RunOutcome& o = s.runs[i];
  const char* name = kMetricNames[metric];
  Plot p;
  p.file = "kick_sweep_" + s.study->id + "_" + run.id + "_" + name;
  p.title = run.label + ": " + name + " against the kick of " +
            std::string(KickTargetName(run.kick_sweep_target)) + "(0)";
  p.xlabel = "kick size";
  p.ylabel = name;
  p.logx = true;
  PlotSeries kicked{"kicked runs", {}, {}, "linespoints pt 7 ps 0.6"};
  for (std::size_t k = 0; k < o.kick_sweep.size(); ++k) {
    if (!o.kick_sweep[k].ok()) continue;
    kicked.x.push_back(run.kick_sweep[k]);
    kicked.y.push_back(MetricValue(o.kick_sweep[k].metrics, metric));
  }
  if (kicked.x.empty()) return;
  const double lo = kicked.x.front(), hi = kicked.x.back();
  p.series.push_back(kicked);
  if (o.result.ok())
    p.series.push_back(
        {fmt::format("exact run (no kick{})", o.on_invariant ? ", on eo = 0" : ""),
         {lo, hi},
         {MetricValue(o.result.metrics, metric), MetricValue(o.result.metrics, metric)},
         "lines dt 2"});
  if (const auto it = run.published.find(name); it != run.published.end())
    p.series.push_back(
        {"paper " + it->second.text, {lo, hi}, {it->second.value, it->second.value}, "lines dt 3"});
  p.extra = "set key center right\nset offsets 0, 0, graph 0.08, graph 0.08";
  AddPlot(ctx, p,
          "The run with " + std::string(KickTargetName(run.kick_sweep_target)) +
              "(0) kicked by each size: no kick is the singular exact run; any kick leaves the "
              "invariant and lands on the generic plateau.");
}

// The members of a run's ensemble, one point per member at its value (x), one row per
// arithmetic realisation (y), with the paper's value as a vertical line.
void StripPlot(ReportContext& ctx, const StudyResults& s, std::size_t i, int metric) {
  const StudyRun& run = s.study->runs[i];
  const RunOutcome& o = s.runs[i];
  const char* name = kMetricNames[metric];
  Plot p;
  p.file = "ensemble_" + s.study->id + "_" + run.id + "_" + name;
  p.title = run.label + ": " + name + " over the round-off ensemble";
  p.xlabel = name;
  p.ylabel = "realisation (0 plain, 1 fused, 2 order-b, 3 order-c)";
  p.height = 300;
  for (int a = 0; a < 4; ++a) {
    PlotSeries ps{std::string(ArithmeticName(static_cast<Arithmetic>(a))), {}, {}, "points pt 7"};
    for (std::size_t m = 0; m < o.members.size(); ++m) {
      if (static_cast<int>(o.members[m].arithmetic) != a || !o.member_results[m].ok()) continue;
      ps.x.push_back(MetricValue(o.member_results[m].metrics, metric));
      ps.y.push_back(a + 0.3 * (static_cast<double>(m % 16) / 16.0 - 0.5));
    }
    if (!ps.x.empty()) p.series.push_back(ps);
  }
  if (p.series.empty()) return;
  std::string extra = "set yrange [-0.5:3.5]\nset key outside right";
  if (const auto it = run.published.find(name); it != run.published.end())
    extra += fmt::format(
        "\nset arrow from {0},-0.5 to {0},3.5 nohead dt 3\nset label {1} "
        "at {0},3.3 left offset 0.5,0",
        it->second.value, GnuplotString("paper " + it->second.text));
  if (o.result.ok())
    p.series.push_back({o.on_invariant ? "exact run (on eo = 0)" : "exact run",
                        {MetricValue(o.result.metrics, metric)},
                        {-0.3},
                        "points pt 4 ps 1.5"});
  p.extra = extra + "\nset offsets graph 0.05, graph 0.05, 0, 0";
  AddPlot(ctx, p,
          "Each point is one member of the round-off ensemble (kicks of eo(0), x2(0), xh2(0) from "
          "one ulp to 1e-12, in four arithmetic realisations); the square is the exact run, the "
          "dotted line the paper.");
}

void RoundoffFigures(ReportContext& ctx) {
  for (const StudyResults* s : ctx.studies) {
    for (std::size_t i = 0; i < s->runs.size(); ++i) {
      const StudyRun& run = s->study->runs[i];
      for (int m = 0; m < kMetricCount; ++m) {
        if (!s->runs[i].kick_sweep.empty() && run.published.count(kMetricNames[m]))
          KickSweepPlot(ctx, *s, i, m);
        if (run.roundoff_plot && s->runs[i].ensemble && run.published.count(kMetricNames[m]))
          StripPlot(ctx, *s, i, m);
      }
    }
  }
}

// The claims a [[spectrum]] names -> the link to the spectrum's section, where their figures
// are shown beside the bands.
std::map<std::string, std::string> SpectrumClaimLinks(const ReportContext& ctx) {
  std::map<std::string, std::string> out;
  for (const Study& s : ctx.verification->studies())
    for (const SpectrumSpec& sp : s.spectra) {
      const auto& blocks = ctx.doc.blocks();
      const auto h = std::find_if(blocks.begin(), blocks.end(), [&](const ReportBlock& b) {
        return b.kind == ReportBlock::Kind::kHeading && !sp.section.empty() && b.text == sp.section;
      });
      if (h == blocks.end()) continue;
      for (const auto& [trace, bands] : sp.claims)
        for (const auto& [band, id] : bands) out.emplace(id, "#" + h->id);
    }
  return out;
}

// Each claim's link back to the section that shows or computes it (ClaimBackLink), a claim of
// a spectrum to the spectrum's; else the link of the claim its expression reads first.
std::map<std::string, std::string> BackLinks(const ReportContext& ctx, bool paper) {
  std::map<std::string, std::string> out = SpectrumClaimLinks(ctx);
  for (const Claim& c : ctx.verification->claims())
    if (std::string link = ClaimBackLink(c, ctx.study_anchors, paper); !link.empty())
      out.emplace(c.id, std::move(link));
  for (const Claim& c : ctx.verification->claims())
    if (const auto it = out.find(FirstClaimOf(c.measure)); !out.contains(c.id) && it != out.end())
      out.emplace(c.id, it->second);
  return out;
}

// A claim row's anchor, its filter values and the link from its `where` back to its section.
ReportRowMeta ClaimRowMeta(const ClaimResult& r, const std::map<std::string, std::string>& back,
                           bool paper) {
  const Claim& c = *r.claim;
  ReportRowMeta meta;
  meta.id = "claim-" + c.id;
  meta.data = {{"verdict", std::string(VerdictName(r.judgement.verdict))},
               {"section", ClaimSection(c.where, paper)},
               {"expected", r.unexpected() ? "unexpected" : "expected"}};
  if (const auto it = back.find(c.id); it != back.end()) meta.links.push_back({1, it->second});
  return meta;
}

}  // namespace

std::vector<const StudyResults*> ReportOrder(const StudySet& set) {
  std::vector<const StudyResults*> out;
  for (const StudyResults& s : set.results()) out.push_back(&s);
  std::stable_sort(out.begin(), out.end(), [](const StudyResults* a, const StudyResults* b) {
    const auto key = [](const StudyResults* s) {
      return s->study->order ? std::pair{0, *s->study->order} : std::pair{1, 0};
    };
    return key(a) < key(b);
  });
  return out;
}

void AddPlot(ReportContext& ctx, const Plot& plot, const std::string& caption) {
  const std::string err = RenderPlot(plot, ctx.plots_dir.string());
  if (err.empty()) {
    ctx.doc.Figure("plots/" + plot.file + ".svg", caption);
  } else {
    ++ctx.plots_failed;
    ctx.doc.Paragraph("Plot " + plot.file + " not rendered: " + err);
  }
}

bool IsPaperReport(const Verification& v) { return v.header().title.empty(); }

std::string ReportTitle(const Verification& v) {
  return IsPaperReport(v) ? "obsverify: the paper's tables recomputed"
                          : "obsverify: " + v.header().title;
}

void IntroSection(ReportContext& ctx) {
  const VerificationSummary sum = ctx.verification->Summary();
  const bool paper = IsPaperReport(*ctx.verification);
  if (paper) {
    ctx.doc.Paragraph(fmt::format(
        "Re-computation of every table of \"A Fair Comparison of Sliding-Mode and "
        "Immersion-and-Invariance Observers\" with obsverify: the published value beside ours, "
        "the deviation, and {} Explicit Euler throughout unless a section says otherwise. {}",
        kToleranceRule, kMeasured));
  } else {
    const std::string& description = ctx.verification->header().description;
    if (!description.empty()) ctx.doc.Paragraph(description);
    ctx.doc.Paragraph(
        fmt::format("Every claim's published value beside ours, the deviation, and {} {}",
                    kToleranceRule, kMeasured));
  }
  ctx.doc.Heading(2, "Summary", "summary");
  ctx.doc.Dashboard(MakeDashboard(*ctx.verification));
  // The counts in words: what report.md and a screen reader give.
  ctx.doc.Paragraph(fmt::format(
      "{} claims: {} reproduced, {} reproduced-generic (the exact run sits on an invariant; the "
      "value that survives round-off matches), {} realisation (one mode of a round-off "
      "ensemble, or inside a chaotic spread), {} differ, {} not checkable here. {} claims do "
      "not give the verdict we expected (marked in the claims table).",
      sum.total, sum.reproduced, sum.reproduced_generic, sum.realisation, sum.differs,
      sum.not_checkable, sum.unexpected));
  if (paper) PaperNotes(ctx);
}

void StudySections(ReportContext& ctx) {
  const ClaimsByReference claims = IndexClaims(ctx.verification->claims());  // once, for all
  for (const StudyResults* s : ctx.studies)
    if (!s->runs.empty() || !s->derived.empty() || !s->rig_runs.empty() ||
        HasModelEntries(*s->study))
      StudySection(ctx, *s, claims);
}

void RoundoffSection(ReportContext& ctx) {
  ReportTable full, t;
  t.caption =
      "Invariants and realisations: every STA run's figures over its round-off ensemble "
      "(docs/model.md §4)";
  full.header = {"run", "metric", "exact run", "class", "modes (fraction)", "generic", "paper"};
  t.header = {"run", "metric", "exact run", "class", "generic", "paper", "strip"};
  t.csv = "roundoff.csv";
  t.legend = kStripLegend;
  for (const StudyResults* s : ctx.studies) AddEnsembleRows(*s, &full, &t);
  if (t.rows.empty()) return;
  ctx.doc.Heading(2, "Invariants and realisations");
  ctx.doc.Paragraph(fmt::format(
      "robust: {} singular: {} multimodal: {} chaotic: {}. Modes are split where two sorted "
      "member values are further apart than {:g} of the median; a mode is tight within {:g}. "
      "Reproduce one with `obsverify roundoff --scheme sta-sign --kp 1600 --kv 1100 --L 20 "
      "--dt 1e-3 --match ise=0.02988,isc=3651`.",
      RoundoffClassMeaning(RoundoffClass::kRobust), RoundoffClassMeaning(RoundoffClass::kSingular),
      RoundoffClassMeaning(RoundoffClass::kMultimodal),
      RoundoffClassMeaning(RoundoffClass::kChaotic), kModeGap, kTightSpread));
  ctx.doc.Table(std::move(t));
  // The CSV keeps every figure's modes (written after the tables' CSVs, so it replaces the
  // page table's).
  ctx.json_files.push_back({"roundoff.csv", Csv(full)});
  RoundoffFigures(ctx);
}

void HardwareSection(ReportContext& ctx) {
  if (!IsPaperReport(*ctx.verification)) return;  // the paper's rig, not a project's
  ctx.doc.Heading(2, "Hardware (Section 9): what can and cannot be checked");
  ctx.doc.Paragraph(
      "The measured hardware figures (Tables 7 and 8, the spectrum figure) need the authors' rig "
      "logs, which are not published: they are claims marked not-checkable. The arithmetic "
      "around them (encoder quantum, gains, damping ratios, poles, time constants) is checked "
      "in the hardware arithmetic table, and the 'Tables 7 and 8' section shows the same "
      "protocol on synthesised rig runs, labelled as such, for orientation only.");
}

void ClaimsSection(ReportContext& ctx) {
  ReportTable t;
  // The paper's claims are always data/claims.toml; a project's file is named by its own name.
  t.caption = IsPaperReport(*ctx.verification)
                  ? "Every claim with its verdict (data/claims.toml)"
                  : "Every claim with its verdict (" +
                        fs::path(ctx.verification->claims_path()).filename().string() + ")";
  t.header = {"id",        "where",   "quantity", "paper", "ours",
              "deviation", "verdict", "expected", "note"};
  t.verdict_column = 6;
  t.csv = "claims.csv";
  t.filterable = true;
  const bool paper = IsPaperReport(*ctx.verification);
  const std::map<std::string, std::string> back = BackLinks(ctx, paper);
  for (const ClaimResult& r : ctx.verification->results()) {
    const Claim& c = *r.claim;
    t.rows.push_back(
        {c.id, c.where, c.quantity, c.published.text, Num(r.judgement.measured),
         Dev(r.judgement, c.published), VerdictCell(r.judgement),
         std::string(ExpectationName(c.expect)) + (r.unexpected() ? " (does not)" : ""), r.note});
    t.meta.push_back(ClaimRowMeta(r, back, paper));
  }
  ctx.doc.Heading(2, "All claims", "claims");
  ctx.doc.Table(std::move(t));
  ctx.json_files.push_back({"claims.json", ClaimsJson(*ctx.verification).dump(2)});
}

}  // namespace obsverify::reports
