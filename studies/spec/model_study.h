// The entries of a study file on a registered model other than the pendulum
// (docs/study_format.md, "Studies on any model"): runs, step ladders and maps that name
// `model = "<name>"` (themselves or through [defaults]). They sit beside the pendulum's
// entries of the same study (studies/spec/study.h) and are read by
// studies/spec/model_entries.cc; the pendulum's entries are untouched by them.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "solvers/simulation_options.h"
#include "solvers/systems/model_registry.h"
#include "studies/model_map.h"
#include "studies/model_roundoff.h"
#include "studies/spec/published_value.h"

namespace obsverify {

// A [[run]] of a model: the configuration behind the model's interface, the solver options,
// and what the file publishes for it ("x_pp", "zero_step", "x_pp.median", ...).
struct ModelRunSpec {
  std::string id;
  std::string label;
  std::shared_ptr<const ModelConfig> config;
  SimulationOptions options;
  bool roundoff = false;  // `roundoff = true`: the run's round-off ensemble (model_roundoff.h)
  ModelRoundoffOptions roundoff_options;
  std::map<std::string, PublishedValue> published;
  std::string note;
};

// A [[convergence]] of a model: the run at each step of `dts`, and the observed order of every
// metric between neighbouring steps, log(m(h1) / m(h2)) / log(h1 / h2).
struct ModelLadderSpec {
  std::string id;
  std::string label;
  std::shared_ptr<const ModelConfig> config;
  SimulationOptions options;  // dt set per step
  std::vector<double> dts;
  std::string note;
};

// A [[map]] of a model.
struct ModelMapSpec {
  std::string id;
  std::string label;
  ModelMapOptions options;
  std::string section, description, xlabel, ylabel;
  int line = 0;
};

// Metric names a model run can be asked for: the model's metrics, and with an ensemble each
// metric's ".min", ".median", ".max" and ".spread".
bool IsModelRunMetric(const Model& model, std::string_view name, bool has_ensemble);
// "x_pp, zero_step, x_sup" for messages.
std::string ModelMetricNames(const Model& model);

}  // namespace obsverify
