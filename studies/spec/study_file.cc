#include "studies/spec/study_file.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <memory>
#include <set>

#include "models/field_message.h"
#include "models/loop_parameters.h"
#include "models/parameter_fields.h"
#include "replay/rig_synth.h"
#include "solvers/loop/simulate.h"
#include "solvers/metric_names.h"
#include "solvers/option_parameters.h"
#include "solvers/solver_registry.h"
#include "solvers/systems/pendulum_model.h"
#include "studies/departure.h"
#include "studies/spec/map_spec.h"
#include "studies/spec/model_entries.h"
#include "studies/spec/parameter_keys.h"
#include "studies/spec/roundoff_parameters.h"
#include "studies/spec/study_config.h"
#include "studies/spec/user_text.h"
#include "studies/work_precision.h"

namespace obsverify {
namespace {

// The rows a run (or [defaults]) may set: the pendulum's, the solver options' and the round-off
// keys' (docs/parameters.md), each by its key.
const std::vector<ParameterRow>& ConfigRows() {
  static const std::vector<ParameterRow> rows = [] {
    std::vector<ParameterRow> all;
    for (const Model* m : {&PendulumModel(), &OptionsTable(), &RoundoffTable()})
      for (const ParameterRow& row : m->parameters)
        if (!row.key.empty()) all.push_back(row);
    return all;
  }();
  return rows;
}

std::span<const std::string_view> ConfigKeys() {
  static const std::vector<std::string_view> keys = [] {
    std::vector<std::string_view> all;
    for (const ParameterRow& row : ConfigRows()) all.push_back(row.key);
    return all;
  }();
  return keys;
}

// The key that sets each configuration field a validation message may name
// (models/field_message.h): a study file's errors name the file's key, not the struct's field.
std::span<const FieldName> FieldKeys() {
  static const std::vector<FieldRow> fields = [] {
    std::vector<FieldRow> all(LoopFields().begin(), LoopFields().end());
    all.insert(all.end(), OptionFields().begin(), OptionFields().end());
    return all;
  }();
  static const FieldWords keys(fields, ConfigRows(), false, "");
  return keys.names();
}

// Refuses an entry whose configuration does not validate, at the line of the key the message is
// about when the entry writes it (else at the entry).
[[noreturn]] void FailValidation(const TomlReader& r, const toml::table& t, const std::string& ctx,
                                 const std::string& error) {
  const toml::node* at = &t;
  for (const FieldName& f : FieldKeys())
    if (error.rfind(f.field, 0) == 0 && t.get(f.name) != nullptr) {
      at = t.get(f.name);
      break;
    }
  r.Fail(at, ctx + ": " + RenameFields(error, FieldKeys()));
}

bool ValidId(std::string_view id) {
  if (id.empty()) return false;
  return std::all_of(id.begin(), id.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
  });
}

// Applies the configuration keys present in `t` on top of (config, options, roundoff), each by
// its row (studies/spec/parameter_keys.h).
void ApplyConfig(const TomlReader& r, const toml::table& t, std::string_view ctx, LoopConfig* c,
                 SimulationOptions* o, RoundoffSpec* ro) {
  const std::unique_ptr<ModelConfig> loop = PendulumModel().make();
  LoopOf(*loop) = *c;
  ApplyParameterKeys(r, t, ctx, loop.get());
  *c = LoopOf(*loop);
  const std::unique_ptr<ModelConfig> options = OptionsTable().make();
  OptionsOf(*options) = *o;
  ApplyParameterKeys(r, t, ctx, options.get());
  *o = OptionsOf(*options);
  const std::unique_ptr<ModelConfig> roundoff = RoundoffTable().make();
  RoundoffOf(*roundoff) = *ro;
  ApplyParameterKeys(r, t, ctx, roundoff.get());
  *ro = RoundoffOf(*roundoff);
}

PublishedValue ReadPublished(const TomlReader& r, const toml::node& n, std::string_view ctx) {
  if (!n.is_string())
    r.Fail(&n, std::string(ctx) +
                   ": published values are strings exactly as printed in the "
                   "paper (e.g. \"0.00690\"), so their printed precision is kept");
  r.CheckText(n, *n.value<std::string_view>(), "published", ctx);
  std::string error;
  auto p = ParsePublished(*n.value<std::string_view>(), &error);
  if (!p) r.Fail(&n, std::string(ctx) + ": " + error);
  return *p;
}

// published = { ise = "0.00690", isc = { median = "5995" } } -> "ise", "isc.median".
void ReadPublishedTable(const TomlReader& r, const toml::table& t, const std::string& prefix,
                        std::string_view ctx, bool has_ensemble,
                        std::map<std::string, PublishedValue>* out) {
  for (auto&& [k, v] : t) {
    const std::string name = prefix + std::string(k.str());
    if (const toml::table* sub = v.as_table()) {
      ReadPublishedTable(r, *sub, name + ".", ctx, has_ensemble, out);
      continue;
    }
    if (!IsRunMetric(name, has_ensemble))
      r.Fail(k.source(),
             std::string(ctx) + ": unknown metric '" + EchoText(name) +
                 "' (ise, itae, isc, saturated_samples, steps" +
                 (has_ensemble ? "; ise.median, isc.min, ... for a round-off ensemble)" : ")"));
    (*out)[name] = ReadPublished(r, v, ctx);
  }
}

Measure ReadMeasure(const TomlReader& r, const toml::table& t, std::string_view ctx,
                    bool required) {
  Measure m;
  int given = 0;
  if (auto s = r.String(t, "ref", ctx)) {
    m.kind = Measure::Kind::kReference;
    m.text = *s;
    ++given;
  }
  if (auto s = r.String(t, "formula", ctx)) {
    m.kind = Measure::Kind::kFormula;
    m.text = *s;
    ++given;
  }
  if (auto s = r.String(t, "expr", ctx, false, /*allow_layout=*/true)) {
    m.kind = Measure::Kind::kExpression;
    m.text = *s;
    ++given;
  }
  if (given > 1) r.Fail(&t, std::string(ctx) + ": give one of 'ref', 'formula', 'expr'");
  if (given == 0 && required)
    r.Fail(&t, std::string(ctx) + ": needs one of 'ref', 'formula' or 'expr'");
  if (const toml::table* args = r.Table(t, "args", ctx, false)) {
    if (m.kind != Measure::Kind::kFormula)
      r.Fail(args, std::string(ctx) + ": 'args' belong to a 'formula'");
    for (auto&& [k, v] : *args) {
      const auto x = v.value<double>();
      if (!(v.is_integer() || v.is_floating_point()) || !x || !std::isfinite(*x))
        r.Fail(&v, std::string(ctx) + ": formula argument '" + EchoText(k.str()) +
                       "' must be a finite number");
      m.args[std::string(k.str())] = *x;
    }
  }
  std::string error;
  if (!CheckMeasure(m, &error)) {
    // At the key's own line where there is one (an expression of many lines is one string).
    const toml::node* at = t.get(m.kind == Measure::Kind::kExpression ? "expr"
                                 : m.kind == Measure::Kind::kFormula  ? "formula"
                                                                      : "ref");
    r.Fail(at != nullptr ? at : &t, std::string(ctx) + ": " + error);
  }
  return m;
}

std::string EntryId(const TomlReader& r, const toml::table& t, std::string_view kind,
                    std::set<std::string>* ids) {
  const std::string id = *r.String(t, "id", "[[" + std::string(kind) + "]]", true);
  const std::string ctx = std::string(kind) + " '" + EchoText(id) + "'";
  if (!ValidId(id)) r.Fail(t.get("id"), ctx + ": id must be letters, digits, '_' or '-'");
  if (!ids->insert(id).second) r.Fail(t.get("id"), ctx + ": duplicate id");
  return id;
}

std::vector<std::string> Strings(const TomlReader& r, const toml::table& t, std::string_view key,
                                 std::string_view ctx, bool required) {
  std::vector<std::string> out;
  const toml::node* n = t.get(key);
  if (n == nullptr) {
    if (required) r.Fail(&t, std::string(ctx) + ": missing key '" + std::string(key) + "'");
    return out;
  }
  const toml::array* a = n->as_array();
  if (a == nullptr || a->empty())
    r.Fail(n,
           std::string(ctx) + ": '" + std::string(key) + "' must be a non-empty array of strings");
  for (const toml::node& e : *a) {
    if (!e.is_string())
      r.Fail(&e, std::string(ctx) + ": '" + std::string(key) + "' must hold strings only");
    r.CheckText(e, *e.value<std::string_view>(), key, ctx);
    out.emplace_back(*e.value<std::string_view>());
  }
  return out;
}

std::vector<double> PositiveNumbers(const TomlReader& r, const toml::table& t, std::string_view key,
                                    std::string_view ctx) {
  std::vector<double> out;
  const toml::node* n = t.get(key);
  if (n == nullptr) return out;
  const toml::array* a = n->as_array();
  if (a == nullptr || a->empty())
    r.Fail(n, std::string(ctx) + ": '" + std::string(key) + "' must be a non-empty array");
  for (const toml::node& e : *a) {
    const auto v = e.value<double>();
    if (!(e.is_integer() || e.is_floating_point()) || !v || !std::isfinite(*v) || !(*v > 0))
      r.Fail(&e, std::string(ctx) + ": every entry of '" + std::string(key) + "' must be > 0");
    out.push_back(*v);
  }
  return out;
}

std::string Text(const TomlReader& r, const toml::table& t, std::string_view key,
                 std::string_view ctx) {
  return r.String(t, key, ctx).value_or("");
}

// The array `key` of t, non-empty, each entry through `read` (which fails on a bad entry).
template <class Read>
void ReadArray(const TomlReader& r, const toml::table& t, std::string_view key,
               std::string_view ctx, Read read) {
  const toml::node* n = t.get(key);
  if (n == nullptr) return;
  const toml::array* a = n->as_array();
  if (a == nullptr || a->empty())
    r.Fail(n, std::string(ctx) + ": '" + std::string(key) + "' must be a non-empty array");
  for (const toml::node& e : *a) read(e);
}

// states = ["xh2"], sizes = [1e-15, "ulp"], signs = [1, -1]
KickShapes ReadKickShapes(const TomlReader& r, const toml::table& t, std::string_view ctx,
                          KickShapes k) {
  const std::string c(ctx);
  if (t.get("states") != nullptr) k.states.clear();
  ReadArray(r, t, "states", ctx, [&](const toml::node& e) {
    const auto name = e.value<std::string>();
    const auto s = name ? ParseKickState(*name) : std::nullopt;
    if (!s) r.Fail(&e, c + ": every entry of 'states' must be 'x1', 'x2', 'eo' or 'xh2'");
    k.states.push_back(*s);
  });
  if (t.get("sizes") != nullptr) k.sizes.clear();
  ReadArray(r, t, "sizes", ctx, [&](const toml::node& e) {
    if (e.value<std::string>() == "ulp") return k.sizes.push_back(0);
    const auto v = e.value<double>();
    if (!(e.is_integer() || e.is_floating_point()) || !v || !(*v > 0 && *v <= 1e-3))
      r.Fail(&e, c + ": every entry of 'sizes' must be \"ulp\" or in (0, 1e-3]");
    k.sizes.push_back(*v);
  });
  if (t.get("signs") != nullptr) k.signs.clear();
  ReadArray(r, t, "signs", ctx, [&](const toml::node& e) {
    const auto v = e.value<double>();
    if (!(e.is_integer() || e.is_floating_point()) || !v || (*v != 1 && *v != -1))
      r.Fail(&e, c + ": every entry of 'signs' must be 1 or -1");
    k.signs.push_back(*v);
  });
  return k;
}

DepartureSweepSpec ReadDepartureSweep(const TomlReader& r, const toml::table& t, const Study& s,
                                      std::set<std::string>* ids) {
  DepartureSweepSpec d;
  d.id = EntryId(r, t, "departure_sweep", ids);
  const std::string ctx = "departure_sweep '" + EchoText(d.id) + "'";
  r.AllowOnly(t, {"id", "label", "run", "points", "states", "sizes", "signs", "fit_from", "note"},
              ctx);
  d.label = r.String(t, "label", ctx).value_or(d.id);
  d.note = Text(r, t, "note", ctx);
  d.run = *r.String(t, "run", ctx, true);
  const StudyRun* run = s.FindRun(d.run);
  if (run == nullptr)
    r.Fail(t.get("run"), ctx + ": no [[run]] '" + EchoText(d.run) + "' in this study");
  if (!StartsOnInvariant(ResolveConfig(run->config, run->options)))
    r.Fail(t.get("run"), ctx + ": run '" + EchoText(d.run) +
                             "' does not start on the invariant (an STA run with xh(0) = x(0) "
                             "and the exact prior)");
  if (Info(*ParseSolver(run->options.solver)).kind != SolverKind::kFixedStep)
    r.Fail(t.get("run"), ctx + ": run '" + EchoText(d.run) + "' needs a fixed-step solver");
  d.points = r.Integer(t, "points", ctx).value_or(d.points);
  if (d.points < 2 || d.points > 100000)
    r.Fail(t.get("points"), ctx + ": 'points' must be in [2, 100000]");
  d.shapes = ReadKickShapes(r, t, ctx, d.shapes);
  d.fit_from = r.Number(t, "fit_from", ctx).value_or(d.fit_from);
  if (!(std::isfinite(d.fit_from) && d.fit_from >= 0 && d.fit_from < run->options.T))
    r.Fail(t.get("fit_from"), ctx + ": 'fit_from' must be in [0, T)");
  return d;
}

TraceSpec ReadTrace(const TomlReader& r, const toml::table& t, const Study& s,
                    std::set<std::string>* ids) {
  TraceSpec tr;
  tr.id = EntryId(r, t, "trace", ids);
  const std::string ctx = "trace '" + EchoText(tr.id) + "'";
  r.AllowOnly(t, {"id", "label", "run", "roundoff_shift", "seed"}, ctx);
  tr.run = *r.String(t, "run", ctx, true);
  const StudyRun* run = s.FindRun(tr.run);
  const RigRunSpec* rig = nullptr;
  for (const RigRunSpec& g : s.rig_runs)
    if (g.id == tr.run) rig = &g;
  if (run == nullptr && rig == nullptr)
    r.Fail(t.get("run"),
           ctx + ": no [[run]] or [[rig_run]] '" + EchoText(tr.run) + "' in this study");
  tr.label = r.String(t, "label", ctx).value_or(run ? run->label : rig->label);
  if (auto k = r.Integer(t, "roundoff_shift", ctx)) {
    if (rig != nullptr) r.Fail(t.get("roundoff_shift"), ctx + ": a rig run has no round-off shift");
    tr.roundoff_shift = *k;
  }
  if (auto seed = r.Integer(t, "seed", ctx)) {
    if (rig == nullptr) r.Fail(t.get("seed"), ctx + ": 'seed' belongs to a [[rig_run]] trace");
    tr.seed = static_cast<std::uint64_t>(*seed);
  } else if (rig != nullptr) {
    tr.seed = rig->seeds.front();
  }
  return tr;
}

// The traces exist and record `signal`: a simulation records e1, u and observer_error, a
// synthesised rig run only u (the logged duty).
void CheckTraces(const TomlReader& r, const toml::table& t, const Study& s,
                 const std::vector<std::string>& traces, const std::string& signal,
                 const std::string& ctx) {
  if (signal != "u" && signal != "e1" && signal != "observer_error")
    r.Fail(t.get("signal"),
           ctx + ": unknown signal '" + EchoText(signal) + "' (u, e1, observer_error)");
  for (const std::string& id : traces) {
    const TraceSpec* tr = s.FindTrace(id);
    if (tr == nullptr)
      r.Fail(t.get("traces"), ctx + ": no [[trace]] '" + EchoText(id) + "' in this study");
    if (signal != "u" && s.FindRun(tr->run) == nullptr)
      r.Fail(t.get("signal"),
             ctx + ": trace '" + EchoText(id) + "' of a [[rig_run]] records only 'u'");
  }
}

BandSpec ReadBand(const TomlReader& r, const toml::table& b, const std::string& ctx) {
  r.AllowOnly(b, {"name", "lo_hz", "hi_hz", "lo_nyquist", "hi_nyquist"}, ctx + ": band");
  BandSpec band;
  band.name = *r.String(b, "name", ctx + ": band", true);
  const auto edge = [&](std::string_view hz, std::string_view ny, double* v, bool* rel) {
    const auto h = r.Number(b, hz, ctx), f = r.Number(b, ny, ctx);
    if (h.has_value() == f.has_value())
      r.Fail(&b, ctx + ": band '" + EchoText(band.name) + "' needs one of '" + std::string(hz) +
                     "' and '" + std::string(ny) + "'");
    *v = h ? *h : *f;
    *rel = f.has_value();
  };
  edge("lo_hz", "lo_nyquist", &band.lo, &band.lo_nyquist);
  edge("hi_hz", "hi_nyquist", &band.hi, &band.hi_nyquist);
  if (band.lo < 0 || band.hi < 0 || (band.lo_nyquist && band.lo > 1) ||
      (band.hi_nyquist && band.hi > 1))
    r.Fail(&b,
           ctx + ": band '" + EchoText(band.name) + "': edges are >= 0 Hz or in [0, 1] of Nyquist");
  return band;
}

void ReadSpectrumClaims(const TomlReader& r, const toml::table& t, const std::string& ctx,
                        SpectrumSpec* sp) {
  const toml::table* c = r.Table(t, "claims", ctx, false);
  if (c == nullptr) return;
  for (auto&& [trace, bands] : *c) {
    const std::string id(trace.str());
    if (std::find(sp->traces.begin(), sp->traces.end(), id) == sp->traces.end())
      r.Fail(trace.source(),
             ctx + ": claims: '" + EchoText(id) + "' is not one of the spectrum's traces");
    const toml::table* bt = bands.as_table();
    if (bt == nullptr)
      r.Fail(&bands, ctx + ": claims." + EchoText(id) + " must be { band = \"claim id\" }");
    for (auto&& [band, claim] : *bt) {
      const std::string name(band.str());
      const bool known = std::any_of(sp->bands.begin(), sp->bands.end(),
                                     [&](const BandSpec& b) { return b.name == name; });
      if (!known)
        r.Fail(band.source(),
               ctx + ": claims." + EchoText(id) + ": no band '" + EchoText(name) + "'");
      if (!claim.is_string()) r.Fail(&claim, ctx + ": a claim id is a string");
      r.CheckText(claim, *claim.value<std::string_view>(), "claims." + id + "." + name, ctx);
      sp->claims[id][name] = std::string(*claim.value<std::string_view>());
    }
  }
}

// The window [from, end] must hold two samples of every trace, or the table would be empty. The
// end is known here: a run's T, or rig-synth's for a synthesised rig run.
void CheckSpectrumWindow(const TomlReader& r, const toml::table& t, const Study& s,
                         const SpectrumSpec& sp, const std::string& ctx) {
  for (const std::string& id : sp.traces) {
    const TraceSpec& tr = *s.FindTrace(id);  // CheckTraces
    const StudyRun* run = s.FindRun(tr.run);
    const RigSynthOptions rig;
    const double end = run != nullptr ? run->options.T : rig.T;
    const double h = run != nullptr ? run->options.dt : rig.sample_period;
    if (sp.from > end - h)
      r.Fail(t.get("from"), ctx + ": the window starts at from = " + ShortestNumber(sp.from) +
                                " s, but trace '" + EchoText(id) + "' ends at " +
                                ShortestNumber(end) +
                                " s (the window needs two samples of every trace)");
  }
}

SpectrumSpec ReadSpectrum(const TomlReader& r, const toml::table& t, const Study& s,
                          std::set<std::string>* ids) {
  SpectrumSpec sp;
  sp.id = EntryId(r, t, "spectrum", ids);
  const std::string ctx = "spectrum '" + EchoText(sp.id) + "'";
  r.AllowOnly(t,
              {"id", "traces", "signal", "from", "bands", "comb", "comb_from_hz", "claims",
               "section", "description", "caption", "title", "plot_caption", "plot", "decimals"},
              ctx);
  sp.traces = Strings(r, t, "traces", ctx, true);
  sp.signal = r.String(t, "signal", ctx).value_or("u");
  CheckTraces(r, t, s, sp.traces, sp.signal, ctx);
  sp.from = r.Number(t, "from", ctx).value_or(0);
  CheckSpectrumWindow(r, t, s, sp, ctx);
  for (const toml::table* b : r.Tables(t, "bands")) sp.bands.push_back(ReadBand(r, *b, ctx));
  if (sp.bands.empty()) r.Fail(&t, ctx + ": needs 'bands' = [{ name, lo_hz, hi_hz }, ...]");
  sp.comb = r.Integer(t, "comb", ctx).value_or(0);
  sp.comb_from_hz = r.Number(t, "comb_from_hz", ctx).value_or(sp.comb_from_hz);
  if (!(sp.comb_from_hz > 0)) r.Fail(t.get("comb_from_hz"), ctx + ": comb_from_hz must be > 0");
  sp.decimals = r.Integer(t, "decimals", ctx).value_or(sp.decimals);
  ReadSpectrumClaims(r, t, ctx, &sp);
  sp.section = Text(r, t, "section", ctx);
  sp.description = Text(r, t, "description", ctx);
  sp.caption = Text(r, t, "caption", ctx);
  sp.title = Text(r, t, "title", ctx);
  sp.plot_caption = Text(r, t, "plot_caption", ctx);
  sp.plot = r.String(t, "plot", ctx).value_or("spectrum_" + sp.id);
  if (!ValidId(sp.plot)) r.Fail(t.get("plot"), ctx + ": plot must be letters, digits, '_' or '-'");
  return sp;
}

FigureSpec ReadFigure(const TomlReader& r, const toml::table& t, const Study& s,
                      std::set<std::string>* ids) {
  FigureSpec f;
  f.id = EntryId(r, t, "figure", ids);
  const std::string ctx = "figure '" + EchoText(f.id) + "'";
  r.AllowOnly(
      t, {"id", "traces", "labels", "signal", "until", "section", "title", "ylabel", "caption"},
      ctx);
  f.traces = Strings(r, t, "traces", ctx, true);
  f.labels = Strings(r, t, "labels", ctx, false);
  if (!f.labels.empty() && f.labels.size() != f.traces.size())
    r.Fail(t.get("labels"), ctx + ": 'labels' must have one entry per trace");
  f.signal = *r.String(t, "signal", ctx, true);
  CheckTraces(r, t, s, f.traces, f.signal, ctx);
  f.until = r.Number(t, "until", ctx).value_or(0);
  f.section = Text(r, t, "section", ctx);
  f.title = Text(r, t, "title", ctx);
  f.ylabel = Text(r, t, "ylabel", ctx);
  f.caption = Text(r, t, "caption", ctx);
  return f;
}

// The run parameters a [[sweep_plot]] may put on its x axis.
constexpr std::array<std::string_view, 5> kSweepParameters = {"dt", "kp", "kv", "L", "nu"};

SweepPlotSpec ReadSweepPlot(const TomlReader& r, const toml::table& t, const Study& s,
                            std::set<std::string>* ids) {
  SweepPlotSpec p;
  p.id = EntryId(r, t, "sweep_plot", ids);
  const std::string ctx = "sweep_plot '" + EchoText(p.id) + "'";
  r.AllowOnly(t,
              {"id", "x", "y", "series", "labels", "reference", "logx", "logy", "section",
               "description", "title", "xlabel", "ylabel", "caption"},
              ctx);
  p.x = *r.String(t, "x", ctx, true);
  if (std::find(kSweepParameters.begin(), kSweepParameters.end(), p.x) == kSweepParameters.end())
    r.Fail(t.get("x"), ctx + ": unknown run parameter '" + EchoText(p.x) + "' (dt, kp, kv, L, nu)");
  p.y = *r.String(t, "y", ctx, true);
  if (!IsRunMetric(p.y, false))
    r.Fail(t.get("y"), ctx + ": unknown metric '" + EchoText(p.y) +
                           "' (ise, itae, isc, eo_sup, e2_sup, u_tv, saturated_samples, steps)");
  const toml::node* series = t.get("series");
  if (series == nullptr) r.Fail(&t, ctx + ": missing key 'series'");
  const toml::array* a = series->as_array();
  if (a == nullptr || a->empty())
    r.Fail(series, ctx + ": 'series' must be a non-empty array of arrays of run ids");
  auto check_run = [&](const toml::node& e) {
    if (!e.is_string()) r.Fail(&e, ctx + ": a series holds run ids (strings) only");
    const std::string id(*e.value<std::string_view>());
    if (s.FindRun(id) == nullptr)
      r.Fail(&e, ctx + ": no [[run]] '" + EchoText(id) + "' in this study");
    return id;
  };
  for (const toml::node& e : *a) {
    const toml::array* ids_of_series = e.as_array();
    if (ids_of_series == nullptr || ids_of_series->empty())
      r.Fail(&e, ctx + ": every entry of 'series' must be a non-empty array of run ids");
    std::vector<std::string> runs;
    for (const toml::node& id : *ids_of_series) runs.push_back(check_run(id));
    p.series.push_back(std::move(runs));
  }
  p.labels = Strings(r, t, "labels", ctx, false);
  if (!p.labels.empty() && p.labels.size() != p.series.size())
    r.Fail(t.get("labels"), ctx + ": 'labels' must have one entry per series");
  if (const toml::node* ref = t.get("reference")) p.reference = check_run(*ref);
  p.logx = r.Bool(t, "logx", ctx).value_or(true);
  p.logy = r.Bool(t, "logy", ctx).value_or(true);
  p.section = Text(r, t, "section", ctx);
  p.description = Text(r, t, "description", ctx);
  p.title = Text(r, t, "title", ctx);
  p.xlabel = Text(r, t, "xlabel", ctx);
  p.ylabel = Text(r, t, "ylabel", ctx);
  p.caption = Text(r, t, "caption", ctx);
  return p;
}

// The runs of a [[matrix]]: distinct [[run]]s of the study other than the reference, each on a
// step grid (a column is a step h), no two in the same cell (scheme, solver, h).
void CheckMatrixRuns(const TomlReader& r, const toml::table& t, const Study& s, const MatrixSpec& m,
                     const std::string& ctx) {
  const toml::array& a = *t.get("runs")->as_array();  // Strings: a non-empty array of strings
  for (std::size_t i = 0; i < m.runs.size(); ++i) {
    const std::string& id = m.runs[i];
    const std::string what = ctx + ": 'runs': ";
    const StudyRun* run = s.FindRun(id);
    if (run == nullptr) r.Fail(a.get(i), what + "no [[run]] '" + EchoText(id) + "' in this study");
    if (id == m.reference) r.Fail(a.get(i), what + "'" + EchoText(id) + "' is the reference");
    if (Info(*ParseSolver(run->options.solver)).kind == SolverKind::kAdaptive)
      r.Fail(a.get(i), what + "run '" + EchoText(id) + "' has the adaptive solver '" +
                           run->options.solver + "' (a column is a step h)");
    for (std::size_t j = 0; j < i; ++j) {
      const StudyRun& other = *s.FindRun(m.runs[j]);
      if (m.runs[j] == id) r.Fail(a.get(i), what + "'" + EchoText(id) + "' is listed twice");
      if (other.config.scheme == run->config.scheme &&
          other.options.solver == run->options.solver && other.options.dt == run->options.dt)
        r.Fail(a.get(i), what + "'" + EchoText(m.runs[j]) + "' and '" + EchoText(id) +
                             "' have the same scheme, solver and step h (one cell)");
    }
  }
}

MatrixSpec ReadMatrix(const TomlReader& r, const toml::table& t, const Study& s,
                      std::set<std::string>* ids) {
  MatrixSpec m;
  m.id = EntryId(r, t, "matrix", ids);
  const std::string ctx = "matrix '" + EchoText(m.id) + "'";
  r.AllowOnly(t, {"id", "section", "title", "reference", "runs", "metrics"}, ctx);
  m.section = Text(r, t, "section", ctx);
  m.title = Text(r, t, "title", ctx);
  m.reference = *r.String(t, "reference", ctx, true);
  if (s.FindRun(m.reference) == nullptr)
    r.Fail(t.get("reference"),
           ctx + ": 'reference': no [[run]] '" + EchoText(m.reference) + "' in this study");
  m.runs = Strings(r, t, "runs", ctx, true);
  CheckMatrixRuns(r, t, s, m, ctx);
  m.metrics = Strings(r, t, "metrics", ctx, true);
  const toml::array& a = *t.get("metrics")->as_array();
  for (std::size_t i = 0; i < m.metrics.size(); ++i) {
    if (!IsRunMetric(m.metrics[i], false))
      r.Fail(a.get(i), ctx + ": 'metrics': unknown metric '" + EchoText(m.metrics[i]) +
                           "' (ise, itae, isc, eo_sup, e2_sup, u_tv, saturated_samples, steps)");
    if (std::find(m.metrics.begin(), m.metrics.begin() + i, m.metrics[i]) != m.metrics.begin() + i)
      r.Fail(a.get(i), ctx + ": 'metrics': '" + EchoText(m.metrics[i]) + "' is listed twice");
  }
  return m;
}

WorkPrecisionSpec ReadWorkPrecision(const TomlReader& r, const toml::table& t,
                                    const LoopConfig& base, std::set<std::string>* ids) {
  WorkPrecisionSpec w;
  w.id = EntryId(r, t, "work_precision", ids);
  const std::string ctx = "work_precision '" + EchoText(w.id) + "'";
  std::vector<std::string_view> keys(ConfigKeys().begin(), ConfigKeys().end());
  for (std::string_view k : {"id", "label", "solvers", "dts", "rtols", "repeats"})
    keys.push_back(k);
  r.AllowOnly(t, keys, ctx);
  for (std::string_view k : {"dt", "from", "solver", "rtol", "atol", "roundoff_members"})
    if (t.get(k) != nullptr)
      r.Fail(t.get(k), ctx + ": '" + std::string(k) + "' is set per point by the sweep");
  w.config = base;
  SimulationOptions o;
  o.T = w.T;
  RoundoffSpec unused;
  ApplyConfig(r, t, ctx, &w.config, &o, &unused);
  w.T = o.T;
  w.label = r.String(t, "label", ctx).value_or(w.id);
  w.solvers = Strings(r, t, "solvers", ctx, false);
  w.dts = PositiveNumbers(r, t, "dts", ctx);
  w.rtols = PositiveNumbers(r, t, "rtols", ctx);
  w.repeats = r.Integer(t, "repeats", ctx).value_or(w.repeats);
  std::string error;
  if (!w.Options().IsValid(&error)) r.Fail(&t, ctx + ": " + error);
  return w;
}

void ReadFigureEntries(const TomlReader& r, const toml::table& root, const LoopConfig& base,
                       std::set<std::string>* ids, Study* s) {
  for (const toml::table* t : r.Tables(root, "trace"))
    s->traces.push_back(ReadTrace(r, *t, *s, ids));
  for (const toml::table* t : r.Tables(root, "spectrum"))
    s->spectra.push_back(ReadSpectrum(r, *t, *s, ids));
  for (const toml::table* t : r.Tables(root, "figure"))
    s->figures.push_back(ReadFigure(r, *t, *s, ids));
  for (const toml::table* t : r.Tables(root, "sweep_plot"))
    s->sweep_plots.push_back(ReadSweepPlot(r, *t, *s, ids));
  for (const toml::table* t : r.Tables(root, "matrix"))
    s->matrices.push_back(ReadMatrix(r, *t, *s, ids));
  for (const toml::table* t : r.Tables(root, "work_precision"))
    s->work_precision.push_back(ReadWorkPrecision(r, *t, base, ids));
  for (const toml::table* t : r.Tables(root, "departure_sweep"))
    s->departure_sweeps.push_back(ReadDepartureSweep(r, *t, *s, ids));
}

// The [study] table and the top-level keys.
Study ReadStudyHead(const TomlReader& r, const std::string& path) {
  const toml::table& root = r.root();
  r.AllowOnly(root,
              {"study", "defaults", "run", "derived", "convergence", "rig_run", "trace", "spectrum",
               "figure", "sweep_plot", "matrix", "work_precision", "map", "departure_sweep"},
              "top level");
  const toml::table* head = r.Table(root, "study", "top level", true);
  r.AllowOnly(*head, {"id", "title", "where", "description", "order"}, "[study]");
  Study s;
  s.path = path;
  s.id = *r.String(*head, "id", "[study]", true);
  if (!ValidId(s.id)) r.Fail(head->get("id"), "[study]: id must be letters, digits, '_' or '-'");
  s.title = r.String(*head, "title", "[study]").value_or(s.id);
  s.where = r.String(*head, "where", "[study]").value_or("");
  s.description = r.String(*head, "description", "[study]").value_or("");
  s.order = r.Integer(*head, "order", "[study]");
  return s;
}

// What every pendulum entry starts from: the paper's step, then [defaults].
struct StudyBase {
  LoopConfig config;
  SimulationOptions options;
  RoundoffSpec roundoff;
  ModelDefaults model_defaults;
};

StudyBase ReadStudyBase(const TomlReader& r, const toml::table& root) {
  StudyBase base;
  base.options.dt = 1e-3;  // the paper's step
  // [defaults] naming another model are that model's (studies/spec/model_entries.h).
  base.model_defaults = ReadModelDefaults(r, root);
  if (const toml::table* d = r.Table(root, "defaults", "top level", false);
      d != nullptr && base.model_defaults.model == nullptr) {
    std::vector<std::string_view> keys(ConfigKeys().begin(), ConfigKeys().end());
    keys.push_back("model");
    r.AllowOnly(*d, keys, "[defaults]");
    ApplyConfig(r, *d, "[defaults]", &base.config, &base.options, &base.roundoff);
  }
  return base;
}

void ReadKickSweepTarget(const TomlReader& r, const toml::table& t, const std::string& ctx,
                         StudyRun* run) {
  if (auto target = r.String(t, "kick_sweep_target", ctx)) {
    const auto k = ParseKickTarget(*target);
    if (!k)
      r.Fail(t.get("kick_sweep_target"), ctx + ": kick_sweep_target must be " +
                                             AlternativesText(kKickTargetNames) + ", not '" +
                                             EchoText(*target) + "'");
    run->kick_sweep_target = *k;
  }
}

StudyRun ReadRun(const TomlReader& r, const toml::table& t, const StudyBase& base,
                 std::set<std::string>* ids) {
  StudyRun run;
  run.id = EntryId(r, t, "run", ids);
  const std::string ctx = "run '" + EchoText(run.id) + "'";
  std::vector<std::string_view> keys(ConfigKeys().begin(), ConfigKeys().end());
  for (std::string_view k : {"id", "label", "published", "note", "kick_sweep", "kick_sweep_target",
                             "roundoff_plot", "model"})
    keys.push_back(k);
  for (auto&& [k, v] : t) {
    if (std::find(keys.begin(), keys.end(), k.str()) == keys.end())
      r.Fail(k.source(),
             ctx + ": unknown key '" + EchoText(k.str()) + "' (see docs/study_format.md)");
  }
  run.config = base.config;
  run.options = base.options;
  run.roundoff = base.roundoff;
  ApplyConfig(r, t, ctx, &run.config, &run.options, &run.roundoff);
  run.label = r.String(t, "label", ctx).value_or(run.id);
  run.note = r.String(t, "note", ctx).value_or("");
  run.kick_sweep = PositiveNumbers(r, t, "kick_sweep", ctx);
  ReadKickSweepTarget(r, t, ctx, &run);
  run.roundoff_plot = r.Bool(t, "roundoff_plot", ctx).value_or(false);
  if (run.roundoff_plot && !run.roundoff.Enabled(run.config, run.options))
    r.Fail(t.get("roundoff_plot"), ctx + ": roundoff_plot needs the run's round-off ensemble");
  if (!(run.roundoff.scale > 0)) r.Fail(&t, ctx + ": roundoff_scale must be > 0");
  if (const toml::table* pub = r.Table(t, "published", ctx, false))
    ReadPublishedTable(r, *pub, "", ctx, run.roundoff.Enabled(run.config, run.options),
                       &run.published);
  // Validate the configuration as the simulator will see it, so a bad file fails at load.
  std::string error;
  if (!run.options.IsValid(&error)) FailValidation(r, t, ctx, error);
  if (!ResolveConfig(run.config, run.options).IsValid(&error)) FailValidation(r, t, ctx, error);
  return run;
}

DerivedRow ReadDerived(const TomlReader& r, const toml::table& t, std::set<std::string>* ids) {
  DerivedRow d;
  d.id = EntryId(r, t, "derived", ids);
  const std::string ctx = "derived '" + EchoText(d.id) + "'";
  r.AllowOnly(t, {"id", "label", "ref", "formula", "args", "expr", "published", "note"}, ctx);
  d.label = r.String(t, "label", ctx).value_or(d.id);
  d.note = r.String(t, "note", ctx).value_or("");
  d.measure = ReadMeasure(r, t, ctx, true);
  if (const toml::node* p = t.get("published")) d.published = ReadPublished(r, *p, ctx);
  return d;
}

ConvergenceSpec ReadConvergence(const TomlReader& r, const toml::table& t, const StudyBase& base,
                                std::set<std::string>* ids) {
  ConvergenceSpec c;
  c.id = EntryId(r, t, "convergence", ids);
  const std::string ctx = "convergence '" + EchoText(c.id) + "'";
  std::vector<std::string_view> keys(ConfigKeys().begin(), ConfigKeys().end());
  for (std::string_view k : {"id", "label", "dts", "reference_solver", "note", "model"})
    keys.push_back(k);
  r.AllowOnly(t, keys, ctx);
  c.config = base.config;
  c.options = base.options;
  RoundoffSpec unused;
  ApplyConfig(r, t, ctx, &c.config, &c.options, &unused);
  if (t.get("roundoff") != nullptr)
    r.Fail(t.get("roundoff"), ctx + ": a ladder has no round-off ensemble");
  c.label = r.String(t, "label", ctx).value_or(c.id);
  c.note = r.String(t, "note", ctx).value_or("");
  c.reference_solver = r.String(t, "reference_solver", ctx).value_or(c.reference_solver);
  const toml::array* dts = t.get("dts") ? t.get("dts")->as_array() : nullptr;
  if (dts == nullptr || dts->size() < 1)
    r.Fail(&t, ctx + ": 'dts' must be an array of steps, e.g. [1e-3, 5e-4, 2.5e-4]");
  for (const toml::node& n : *dts) {
    const auto h = n.value<double>();
    if (!h || !std::isfinite(*h) || !(*h > 0)) r.Fail(&n, ctx + ": every step must be > 0");
    c.dts.push_back(*h);
  }
  for (double h : c.dts) {
    SimulationOptions o = c.options;
    o.dt = h;
    std::string error;
    if (!o.IsValid(&error) || !ResolveConfig(c.config, o).IsValid(&error))
      FailValidation(r, t, ctx + ": step " + ShortestNumber(h), error);
  }
  return c;
}

// A rig run's seeds and its published ISE, ITAE, ISC.
void ReadRigRunResults(const TomlReader& r, const toml::table& t, const std::string& ctx,
                       RigRunSpec* g) {
  if (const toml::node* n = t.get("seeds")) {
    const toml::array* a = n->as_array();
    if (a == nullptr || a->empty()) r.Fail(n, ctx + ": 'seeds' must be a non-empty array");
    g->seeds.clear();
    for (const toml::node& e : *a) {
      const auto v = e.value<int64_t>();
      if (!e.is_integer() || !v || *v < 0) r.Fail(&e, ctx + ": seeds are integers >= 0");
      g->seeds.push_back(static_cast<std::uint64_t>(*v));
    }
  }
  if (const toml::table* pub = r.Table(t, "published", ctx, false)) {
    for (auto&& [k, v] : *pub) {
      const std::string name(k.str());
      if (!MetricIndex(name))
        r.Fail(k.source(), ctx + ": unknown metric '" + EchoText(name) + "' (ise, itae, isc)");
      g->published[name] = ReadPublished(r, v, ctx);
    }
  }
}

RigRunSpec ReadRigRun(const TomlReader& r, const toml::table& t, std::set<std::string>* ids) {
  RigRunSpec g;
  g.id = EntryId(r, t, "rig_run", ids);
  const std::string ctx = "rig_run '" + EchoText(g.id) + "'";
  r.AllowOnly(t, {"id", "label", "scheme", "kp", "kv", "L", "seeds", "published", "note"}, ctx);
  g.label = r.String(t, "label", ctx).value_or(g.id);
  g.note = r.String(t, "note", ctx).value_or("");
  if (auto sch = r.String(t, "scheme", ctx)) {
    const auto scheme = ParseScheme(*sch);
    if (!scheme) r.Fail(t.get("scheme"), ctx + ": unknown scheme '" + EchoText(*sch) + "'");
    // A rig run is synthesised by rig-synth, whose observers are the explicit ones.
    if (*scheme == Scheme::kStaImplicit)
      r.Fail(t.get("scheme"), ctx + ": sta-implicit is not available for a synthesised rig run");
    g.scheme = *scheme;
  }
  if (auto v = r.Number(t, "kp", ctx)) g.gains.kp = *v;
  if (auto v = r.Number(t, "kv", ctx)) g.gains.kv = *v;
  if (auto v = r.Number(t, "L", ctx)) g.L = *v;
  if (!(g.gains.kp > 0 && g.gains.kv > 0 && g.L > 0))
    r.Fail(&t, ctx + ": kp, kv and L must be > 0");
  ReadRigRunResults(r, t, ctx, &g);
  return g;
}

// The entries a study is made of, in file order per kind; model entries go to their readers.
void ReadStudyEntries(const TomlReader& r, const StudyBase& base, Study* s) {
  const toml::table& root = r.root();
  const ModelDefaults& md = base.model_defaults;
  std::set<std::string> ids;
  for (const toml::table* t : r.Tables(root, "run")) {
    if (const Model* m = EntryModel(r, *t, md, "[[run]]"))
      ReadModelRun(r, *t, md, *m, &ids, s);
    else
      s->runs.push_back(ReadRun(r, *t, base, &ids));
  }
  for (const toml::table* t : r.Tables(root, "derived"))
    s->derived.push_back(ReadDerived(r, *t, &ids));
  for (const toml::table* t : r.Tables(root, "convergence")) {
    if (const Model* m = EntryModel(r, *t, md, "[[convergence]]"))
      ReadModelLadder(r, *t, md, *m, &ids, s);
    else
      s->convergence.push_back(ReadConvergence(r, *t, base, &ids));
  }
  for (const toml::table* t : r.Tables(root, "rig_run"))
    s->rig_runs.push_back(ReadRigRun(r, *t, &ids));
  ReadFigureEntries(r, root, base.config, &ids, s);
  const auto model_map = [&](const toml::table& t) {
    return EntryModel(r, t, md, "[[map]]") != nullptr;
  };
  ReadMapSpecs(r, root, base.config, base.options, base.roundoff, &ids, &s->maps, model_map);
  for (const toml::table* t : r.Tables(root, "map"))
    if (const Model* m = EntryModel(r, *t, md, "[[map]]")) ReadModelMap(r, *t, md, *m, &ids, s);
}

}  // namespace

