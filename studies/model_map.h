// Maps of any registered model (docs/study_format.md, "Maps of a model"): one named metric of
// the model over a grid of two of its parameter rows that may be axes (ParameterRow::axis), or
// of one such row and the step dt. Each point is one run; every run is an independent job of
// DistributedFor (threads, and the ranks of an MPI run), each writing its own slot, so the map
// does not depend on the thread or rank count. The result is a MapResult (studies/map.h) with
// the exact runs only: an ensemble per point is the pendulum's map (studies/map.h).
#pragma once

#include <atomic>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "solvers/systems/model_registry.h"
#include "studies/map.h"
#include "studies/work_limits.h"

namespace obsverify {

struct ModelMapAxis {
  std::string key;  // a row's key, or "dt"
  int row = -1;     // index into Model::parameters; -1 for dt
  std::vector<double> values;
};

struct ModelMapOptions {
  std::shared_ptr<const ModelConfig> config;  // every other parameter
  SimulationOptions options;
  ModelMapAxis x, y;
  int metric = 0;  // index into Model::metrics
  // The value shown is metric / (x y) instead of the metric: a law m = c x y reads as c.
  bool divide_by_axes = false;
  // The axes name rows that may be axes (or dt), and every point validates.
  bool IsValid(std::string* error) const;
};

// The axis `key` of `model`: a row with axis = true, or "dt"; false with the reason otherwise.
bool ResolveModelMapAxis(const Model& model, std::string_view key, ModelMapAxis* axis,
                         std::string* error);

// The name of an axis in CSV and JSON columns: its row's name ("t_from" for the key "from"), or
// "dt".
std::string ModelMapAxisName(const Model& model, const ModelMapAxis& axis);

// The name of the value a map shows: the metric's ("x_pp"), or with divide_by_axes
// "x_pp/(k*dt)" from the axes' names.
std::string ModelMapValueName(const ModelMapOptions& o);

// The run at point (ix, iy).
struct ModelMapRun {
  std::unique_ptr<ModelConfig> config;
  SimulationOptions options;
};
ModelMapRun ModelMapPoint(const ModelMapOptions& o, std::size_t ix, std::size_t iy);

// One simulation per point.
WorkCount ModelMapWork(const ModelMapOptions& o);

// The value of a finished point (the metric, or metric / (x y)); MapPoint::ok false with the
// reason when the run failed or the metric is undefined.
MapPoint ModelMapValue(const ModelMapOptions& o, std::size_t ix, std::size_t iy,
                       const ModelRunResult& run);

// Runs every point (DistributedFor); `on_done` is called once per finished point.
MapResult RunModelMap(const ModelMapOptions& o, int threads,
                      const std::function<void(long)>& on_done = {},
                      const std::atomic<bool>* stop = nullptr);

}  // namespace obsverify
