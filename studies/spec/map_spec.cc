// Reading [[map]] entries (docs/study_format.md, "Maps"). Strict like the rest of the format:
// every error names the file, the line and the key.
#include "studies/spec/map_spec.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "models/field_message.h"
#include "solvers/loop/simulate.h"
#include "studies/spec/study_config.h"
#include "studies/spec/user_text.h"

namespace obsverify {
namespace {

// A grid larger than this is almost surely a typo (and would take hours).
constexpr std::size_t kMaxAxisValues = 1000;
constexpr std::size_t kMaxPoints = 10000;

std::string Join(std::span<const std::string_view> names) {
  std::string s;
  for (std::string_view n : names) s += (s.empty() ? "" : ", ") + std::string(n);
  return s;
}

double FiniteNumber(const TomlReader& r, const toml::node& n, const std::string& ctx) {
  const auto v = n.value<double>();
  if (!(n.is_integer() || n.is_floating_point()) || !v || !std::isfinite(*v))
    r.Fail(&n, ctx + " must hold finite numbers only");
  return *v;
}

// [lo, hi, n] of a linspace or logspace.
std::vector<double> ReadSpace(const TomlReader& r, const toml::node& n, bool log,
                              const std::string& ctx) {
  const toml::array* a = n.as_array();
  if (a == nullptr || a->size() != 3 || !(*a)[2].is_integer())
    r.Fail(&n, ctx + " must be [lo, hi, n] with an integer n");
  const double lo = FiniteNumber(r, (*a)[0], ctx), hi = FiniteNumber(r, (*a)[1], ctx);
  const auto count = (*a)[2].value<int64_t>();
  if (!count || *count < 2 || *count > static_cast<int64_t>(kMaxAxisValues))
    r.Fail(&(*a)[2], ctx + ": n must be in [2, " + std::to_string(kMaxAxisValues) + "]");
  if (log && !(lo > 0 && hi > 0)) r.Fail(&n, ctx + ": a logspace needs lo > 0 and hi > 0");
  if (lo == hi) r.Fail(&n, ctx + ": lo and hi must differ");
  const int k = static_cast<int>(*count);
  return log ? Logspace(lo, hi, k) : Linspace(lo, hi, k);
}

// x = { key = "kp", values = [...] } (or linspace = [lo, hi, n], logspace = [lo, hi, n]).
MapAxis ReadAxis(const TomlReader& r, const toml::table& t, std::string_view name,
                 const std::string& ctx) {
  const std::string actx = ctx + ": " + std::string(name);
  const toml::table* a = r.Table(t, name, ctx, true);
  r.AllowOnly(*a, {"key", "values", "linspace", "logspace"}, actx);
  MapAxis axis;
  axis.key = *r.String(*a, "key", actx, true);
  const auto params = MapParameters();
  if (std::find(params.begin(), params.end(), axis.key) == params.end())
    r.Fail(a->get("key"),
           actx + ": '" + EchoText(axis.key) + "' is not a map parameter (" + Join(params) + ")");
  const int given = (a->get("values") != nullptr) + (a->get("linspace") != nullptr) +
                    (a->get("logspace") != nullptr);
  if (given != 1) r.Fail(a, actx + ": give one of 'values', 'linspace' or 'logspace'");
  if (const toml::node* v = a->get("values")) {
    const toml::array* arr = v->as_array();
    if (arr == nullptr || arr->empty() || arr->size() > kMaxAxisValues)
      r.Fail(v, actx + ": 'values' must be an array of 1 to " + std::to_string(kMaxAxisValues) +
                    " numbers");
    for (const toml::node& e : *arr) axis.values.push_back(FiniteNumber(r, e, actx + ": values"));
  } else if (const toml::node* l = a->get("linspace")) {
    axis.values = ReadSpace(r, *l, false, actx + ": linspace");
  } else {
    axis.values = ReadSpace(r, *a->get("logspace"), true, actx + ": logspace");
  }
  return axis;
}

// ensemble = { realisations = [...], targets = [...], magnitudes = [...] }.
void ReadEnsemble(const TomlReader& r, const toml::table& t, const std::string& ctx,
                  RoundoffOptions* ro) {
  const toml::table* e = r.Table(t, "ensemble", ctx, false);
  if (e == nullptr) return;
  const std::string ectx = ctx + ": ensemble";
  r.AllowOnly(*e, {"realisations", "targets", "magnitudes"}, ectx);
  const auto array = [&](std::string_view key) -> const toml::array* {
    const toml::node* n = e->get(key);
    if (n == nullptr) return nullptr;
    const toml::array* a = n->as_array();
    if (a == nullptr) r.Fail(n, ectx + ": '" + std::string(key) + "' must be an array");
    return a;
  };
  if (const toml::array* a = array("realisations")) {
    ro->realisations.clear();
    for (const toml::node& n : *a) {
      const auto arith = n.is_string() ? ParseArithmetic(*n.value<std::string_view>())
                                       : std::optional<Arithmetic>();
      if (!arith) r.Fail(&n, ectx + ": realisations are " + ArithmeticNames());
      ro->realisations.push_back(*arith);
    }
  }
  if (const toml::array* a = array("targets")) {
    ro->targets.clear();
    for (const toml::node& n : *a) {
      const auto k = n.is_string() ? ParseKickTarget(*n.value<std::string_view>())
                                   : std::optional<KickTarget>();
      if (!k) r.Fail(&n, ectx + ": targets are eo, x2, xh2");
      ro->targets.push_back(*k);
    }
  }
  if (const toml::array* a = array("magnitudes")) {
    ro->magnitudes.clear();
    for (const toml::node& n : *a)
      ro->magnitudes.push_back(FiniteNumber(r, n, ectx + ": magnitudes"));
  }
  std::string error;
  if (!ro->IsValid(&error)) r.Fail(e, ectx + ": " + error);
}

// over = { scheme = "sta-bl" }: the ratio's denominator, the run with these keys changed.
void ReadOver(const TomlReader& r, const toml::table& t, const std::string& ctx,
              const RoundoffSpec& run_roundoff, MapSpec* m) {
  const toml::table* over = r.Table(t, "over", ctx, false);
  if (over == nullptr) return;
  r.AllowOnly(*over, StudyConfigKeys(), ctx + ": over");
  if (over->get("roundoff_scale") != nullptr)
    r.Fail(over->get("roundoff_scale"), ctx + ": over: the ensemble's scale is the run's");
  MapSide side = m->options.run;
  RoundoffSpec ro = run_roundoff;
  ApplyStudyConfig(r, *over, ctx + ": over", &side.config, &side.options, &ro);
  side.ensemble = ro.Enabled(side.config, side.options);
  m->options.over = side;
  m->options.over_fixes_x = over->get(m->options.x.key) != nullptr;
  m->options.over_fixes_y = over->get(m->options.y.key) != nullptr;
}

// Every point is validated as the simulator will see it, at the line of the key the message is
// about (an axis, the entry's own key, or the denominator's).
void CheckPoints(const TomlReader& r, const toml::table& t, const std::string& ctx,
                 const MapOptions& o) {
  for (std::size_t iy = 0; iy < o.y.values.size(); ++iy)
    for (std::size_t ix = 0; ix < o.x.values.size(); ++ix)
      for (int side = 0; side < (o.over ? 2 : 1); ++side) {
        const MapSide s = MapPointSide(o, side, ix, iy);
        std::string error;
        if (s.options.IsValid(&error) && ResolveConfig(s.config, s.options).IsValid(&error))
          continue;
        std::string key;
        const std::string message = StudyConfigMessage(error, &key);
        const toml::table* over = side == 1 ? t.get_as<toml::table>("over") : nullptr;
        const toml::node* at = &t;
        if (over != nullptr && !key.empty() && over->get(key) != nullptr)
          at = over->get(key);
        else if (!key.empty() && key == o.x.key)
          at = t.get("x");
        else if (!key.empty() && key == o.y.key)
          at = t.get("y");
        else if (!key.empty() && t.get(key) != nullptr)
          at = t.get(key);
        r.Fail(at, ctx + ": point " + o.x.key + " = " + ShortestNumber(o.x.values[ix]) + ", " +
                       o.y.key + " = " + ShortestNumber(o.y.values[iy]) +
                       (side == 1 ? " (denominator)" : "") + ": " + message);
      }
}

void ReadValueAndPoints(const TomlReader& r, const toml::table& t, const std::string& ctx,
                        MapOptions* o) {
  if (auto s = r.String(t, "metric", ctx)) o->metric = *s;
  const auto metrics = MapMetrics();
  if (std::find(metrics.begin(), metrics.end(), o->metric) == metrics.end())
    r.Fail(t.get("metric"),
           ctx + ": '" + EchoText(o->metric) + "' is not a map metric (" + Join(metrics) + ")");
  if (auto s = r.String(t, "value", ctx)) {
    const auto v = ParseMapValue(*s);
    if (!v) r.Fail(t.get("value"), ctx + ": value must be " + AlternativesText(kMapValueNames));
    o->value = *v;
  } else if (t.get("over") != nullptr) {
    o->value = MapValue::kRatio;
  }
  o->points = o->value == MapValue::kClass ? MapPoints::kEnsemble : MapPoints::kExact;
  if (auto s = r.String(t, "points", ctx)) {
    const auto p = ParseMapPoints(*s);
    if (!p) r.Fail(t.get("points"), ctx + ": points must be " + AlternativesText(kMapPointsNames));
    o->points = *p;
  }
  if (o->value == MapValue::kRatio && t.get("over") == nullptr)
    r.Fail(&t, ctx + ": a ratio needs 'over' = { ... }, the keys of its denominator");
  if (o->value == MapValue::kMetric && t.get("over") != nullptr)
    r.Fail(t.get("over"), ctx + ": 'over' belongs to value = 'ratio' or 'class'");
  if (o->value == MapValue::kClass && !o->Ensembles())
    r.Fail(t.get("points"), ctx + ": a class needs points = 'ensemble' or 'both'");
  if (o->Ensembles() && !o->run.ensemble)
    r.Fail(&t, ctx +
                   ": points with ensembles need the run's round-off ensemble (an STA scheme "
                   "under euler, or roundoff = true)");
  if (!o->Ensembles() && t.get("ensemble") != nullptr)
    r.Fail(t.get("ensemble"), ctx + ": 'ensemble' belongs to points = 'ensemble' or 'both'");
}

MapSpec ReadMap(const TomlReader& r, const toml::table& t, const LoopConfig& config,
                const SimulationOptions& options, const RoundoffSpec& roundoff,
                std::set<std::string>* ids) {
  MapSpec m;
  m.id = ReadStudyEntryId(r, t, "map", ids);
  m.line = static_cast<int>(t.source().begin.line);
  const std::string ctx = "map '" + EchoText(m.id) + "'";
  std::vector<std::string_view> keys(StudyConfigKeys().begin(), StudyConfigKeys().end());
  for (std::string_view k :
       {"id", "label", "x", "y", "metric", "value", "over", "points", "ensemble", "log_color",
        "report", "section", "description", "title", "caption", "xlabel", "ylabel", "model"})
    keys.push_back(k);
  r.AllowOnly(t, keys, ctx);
  m.label = r.String(t, "label", ctx).value_or(m.id);
  m.options.x = ReadAxis(r, t, "x", ctx);
  m.options.y = ReadAxis(r, t, "y", ctx);
  if (m.options.x.key == m.options.y.key)
    r.Fail(t.get("y"), ctx + ": x and y sweep the same parameter '" + m.options.x.key + "'");
  if (m.options.x.values.size() * m.options.y.values.size() > kMaxPoints)
    r.Fail(&t, ctx + ": more than " + std::to_string(kMaxPoints) + " points");
  for (const std::string& k : {m.options.x.key, m.options.y.key})
    if (t.get(k) != nullptr) r.Fail(t.get(k), ctx + ": '" + k + "' is set per point by the map");
  RoundoffSpec ro = roundoff;
  m.options.run.config = config;
  m.options.run.options = options;
  ApplyStudyConfig(r, t, ctx, &m.options.run.config, &m.options.run.options, &ro);
  if (!(ro.scale > 0)) r.Fail(t.get("roundoff_scale"), ctx + ": roundoff_scale must be > 0");
  m.options.run.ensemble = ro.Enabled(m.options.run.config, m.options.run.options);
  m.options.roundoff.scale = ro.scale;
  // A map's ensemble is the t = 0 design (and its own `ensemble`); departures are per run.
  m.options.roundoff.departure_points = 0;
  ReadOver(r, t, ctx, ro, &m);
  ReadValueAndPoints(r, t, ctx, &m.options);
  ReadEnsemble(r, t, ctx, &m.options.roundoff);
  CheckPoints(r, t, ctx, m.options);
  std::string error;
  if (!m.options.IsValid(&error)) r.Fail(&t, ctx + ": " + error);
  m.report = r.Bool(t, "report", ctx).value_or(true);
  m.log_color = r.Bool(t, "log_color", ctx).value_or(false);
  for (auto [key, field] : {std::pair{"section", &m.section},
                            {"description", &m.description},
                            {"title", &m.title},
                            {"caption", &m.caption},
                            {"xlabel", &m.xlabel},
                            {"ylabel", &m.ylabel}})
    *field = r.String(t, key, ctx).value_or("");
  return m;
}

}  // namespace

void ReadMapSpecs(const TomlReader& r, const toml::table& root, const LoopConfig& config,
                  const SimulationOptions& options, const RoundoffSpec& roundoff,
                  std::set<std::string>* ids, std::vector<MapSpec>* out,
                  const std::function<bool(const toml::table&)>& skip) {
  for (const toml::table* t : r.Tables(root, "map"))
    if (!skip || !skip(*t)) out->push_back(ReadMap(r, *t, config, options, roundoff, ids));
}

}  // namespace obsverify
