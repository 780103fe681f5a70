#include "studies/map.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <limits>

#include "models/field_message.h"
#include "models/loop_parameters.h"
#include "solvers/loop/simulate.h"
#include "solvers/metric_names.h"
#include "solvers/option_parameters.h"
#include "studies/distributed_for.h"
#include "studies/result_codec.h"

namespace obsverify {
namespace {

constexpr std::array<std::string_view, 7> kMetrics = {"ise",    "itae", "isc",  "eo_sup",
                                                      "e2_sup", "u_tv", "steps"};

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string PointName(const MapOptions& o, std::size_t ix, std::size_t iy) {
  return "point " + o.x.key + " = " + ShortestNumber(o.x.values[ix]) + ", " + o.y.key + " = " +
         ShortestNumber(o.y.values[iy]);
}

// The index of the denominator's point for the map point (ix, iy).
std::size_t DenominatorCell(const MapOptions& o, std::size_t ix, std::size_t iy) {
  const std::size_t nx = o.over_fixes_x ? 1 : o.x.values.size();
  return (o.over_fixes_y ? 0 : iy) * nx + (o.over_fixes_x ? 0 : ix);
}

bool Failed(const SimulationResult& r, std::string* why) {
  if (r.ok()) return false;
  *why = "the run did not complete: " + std::string(StatusName(r.status)) +
         (r.message.empty() ? "" : " (" + r.message + ")");
  return true;
}

// The figure of one (num, den) pair of runs: the metric, or the ratio when den is given.
std::optional<double> Figure(const MapOptions& o, const SimulationResult& num,
                             const SimulationResult* den, std::string* why) {
  if (Failed(num, why)) return std::nullopt;
  const std::optional<double> a = MapMetricOf(num, o.metric, why);
  if (!a || den == nullptr) return a;
  if (Failed(*den, why)) {
    *why = "denominator: " + *why;
    return std::nullopt;
  }
  const std::optional<double> b = MapMetricOf(*den, o.metric, why);
  if (!b) {
    *why = "denominator: " + *why;
    return std::nullopt;
  }
  if (*b == 0) {
    *why = "the denominator's " + o.metric + " is 0";
    return std::nullopt;
  }
  return *a / *b;
}

bool OnInvariant(const SimulationResult& r) { return r.ok() && r.path.on_invariant; }

// The ensemble part of one point: member k of the ratio is member k of the run over member k of
// the denominator; a side without an ensemble enters with its exact run.
void AnalysePoint(const MapOptions& o, const MapPlan::Cell& num, const MapPlan::Cell* den,
                  std::span<const SimulationResult> results, MapPoint* p) {
  const std::size_t nn = num.members.size(), nd = den ? den->members.size() : 0;
  if (nn > 0 && nd > 0 && nn != nd) {
    p->ensemble_reason = "the run's and the denominator's ensembles have different members";
    return;
  }
  const std::size_t n = std::max(nn, nd);
  if (n == 0) {
    p->ensemble_reason = "no round-off ensemble";
    return;
  }
  std::vector<double> values(n, kNaN);
  std::vector<char> on_invariant(n, 0);
  for (std::size_t k = 0; k < n; ++k) {
    const SimulationResult& a = results[nn > 0 ? num.first + 1 + k : num.first];
    const SimulationResult* b =
        den == nullptr ? nullptr : &results[nd > 0 ? den->first + 1 + k : den->first];
    std::string unused;
    values[k] = Figure(o, a, b, &unused).value_or(kNaN);
    on_invariant[k] = (nn > 0 && OnInvariant(a)) || (nd > 0 && b != nullptr && OnInvariant(*b));
  }
  p->analysis = AnalyseFigure(*p->exact, values, on_invariant);
  p->generic = p->analysis->Generic();
  p->cls = p->analysis->cls;
  if (!p->generic) p->ensemble_reason = "no member of the ensemble completed";
}

}  // namespace

// The map axes are the rows marked as axes (docs/parameters.md), by their study-file key: the
// solver options' first (the step leads), then the pendulum's.
std::span<const std::string_view> MapParameters() {
  static const std::vector<std::string_view> keys = [] {
    std::vector<std::string_view> all;
    for (const Parameter<SimulationOptions>& p : OptionParameters())
      if (p.row.axis) all.push_back(p.row.key);
    for (const Parameter<LoopConfig>& p : LoopParameters())
      if (p.row.axis) all.push_back(p.row.key);
    return all;
  }();
  return keys;
}
std::span<const std::string_view> MapMetrics() { return kMetrics; }

bool SetMapParameter(std::string_view key, double v, LoopConfig* c, SimulationOptions* o) {
  for (const Parameter<SimulationOptions>& p : OptionParameters())
    if (p.row.axis && p.row.key == key) {
      p.set(*o, v);
      return true;
    }
  for (const Parameter<LoopConfig>& p : LoopParameters())
    if (p.row.axis && p.row.key == key) {
      p.set(*c, v);
      return true;
    }
  return false;
}

std::optional<double> MapMetricOf(const SimulationResult& r, std::string_view name,
                                  std::string* why) {
  if (const double* m = FindMetric(r.metrics, name)) return *m;
  if (name == "steps") return static_cast<double>(r.stats.steps);
  double v = kNaN;
  if (name == "eo_sup") v = r.path.eo_sup;
  if (name == "e2_sup") v = r.path.e2_sup;
  if (name == "u_tv") v = r.path.u_tv;
  if (std::isnan(v)) {
    if (why) *why = "metric '" + std::string(name) + "' is not defined for this run";
    return std::nullopt;
  }
  return v;
}

std::vector<double> Linspace(double lo, double hi, int n) {
  std::vector<double> v;
  for (int k = 0; k < n; ++k)
    v.push_back(k == n - 1 && n > 1 ? hi : lo + (hi - lo) * k / (n > 1 ? n - 1 : 1));
  return v;
}

std::vector<double> Logspace(double lo, double hi, int n) {
  std::vector<double> v;
  const double a = std::log(lo), b = std::log(hi);
  for (int k = 0; k < n; ++k)
    v.push_back(k == 0 ? lo : k == n - 1 ? hi : std::exp(a + (b - a) * k / (n - 1)));
  return v;
}

std::optional<MapPoints> ParseMapPoints(std::string_view s) { return FromName(kMapPointsNames, s); }

std::optional<MapValue> ParseMapValue(std::string_view s) { return FromName(kMapValueNames, s); }

std::string_view MapPointsName(MapPoints p) { return NameOf(kMapPointsNames, p); }

std::string_view MapValueName(MapValue v) { return NameOf(kMapValueNames, v); }

MapSide MapPointSide(const MapOptions& o, int side, std::size_t ix, std::size_t iy) {
  MapSide s = side == 0 ? o.run : *o.over;
  if (side == 0 || !o.over_fixes_x) SetMapParameter(o.x.key, o.x.values[ix], &s.config, &s.options);
  if (side == 0 || !o.over_fixes_y) SetMapParameter(o.y.key, o.y.values[iy], &s.config, &s.options);
  return s;
}

bool MapOptions::IsValid(std::string* error) const {
  const auto fail = [error](std::string e) {
    if (error) *error = std::move(e);
    return false;
  };
  LoopConfig c;
  SimulationOptions so;
  for (const MapAxis* a : {&x, &y}) {
    const char* name = a == &x ? "MapOptions::x" : "MapOptions::y";
    if (!SetMapParameter(a->key, 0, &c, &so))
      return fail(FieldMessage(name, a->key, "not a map parameter"));
    if (a->values.empty()) return fail(FieldMessage(name, "needs at least one value"));
    for (double v : a->values)
      if (!std::isfinite(v)) return fail(FieldMessage(name, v, "values must be finite"));
  }
  if (x.key == y.key) return fail(FieldMessage("MapOptions::y", y.key, "is also the x axis"));
  if (std::find(kMetrics.begin(), kMetrics.end(), metric) == kMetrics.end())
    return fail(FieldMessage("MapOptions::metric", metric, "not a map metric"));
  if (value == MapValue::kRatio && !over)
    return fail(FieldMessage("MapOptions::over", "a ratio needs its denominator"));
  if (value == MapValue::kMetric && over)
    return fail(FieldMessage("MapOptions::over", "only a ratio or a class has a denominator"));
  if (value == MapValue::kClass && !Ensembles())
    return fail(FieldMessage("MapOptions::points", "a class needs ensembles"));
  if (Ensembles() && !run.ensemble)
    return fail(FieldMessage("MapOptions::run", "points with ensembles need the run's ensemble"));
  if (threads < 0) return fail(FieldMessage("MapOptions::threads", threads, "must be >= 0"));
  if (Ensembles() && !roundoff.IsValid(error)) return false;
  for (std::size_t iy = 0; iy < y.values.size(); ++iy)
    for (std::size_t ix = 0; ix < x.values.size(); ++ix)
      for (int side = 0; side < (over ? 2 : 1); ++side) {
        const MapSide s = MapPointSide(*this, side, ix, iy);
        std::string e;
        if (!s.options.IsValid(&e) || !ResolveConfig(s.config, s.options).IsValid(&e))
          return fail(PointName(*this, ix, iy) + (side == 1 ? " (denominator)" : "") + ": " + e);
      }
  return true;
}

WorkCount MapWork(const MapOptions& o) {
  WorkCount w;
  const double nx = static_cast<double>(o.x.values.size());
  const double ny = static_cast<double>(o.y.values.size());
  std::array<double, 2> cells = {nx * ny, 0}, members = {0, 0};
  if (o.over) cells[1] = (o.over_fixes_x ? 1 : nx) * (o.over_fixes_y ? 1 : ny);
  for (int side = 0; side < (o.over ? 2 : 1); ++side) {
    const MapSide& s = side == 0 ? o.run : *o.over;
    if (o.Ensembles() && s.ensemble)
      members[side] = RoundoffMemberCount(s.config, s.options, o.roundoff);
    w.runs += cells[side] * (1 + members[side]);
  }
  // The steps point by point (T and dt may be axes), once the count bounds the points.
  if (w.runs > static_cast<double>(o.limits.runs)) return w;
  for (std::size_t iy = 0; iy < o.y.values.size(); ++iy)
    for (std::size_t ix = 0; ix < o.x.values.size(); ++ix)
      for (int side = 0; side < (o.over ? 2 : 1); ++side) {
        if (side == 1 && ((o.over_fixes_x && ix > 0) || (o.over_fixes_y && iy > 0))) continue;
        w.steps += (1 + members[side]) * GridStepsOf(MapPointSide(o, side, ix, iy).options);
      }
  return w;
}

bool MapOptions::WithinLimits(std::string* error) const {
  std::string why;
  if (!limits.IsValid(&why) || !obsverify::WithinLimits(MapWork(*this), limits, &why)) {
    if (error) *error = "the map needs " + why;
    return false;
  }
  return true;
}

MapPlan PlanMap(const MapOptions& o) {
  MapPlan plan;
  if (!o.WithinLimits(nullptr)) return plan;  // nothing is allocated for a refused map
  const std::size_t nx = o.x.values.size(), ny = o.y.values.size();
  const auto add = [&](int side, std::size_t ix, std::size_t iy) {
    const MapSide s = MapPointSide(o, side, ix, iy);
    MapPlan::Cell cell;
    cell.first = plan.jobs.size();
    plan.jobs.push_back({s.config, s.options});
    if (o.Ensembles() && s.ensemble) {
      cell.members = RoundoffMembers(s.config, s.options, o.roundoff);
      for (const RoundoffMember& m : cell.members)
        plan.jobs.push_back({m.Apply(s.config), m.Apply(s.options)});
    }
    plan.cells[side].push_back(std::move(cell));
  };
  for (std::size_t iy = 0; iy < ny; ++iy)
    for (std::size_t ix = 0; ix < nx; ++ix) add(0, ix, iy);
  if (o.over) {
    for (std::size_t iy = 0; iy < (o.over_fixes_y ? 1 : ny); ++iy)
      for (std::size_t ix = 0; ix < (o.over_fixes_x ? 1 : nx); ++ix) add(1, ix, iy);
  }
  return plan;
}

MapResult AssembleMap(const MapOptions& o, const MapPlan& plan,
                      std::span<const SimulationResult> results) {
  MapResult m;
  m.ran = true;
  m.reason.clear();
  m.xs = o.x.values;
  m.ys = o.y.values;
  m.simulations = static_cast<long>(plan.jobs.size());
  for (std::size_t iy = 0; iy < m.ys.size(); ++iy) {
    for (std::size_t ix = 0; ix < m.xs.size(); ++ix) {
      MapPoint p;
      p.x = m.xs[ix];
      p.y = m.ys[iy];
      const MapPlan::Cell& num = plan.cells[0][iy * m.xs.size() + ix];
      const MapPlan::Cell* den = o.over ? &plan.cells[1][DenominatorCell(o, ix, iy)] : nullptr;
      std::string why;
      p.exact = Figure(o, results[num.first], den ? &results[den->first] : nullptr, &why);
      if (p.exact && o.Ensembles()) AnalysePoint(o, num, den, results, &p);
      p.ok = p.exact.has_value() && (!o.Ensembles() || p.generic.has_value());
      p.reason = p.ok ? "" : p.exact ? p.ensemble_reason : why;
      if (!p.ok) {  // a failed point gives no number
        p.exact.reset();
        p.generic.reset();
        p.analysis.reset();
        p.cls = RoundoffClass::kNone;
        ++m.failed;
      }
      m.points.push_back(std::move(p));
    }
  }
  return m;
}

MapResult RunMap(const MapOptions& o, const MapPlan& plan,
                 const std::function<void(long)>& on_done) {
  std::string error;
  if (!o.IsValid(&error) || !o.WithinLimits(&error)) {
    MapResult m;
    m.reason = error;
    return m;
  }
  // The points and members that the lane kernel runs bit for bit advance in batches of 8
  // (studies/member_batches.h), a unit of work each. Under mpirun the batches are dealt over
  // the ranks (docs/mpi.md); every rank gets every result back bit for bit
  // (studies/result_codec.h), so the assembly below is the threaded run's, and the one-by-one
  // run's.
  const std::vector<MemberBatch> batches = BatchJobs(plan.jobs);
  std::vector<BatchResults> outcomes;
  std::atomic<long> done{0};
  DistributedFor(static_cast<long>(batches.size()), o.threads, outcomes, [&](long b) {
    BatchResults r{RunJobBatch(plan.jobs, batches[b])};
    const long d = done += static_cast<long>(batches[b].members.size());
    if (on_done) on_done(d);
    return r;
  });
  std::vector<SimulationResult> results(plan.jobs.size());
  for (std::size_t b = 0; b < batches.size(); ++b)
    for (std::size_t i = 0; i < batches[b].members.size(); ++i)
      results[batches[b].members[i]] = std::move(outcomes[b].results[i]);
  return AssembleMap(o, plan, results);
}

MapResult RunMap(const MapOptions& o) {
  std::string error;
  if (!o.IsValid(&error) || !o.WithinLimits(&error)) {
    MapResult m;
    m.reason = error;
    return m;
  }
  return RunMap(o, PlanMap(o));
}

}  // namespace obsverify