// Shared with the [[map]] reader (studies/spec/study_config.h).
std::span<const std::string_view> StudyConfigKeys() { return ConfigKeys(); }

void ApplyStudyConfig(const TomlReader& r, const toml::table& t, std::string_view ctx,
                      LoopConfig* c, SimulationOptions* o, RoundoffSpec* ro) {
  ApplyConfig(r, t, ctx, c, o, ro);
}

std::string StudyConfigMessage(const std::string& error, std::string* key) {
  key->clear();
  for (const FieldName& f : FieldKeys())
    if (error.rfind(f.field, 0) == 0) {
      *key = f.name;
      break;
    }
  return RenameFields(error, FieldKeys());
}

std::string ReadStudyEntryId(const TomlReader& r, const toml::table& t, std::string_view kind,
                             std::set<std::string>* ids) {
  return EntryId(r, t, kind, ids);
}

// Shared with the claims loader through this declaration (verify/ depends on studies/).
Measure ReadMeasureFromToml(const TomlReader& r, const toml::table& t, std::string_view ctx,
                            bool required) {
  return ReadMeasure(r, t, ctx, required);
}

PublishedValue ReadPublishedFromToml(const TomlReader& r, const toml::node& n,
                                     std::string_view ctx) {
  return ReadPublished(r, n, ctx);
}

