#include "studies/spec/model_entries.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>

#include "models/field_message.h"
#include "studies/spec/parameter_keys.h"
#include "studies/spec/study_config.h"
#include "studies/spec/study_file.h"
#include "studies/spec/user_text.h"

namespace obsverify {
namespace {

// The solver-option keys of a model entry, beside the model's own parameter rows.
// The grid limits of a model map, as the pendulum's maps have them (docs/study_format.md).
constexpr std::size_t kMaxAxisValues = 1000;
constexpr std::size_t kMaxMapPoints = 10000;
// The steps of a ladder.
constexpr std::size_t kMaxLadderSteps = 64;

constexpr std::array<std::string_view, 7> kSolverKeys = {"solver",   "dt",   "T",   "from",
                                                         "sup_from", "rtol", "atol"};

std::string Ctx(std::string_view kind, const std::string& id) {
  return std::string(kind) + " '" + EchoText(id) + "'";
}

// Every key the entry may hold: its own, "model", the model's rows and the solver keys.
std::vector<std::string_view> AllowedKeys(const Model& model,
                                          std::initializer_list<std::string_view> own) {
  std::vector<std::string_view> keys(own);
  keys.push_back("model");
  for (const ParameterRow& row : model.parameters) keys.push_back(row.key);
  keys.insert(keys.end(), kSolverKeys.begin(), kSolverKeys.end());
  return keys;
}

void CheckKeys(const TomlReader& r, const toml::table& t, const std::string& ctx,
               const Model& model, const std::vector<std::string_view>& keys) {
  for (auto&& [k, v] : t) {
    if (std::find(keys.begin(), keys.end(), k.str()) != keys.end()) continue;
    std::string rows;
    for (const ParameterRow& row : model.parameters)
      rows += (rows.empty() ? "" : ", ") + std::string(row.key);
    r.Fail(k.source(), ctx + ": unknown key '" + EchoText(k.str()) + "' (model '" +
                           std::string(model.name) + "' has " + rows +
                           "; see docs/study_format.md)");
  }
}

// The keys present in `t`, on top of (config, options).
void ApplyModelKeys(const TomlReader& r, const toml::table& t, const std::string& ctx,
                    ModelConfig* c, SimulationOptions* o) {
  ApplyParameterKeys(r, t, ctx, c);
  if (auto s = r.String(t, "solver", ctx)) o->solver = *s;
  if (auto v = r.Number(t, "dt", ctx)) o->dt = *v;
  if (auto v = r.Number(t, "T", ctx)) o->T = *v;
  if (auto v = r.Number(t, "from", ctx)) o->t_from = *v;
  if (auto v = r.Number(t, "sup_from", ctx)) o->sup_from = *v;
  if (auto v = r.Number(t, "rtol", ctx)) o->rtol = *v;
  if (auto v = r.Number(t, "atol", ctx)) o->atol = *v;
}

// The configuration and options an entry starts from: the model's defaults, then [defaults].
std::unique_ptr<ModelConfig> StartConfig(const TomlReader& r, const ModelDefaults& d,
                                         const Model& model, SimulationOptions* o) {
  std::unique_ptr<ModelConfig> c = model.make();
  o->dt = 1e-3;
  if (d.model == &model && d.table != nullptr)
    ApplyModelKeys(r, *d.table, "[defaults]", c.get(), o);
  return c;
}

// Refuses an invalid configuration at the line of the key the message is about.
void Validate(const TomlReader& r, const toml::table& t, const std::string& ctx,
              const ModelConfig& c, const SimulationOptions& o) {
  std::string error;
  if (!o.IsValid(&error)) {
    std::string key;
    const std::string message = StudyConfigMessage(error, &key);
    const toml::node* at = key.empty() ? nullptr : t.get(key);
    r.Fail(at != nullptr ? at : &t, ctx + ": " + message);
  }
  if (!c.IsValid(&error)) {
    const toml::node* at = &t;
    for (const ParameterRow& row : c.model().parameters)
      if (error.rfind(std::string(row.name) + " ", 0) == 0 ||
          error.rfind(std::string(row.name) + ":", 0) == 0)
        if (const toml::node* n = t.get(row.key)) at = n;
    r.Fail(at, ctx + ": " + error);
  }
  error = MissingSolverCapability(c.model(), o);
  if (!error.empty()) {
    const toml::node* at = t.get("solver");
    r.Fail(at != nullptr ? at : &t, ctx + ": " + error);
  }
}

// published = { x_pp = "0.0300", zero_step = { median = "34" } } -> "x_pp", "zero_step.median".
void ReadPublishedMetrics(const TomlReader& r, const toml::table& t, const std::string& prefix,
                          const std::string& ctx, const Model& model, bool ensemble,
                          std::map<std::string, PublishedValue>* out) {
  for (auto&& [k, v] : t) {
    const std::string name = prefix + std::string(k.str());
    if (const toml::table* sub = v.as_table()) {
      ReadPublishedMetrics(r, *sub, name + ".", ctx, model, ensemble, out);
      continue;
    }
    if (!IsModelRunMetric(model, name, ensemble))
      r.Fail(k.source(),
             ctx + ": unknown metric '" + EchoText(name) + "' (model '" + std::string(model.name) +
                 "' has " + ModelMetricNames(model) +
                 (ensemble ? "; with .min, .median, .max, .spread of the ensemble)" : ")"));
    (*out)[name] = ReadPublishedFromToml(r, v, ctx);
  }
}

std::string EntryIdOf(const TomlReader& r, const toml::table& t, std::string_view kind,
                      std::set<std::string>* ids) {
  return ReadStudyEntryId(r, t, kind, ids);
}

int MetricIndexOrFail(const TomlReader& r, const toml::table& t, const std::string& ctx,
                      const Model& model) {
  const std::string name = *r.String(t, "metric", ctx, true);
  const int m = model.MetricIndex(name);
  if (m < 0)
    r.Fail(t.get("metric"), ctx + ": unknown metric '" + EchoText(name) + "' (model '" +
                                std::string(model.name) + "' has " + ModelMetricNames(model) + ")");
  return m;
}

ModelMapAxis ReadAxis(const TomlReader& r, const toml::table& t, std::string_view key,
                      const std::string& ctx, const Model& model) {
  const toml::table* a = r.Table(t, key, ctx, true);
  const std::string actx = ctx + ": " + std::string(key);
  r.AllowOnly(*a, {"key", "values"}, actx);
  ModelMapAxis axis;
  const std::string name = *r.String(*a, "key", actx, true);
  std::string error;
  if (!ResolveModelMapAxis(model, name, &axis, &error)) r.Fail(a->get("key"), actx + ": " + error);
  const toml::node* n = a->get("values");
  const toml::array* values = n != nullptr ? n->as_array() : nullptr;
  if (values == nullptr || values->empty() || values->size() > kMaxAxisValues)
    r.Fail(n != nullptr ? n : a, actx + ": 'values' must be an array of 1 to " +
                                     std::to_string(kMaxAxisValues) + " numbers");
  for (const toml::node& e : *values) {
    const auto v = e.value<double>();
    if (!(e.is_integer() || e.is_floating_point()) || !v || !std::isfinite(*v))
      r.Fail(&e, actx + ": every value must be a finite number");
    axis.values.push_back(*v);
  }
  return axis;
}

}  // namespace

bool IsModelRunMetric(const Model& model, std::string_view name, bool has_ensemble) {
  if (model.MetricIndex(name) >= 0) return true;
  const auto dot = name.find('.');
  if (!has_ensemble || dot == std::string_view::npos) return false;
  const std::string_view stat = name.substr(dot + 1);
  return model.MetricIndex(name.substr(0, dot)) >= 0 &&
         (stat == "min" || stat == "median" || stat == "max" || stat == "spread");
}

std::string ModelMetricNames(const Model& model) {
  std::string names;
  for (const MetricInfo& m : model.metrics)
    names += (names.empty() ? "" : ", ") + std::string(m.name);
  return names;
}

ModelDefaults ReadModelDefaults(const TomlReader& r, const toml::table& root) {
  ModelDefaults d;
  const toml::table* t = r.Table(root, "defaults", "top level", false);
  if (t == nullptr) return d;
  d.model = EntryModel(r, *t, d, "[defaults]");
  if (d.model != nullptr) {
    d.table = t;
    CheckKeys(r, *t, "[defaults]", *d.model, AllowedKeys(*d.model, {}));
  }
  return d;
}

const Model* EntryModel(const TomlReader& r, const toml::table& t, const ModelDefaults& d,
                        std::string_view ctx) {
  const std::optional<std::string> name = r.String(t, "model", ctx);
  if (!name) return d.model;
  if (*name == "pendulum") return nullptr;
  if (IsModelFilePath(*name)) {
    // A model file's path is the study file's neighbour, as a claims file's studies are its.
    std::string error;
    const std::string dir = std::filesystem::path(r.path()).parent_path().string();
    const Model* file_model = ResolveModel(*name, dir, &error);
    // The loader refuses a row named like a solver option or like `model`
    // (solvers/systems/file_model.cc).
    if (file_model == nullptr) r.Fail(t.get("model"), std::string(ctx) + ": model: " + error);
    return file_model;
  }
  const Model* m = FindModel(*name);
  if (m == nullptr || m->make == nullptr) {
    // The pendulum is always a study file's model, registered or not.
    const std::string names = ModelNames();
    const bool listed = FindModel("pendulum") != nullptr;
    r.Fail(t.get("model"), std::string(ctx) + ": unknown model '" + EchoText(*name) + "' (" +
                               (listed          ? ""
                                : names.empty() ? "pendulum"
                                                : "pendulum, ") +
                               names + ")");
  }
  return m;
}

void ReadModelRun(const TomlReader& r, const toml::table& t, const ModelDefaults& d,
                  const Model& model, std::set<std::string>* ids, Study* s) {
  ModelRunSpec run;
  run.id = EntryIdOf(r, t, "run", ids);
  const std::string ctx = Ctx("run", run.id);
  CheckKeys(r, t, ctx, model,
            AllowedKeys(model, {"id", "label", "published", "note", "roundoff", "roundoff_scale"}));
  std::unique_ptr<ModelConfig> c = StartConfig(r, d, model, &run.options);
  ApplyModelKeys(r, t, ctx, c.get(), &run.options);
  Validate(r, t, ctx, *c, run.options);
  run.config = std::move(c);
  run.label = r.String(t, "label", ctx).value_or(run.id);
  run.note = r.String(t, "note", ctx).value_or("");
  run.roundoff = r.Bool(t, "roundoff", ctx).value_or(false);
  if (auto v = r.Number(t, "roundoff_scale", ctx)) run.roundoff_options.scale = *v;
  std::string error;
  if (!run.roundoff_options.IsValid(&error)) r.Fail(t.get("roundoff_scale"), ctx + ": " + error);
  if (const toml::table* pub = r.Table(t, "published", ctx, false))
    ReadPublishedMetrics(r, *pub, "", ctx, model, run.roundoff, &run.published);
  s->model_runs.push_back(std::move(run));
}

void ReadModelLadder(const TomlReader& r, const toml::table& t, const ModelDefaults& d,
                     const Model& model, std::set<std::string>* ids, Study* s) {
  ModelLadderSpec l;
  l.id = EntryIdOf(r, t, "convergence", ids);
  const std::string ctx = Ctx("convergence", l.id);
  CheckKeys(r, t, ctx, model, AllowedKeys(model, {"id", "label", "dts", "note"}));
  if (t.get("dt") != nullptr) r.Fail(t.get("dt"), ctx + ": 'dt' is set per step by 'dts'");
  std::unique_ptr<ModelConfig> c = StartConfig(r, d, model, &l.options);
  ApplyModelKeys(r, t, ctx, c.get(), &l.options);
  l.label = r.String(t, "label", ctx).value_or(l.id);
  l.note = r.String(t, "note", ctx).value_or("");
  const toml::node* n = t.get("dts");
  const toml::array* dts = n != nullptr ? n->as_array() : nullptr;
  if (dts == nullptr || dts->size() < 2 || dts->size() > kMaxLadderSteps)
    r.Fail(n != nullptr ? n : &t,
           ctx + ": 'dts' must be an array of 2 to " + std::to_string(kMaxLadderSteps) + " steps");
  for (const toml::node& e : *dts) {
    const auto h = e.value<double>();
    if (!(e.is_integer() || e.is_floating_point()) || !h || !std::isfinite(*h) || !(*h > 0))
      r.Fail(&e, ctx + ": every step must be > 0");
    l.dts.push_back(*h);
    SimulationOptions o = l.options;
    o.dt = *h;
    Validate(r, t, ctx + ": step " + ShortestNumber(*h), *c, o);
  }
  l.config = std::move(c);
  s->model_ladders.push_back(std::move(l));
}

void ReadModelMap(const TomlReader& r, const toml::table& t, const ModelDefaults& d,
                  const Model& model, std::set<std::string>* ids, Study* s) {
  ModelMapSpec m;
  m.id = EntryIdOf(r, t, "map", ids);
  m.line = t.source().begin.line;
  const std::string ctx = Ctx("map", m.id);
  CheckKeys(r, t, ctx, model,
            AllowedKeys(model, {"id", "label", "x", "y", "metric", "divide_by_axes", "section",
                                "description", "xlabel", "ylabel"}));
  std::unique_ptr<ModelConfig> c = StartConfig(r, d, model, &m.options.options);
  ApplyModelKeys(r, t, ctx, c.get(), &m.options.options);
  m.options.x = ReadAxis(r, t, "x", ctx, model);
  m.options.y = ReadAxis(r, t, "y", ctx, model);
  if (m.options.x.values.size() * m.options.y.values.size() > kMaxMapPoints)
    r.Fail(&t, ctx + ": more than " + std::to_string(kMaxMapPoints) + " points");
  m.options.metric = MetricIndexOrFail(r, t, ctx, model);
  m.options.divide_by_axes = r.Bool(t, "divide_by_axes", ctx).value_or(false);
  m.options.config = std::move(c);
  m.label = r.String(t, "label", ctx).value_or(m.id);
  m.section = r.String(t, "section", ctx).value_or("");
  m.description = r.String(t, "description", ctx).value_or("");
  m.xlabel = r.String(t, "xlabel", ctx).value_or(m.options.x.key);
  m.ylabel = r.String(t, "ylabel", ctx).value_or(m.options.y.key);
  std::string error;
  if (!m.options.IsValid(&error)) r.Fail(&t, ctx + ": " + error);
  s->model_maps.push_back(std::move(m));
}

}  // namespace obsverify
