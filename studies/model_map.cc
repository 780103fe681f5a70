#include "studies/model_map.h"

#include <fmt/format.h>

#include <cmath>

#include "models/field_message.h"
#include "studies/distributed_for.h"
#include "studies/model_codec.h"

namespace obsverify {
namespace {

void SetAxis(const ModelMapAxis& a, double v, ModelConfig* c, SimulationOptions* o) {
  if (a.row < 0) {
    o->dt = v;
  } else {
    c->SetReal(a.row, v);
  }
}

}  // namespace

bool ResolveModelMapAxis(const Model& model, std::string_view key, ModelMapAxis* axis,
                         std::string* error) {
  axis->key = std::string(key);
  if (key == "dt") {
    axis->row = -1;
    return true;
  }
  const int row = model.ParameterIndex(key);
  if (row >= 0 && model.parameters[row].axis &&
      model.parameters[row].type == ParameterType::kReal) {
    axis->row = row;
    axis->key = std::string(model.parameters[row].key);
    return true;
  }
  std::string axes = "dt";
  for (const ParameterRow& r : model.parameters)
    if (r.axis && r.type == ParameterType::kReal) axes += ", " + std::string(r.key);
  *error = fmt::format("'{}' is not an axis of model '{}' ({})", key, model.name, axes);
  return false;
}

bool ModelMapOptions::IsValid(std::string* error) const {
  if (config == nullptr) {
    *error = "a model map needs a model";
    return false;
  }
  if (x.values.empty() || y.values.empty()) {
    *error = "both axes need values";
    return false;
  }
  if (x.key == y.key) {
    *error = "the axes must differ";
    return false;
  }
  const Model& model = config->model();
  if (metric < 0 || metric >= static_cast<int>(model.metrics.size())) {
    *error = "no such metric";
    return false;
  }
  for (std::size_t iy = 0; iy < y.values.size(); ++iy)
    for (std::size_t ix = 0; ix < x.values.size(); ++ix) {
      const ModelMapRun p = ModelMapPoint(*this, ix, iy);
      std::string why;
      if (!p.options.IsValid(&why) || !p.config->IsValid(&why)) {
        *error = fmt::format("point {} = {}, {} = {}: {}", x.key, ShortestNumber(x.values[ix]),
                             y.key, ShortestNumber(y.values[iy]), why);
        return false;
      }
    }
  return true;
}

std::string ModelMapAxisName(const Model& model, const ModelMapAxis& axis) {
  return axis.row < 0 ? std::string("dt") : std::string(model.parameters[axis.row].name);
}

std::string ModelMapValueName(const ModelMapOptions& o) {
  const Model& model = o.config->model();
  const std::string metric(model.metrics[o.metric].name);
  if (!o.divide_by_axes) return metric;
  return metric + "/(" + ModelMapAxisName(model, o.x) + "*" + ModelMapAxisName(model, o.y) + ")";
}

ModelMapRun ModelMapPoint(const ModelMapOptions& o, std::size_t ix, std::size_t iy) {
  ModelMapRun p{o.config->Clone(), o.options};
  SetAxis(o.x, o.x.values[ix], p.config.get(), &p.options);
  SetAxis(o.y, o.y.values[iy], p.config.get(), &p.options);
  return p;
}

WorkCount ModelMapWork(const ModelMapOptions& o) {
  WorkCount w;
  for (std::size_t iy = 0; iy < o.y.values.size(); ++iy)
    for (std::size_t ix = 0; ix < o.x.values.size(); ++ix) {
      SimulationOptions opt = o.options;
      if (o.x.row < 0) opt.dt = o.x.values[ix];
      if (o.y.row < 0) opt.dt = o.y.values[iy];
      w.Add(1, opt);
    }
  return w;
}

MapPoint ModelMapValue(const ModelMapOptions& o, std::size_t ix, std::size_t iy,
                       const ModelRunResult& run) {
  MapPoint p;
  p.x = o.x.values[ix];
  p.y = o.y.values[iy];
  if (!run.ok()) {
    p.reason = run.message;
    return p;
  }
  const double m = o.metric < static_cast<int>(run.metrics.size()) ? run.metrics[o.metric] : NAN;
  if (std::isnan(m)) {
    p.reason = "the metric is undefined for this run";
    return p;
  }
  p.ok = true;
  p.reason.clear();
  p.exact = o.divide_by_axes ? m / (p.x * p.y) : m;
  return p;
}

MapResult RunModelMap(const ModelMapOptions& o, int threads,
                      const std::function<void(long)>& on_done, const std::atomic<bool>* stop) {
  MapResult r;
  r.xs = o.x.values;
  r.ys = o.y.values;
  const std::size_t nx = r.xs.size(), n = nx * r.ys.size();
  std::vector<ModelRunResult> runs;
  DistributedFor(
      static_cast<long>(n), threads, runs,
      [&](long i) {
        const ModelMapRun p =
            ModelMapPoint(o, static_cast<std::size_t>(i) % nx, static_cast<std::size_t>(i) / nx);
        return p.config->Simulate(p.options);
      },
      on_done, stop);
  for (std::size_t i = 0; i < n; ++i) {
    r.points.push_back(ModelMapValue(o, i % nx, i / nx, runs[i]));
    r.failed += !r.points.back().ok;
  }
  r.simulations = static_cast<long>(n);
  r.ran = true;
  r.reason.clear();
  return r;
}

}  // namespace obsverify
