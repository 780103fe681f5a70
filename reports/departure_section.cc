// The report section "When round-off strikes" (docs/model.md §4): the figures of runs that sit
// on eo = 0 against the departure time t_d, the chattering power, and the joint explanations of
// the explain groups. Everything shown comes from StudyResults::departures and the
// Verification's groups; nothing here simulates.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>
#include <vector>

#include "reports/report_sections.h"
#include "solvers/metric_names.h"
#include "verify/departure_groups.h"

namespace obsverify::reports {
namespace {

std::string Num(double x) {
  if (!std::isfinite(x)) return "-";
  return fmt::format("{:.5g}", x);
}

// A sweep with its study, so the sections below can name and sort it.
struct SweepRef {
  const StudyResults* s;
  std::size_t i;
  const DepartureSweepSpec& spec() const { return s->study->departure_sweeps[i]; }
  const DepartureOutcome& outcome() const { return s->departures[i]; }
  const StudyRun* run() const { return s->study->FindRun(spec().run); }
};

std::vector<SweepRef> Sweeps(const ReportContext& ctx) {
  std::vector<SweepRef> out;
  for (const StudyResults* s : ctx.studies)
    for (std::size_t i = 0; i < s->departures.size() && i < s->study->departure_sweeps.size(); ++i)
      if (s->study->FindRun(s->study->departure_sweeps[i].run) != nullptr) out.push_back({s, i});
  return out;
}

bool SameStep(double a, double b) { return a == b || (std::isnan(a) && std::isnan(b)); }

// The runs share the configuration that sets the nominal loop and its round-off: scheme,
// gains, L and step.
bool SameRun(const StudyRun& a, const StudyRun& b) {
  return a.config.scheme == b.config.scheme && a.config.gains.kp == b.config.gains.kp &&
         a.config.gains.kv == b.config.gains.kv && a.config.L == b.config.L &&
         SameStep(a.options.dt, b.options.dt);
}

// The study run an id "study/run" of an explanation names, or nullptr.
const StudyRun* FindStudyRun(const ReportContext& ctx, const std::string& id) {
  const auto slash = id.find('/');
  if (slash == std::string::npos) return nullptr;
  for (const StudyResults* s : ctx.studies)
    if (s->study->id == id.substr(0, slash)) return s->study->FindRun(id.substr(slash + 1));
  return nullptr;
}

// The explained groups whose runs include one configured like `run`.
std::vector<const ExplainGroup*> GroupsOf(const ReportContext& ctx, const StudyRun& run) {
  std::vector<const ExplainGroup*> out;
  for (const ExplainGroup& g : ctx.verification->groups()) {
    if (!g.error.empty() || !g.explanation.Explained()) continue;
    for (const std::string& id : g.explanation.run_ids) {
      const StudyRun* r = FindStudyRun(ctx, id);
      if (r != nullptr && SameRun(*r, run)) {
        out.push_back(&g);
        break;
      }
    }
  }
  return out;
}

// Shades every window of the groups (a border, so a one-point window still shows) and says
// which they are in the caption.
std::string ShadeWindows(const std::vector<const ExplainGroup*>& groups, std::string* caption) {
  std::string extra;
  int object = 1;
  for (const ExplainGroup* g : groups) {
    for (const ShapeExplanation& se : g->explanation.shapes) {
      for (const Window& w : se.windows) {
        extra += fmt::format(
            "\nset object {} rect from {:.17g}, graph 0 to {:.17g}, graph 1 behind "
            "fc rgb '#c8dcf0' fs solid 0.5 border lc rgb '#5080b0'",
            object++, w.lo, w.hi);
        *caption += fmt::format(" Shaded: group {} ({}), t_d in [{}, {}] s.", g->id,
                                se.shape.Label(), Num(w.lo), Num(w.hi));
      }
    }
  }
  return extra;
}

void DeparturePlot(ReportContext& ctx, const SweepRef& r, int metric) {
  const StudyRun& run = *r.run();
  const char* name = kMetricNames[metric];
  const auto pub = run.published.find(name);
  Plot p;
  p.file = "departure_" + r.s->study->id + "_" + r.spec().id + "_" + name;
  p.title = run.label + ": " + name + " against the departure time";
  p.xlabel = "departure time t_d (s)";
  p.ylabel = name;
  double lo = INFINITY, hi = -INFINITY;
  for (const DepartureSweepResult& sw : r.outcome().sweeps) {
    PlotSeries ps{sw.shape.Label(), {}, {}, "linespoints pt 7 ps 0.5"};
    for (std::size_t k = 0; k < sw.t.size() && k < sw.runs.size(); ++k) {
      if (!sw.runs[k].ok()) continue;
      ps.x.push_back(sw.t[k]);
      ps.y.push_back(MetricValue(sw.runs[k].metrics, metric));
      lo = std::min(lo, sw.t[k]);
      hi = std::max(hi, sw.t[k]);
    }
    if (!ps.x.empty()) p.series.push_back(std::move(ps));
  }
  if (p.series.empty()) return;
  p.series.push_back({"paper " + pub->second.text,
                      {lo, hi},
                      {pub->second.value, pub->second.value},
                      "lines dt 3"});
  std::string caption = run.label + ", " + name +
                        ": each point is the run kicked once at t_d (one series per kick "
                        "shape); the dotted line is the paper.";
  p.extra = "set key outside right\nset offsets 0, 0, graph 0.08, graph 0.08" +
            ShadeWindows(GroupsOf(ctx, run), &caption);
  AddPlot(ctx, p, caption);
}

// Rows by scheme, then by falling step, so the h-dependence of each method reads down a block.
ReportTable ChatteringTable(std::vector<SweepRef> sweeps) {
  std::stable_sort(sweeps.begin(), sweeps.end(), [](const SweepRef& a, const SweepRef& b) {
    const StudyRun &ra = *a.run(), &rb = *b.run();
    if (ra.config.scheme != rb.config.scheme) return ra.config.scheme < rb.config.scheme;
    return ra.options.dt > rb.options.dt;
  });
  ReportTable t;
  t.caption =
      "Chattering power: the ISC accumulated per second off the invariant (the slope of ISC "
      "against t_d after the transient), by scheme and step";
  t.header = {"sweep",         "scheme",   "L",      "h (s)",       "kick shape",
              "power (ISC/s)", "residual", "points", "fit from (s)"};
  t.csv = "chattering_power.csv";
  for (const SweepRef& r : sweeps) {
    const StudyRun& run = *r.run();
    const DepartureOutcome& o = r.outcome();
    for (std::size_t k = 0; k < o.sweeps.size() && k < o.fits.size(); ++k)
      t.rows.push_back(
          {r.s->study->id + "/" + r.spec().id, std::string(SchemeName(run.config.scheme)),
           Num(run.config.L), Num(run.options.dt), o.sweeps[k].shape.Label(), Num(o.fits[k].power),
           Num(o.fits[k].residual), std::to_string(o.fits[k].points), Num(r.spec().fit_from)});
  }
  return t;
}

std::string Join(const std::vector<std::string>& v) {
  std::string out;
  for (const std::string& s : v) out += (out.empty() ? "" : ", ") + s;
  return out;
}

std::string FiguresCell(const ShapeExplanation* best) {
  if (best == nullptr || best->best.empty()) return "-";
  std::string out = fmt::format("{} at t_d = {} s:", best->shape.Label(), Num(best->best_t));
  for (const FigureMatch& m : best->best)
    out += fmt::format(" {} published {:.10g}, ours {}, {} of {} printed digits;", m.id,
                       m.published, Num(m.value), m.agreeing, m.printed);
  out.pop_back();
  return out;
}

ReportTable ExplanationsTable(const std::vector<ExplainGroup>& groups) {
  ReportTable t;
  t.caption =
      "Joint explanations: claims of runs that share the nominal prefix, explained by one "
      "departure";
  t.header = {
      "group", "claims", "runs", "verdict", "members", "resolution (s)", "best member: figures"};
  t.csv = "joint_explanations.csv";
  for (const ExplainGroup& g : groups) {
    const Explanation& e = g.explanation;
    if (!g.error.empty()) {
      t.rows.push_back({g.id, Join(g.claims), "-", "not searched: " + g.error, "0", "-", "-"});
      continue;
    }
    t.rows.push_back({g.id, Join(g.claims), Join(e.run_ids), e.Describe(),
                      std::to_string(e.members), Num(e.resolution), FiguresCell(e.Best())});
  }
  return t;
}

std::string CountsParagraph(const std::vector<ExplainGroup>& groups) {
  const auto count = [&](auto pred) { return std::count_if(groups.begin(), groups.end(), pred); };
  const long failed = count([](const ExplainGroup& g) { return !g.error.empty(); });
  const long explained =
      count([](const ExplainGroup& g) { return g.error.empty() && g.explanation.Explained(); });
  const long members =
      std::accumulate(groups.begin(), groups.end(), 0L,
                      [](long n, const ExplainGroup& g) { return n + g.explanation.members; });
  return fmt::format(
      "{} explain group(s): {} explained by one departure, {} not explained by any single "
      "departure, {} not searched; {} member runs computed.",
      groups.size(), explained, static_cast<long>(groups.size()) - explained - failed, failed,
      members);
}

}  // namespace

void DepartureSection(ReportContext& ctx) {
  const std::vector<SweepRef> sweeps = Sweeps(ctx);
  const std::vector<ExplainGroup>& groups = ctx.verification->groups();
  if (sweeps.empty() && groups.empty()) return;
  ctx.doc.Heading(2, "When round-off strikes");
  ctx.doc.Paragraph(
      "A run that starts on the exact invariant eo = 0 follows the nominal loop until "
      "round-off moves it off, at a departure time t_d; its figures depend on t_d "
      "(docs/model.md §4). Each sweep kicks the run once at each t_d, with each kick shape; the "
      "shaded windows are where one departure reproduces every figure of an explain group to "
      "its printed digits.");
  for (const SweepRef& r : sweeps)
    for (int m = 0; m < kMetricCount; ++m)
      if (r.run()->published.count(kMetricNames[m])) DeparturePlot(ctx, r, m);
  if (!sweeps.empty()) ctx.doc.Table(ChatteringTable(sweeps));
  if (!groups.empty()) {
    ctx.doc.Paragraph(CountsParagraph(groups));
    ctx.doc.Table(ExplanationsTable(groups));
  }
}

}  // namespace obsverify::reports