Study LoadStudy(const std::string& path) {
  const TomlReader r(path);
  Study s = ReadStudyHead(r, path);
  ReadStudyEntries(r, ReadStudyBase(r, r.root()), &s);
  if (s.runs.empty() && s.derived.empty() && s.convergence.empty() && s.rig_runs.empty() &&
      s.work_precision.empty() && s.maps.empty() && s.model_runs.empty() &&
      s.model_ladders.empty() && s.model_maps.empty())
    r.Fail(&r.root(),
           "the study has no [[run]], [[derived]], [[convergence]], [[rig_run]], "
           "[[work_precision]] or [[map]] entries");
  return s;
}

std::vector<Study> LoadStudies(const std::string& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw DataFileError(dir + ": not a readable folder of studies");
  // Every *.toml entry is meant as a study: one that cannot be read as a file (a loop of links,
  // a link to nothing, a FIFO that would block the read, a folder) is an error with its path,
  // not an internal error and not silently skipped.
  std::vector<std::string> files;
  fs::directory_iterator it(dir, ec), end;
  for (; !ec && it != end; it.increment(ec)) {
    const fs::path& p = it->path();
    if (p.extension() != ".toml") continue;
    std::error_code sec;
    const fs::file_status st = fs::status(p, sec);
    if (sec) {
      std::error_code lec;
      if (st.type() == fs::file_type::not_found && fs::is_symlink(fs::symlink_status(p, lec)))
        throw DataFileError(p.string() + ": a symbolic link to nothing, not a study file");
      throw DataFileError(p.string() + ": cannot read the study file: " + sec.message());
    }
    if (!fs::is_regular_file(st))
      throw DataFileError(p.string() + ": " +
                          (fs::is_directory(st) ? "a folder"
                           : fs::is_fifo(st)    ? "a FIFO"
                                                : "a special file") +
                          ", not a study file");
    files.push_back(p.string());
  }
  if (ec) throw DataFileError(dir + ": cannot list the folder of studies: " + ec.message());
  std::sort(files.begin(), files.end());
  std::vector<Study> studies;
  std::set<std::string> ids;
  for (const std::string& f : files) {
    studies.push_back(LoadStudy(f));
    if (!ids.insert(studies.back().id).second)
      throw DataFileError(f + ": study id '" + EchoText(studies.back().id) +
                          "' is used by another file");
  }
  return studies;
}

}  // namespace obsverify
