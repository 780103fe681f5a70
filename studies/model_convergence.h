// Step convergence of one configuration of any registered model (solvers/systems/model_registry.h):
// the ladder of studies/convergence.h applied to every named metric of the model, with the
// observed order, Richardson extrapolate and GCI from the three finest steps, and the
// difference of each metric to a run of a reference solver. The pendulum's own ladder
// (studies/convergence.h) is unchanged.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "solvers/systems/model_registry.h"
#include "studies/convergence.h"

namespace obsverify {

struct ModelConvergenceOptions {
  std::vector<double> dts;                     // coarsest first, strictly decreasing
  std::string reference_solver = "cvode-bdf";  // empty: no reference
  double safety_factor = 1.25;
  int threads = 0;
};

struct ModelConvergenceRow {
  double h = 0;
  ModelRunResult result;
  // Per metric (Model::metrics): f(h_i) - f(h_{i-1}), p from this row and the two coarser
  // ones, and f(h_i) - f_ref (an absolute difference: a metric may be 0 on the reference).
  std::vector<std::optional<double>> change, order, reference_difference;
};

struct ModelConvergenceReport {
  const Model* model = nullptr;
  std::unique_ptr<ModelConfig> config;
  SimulationOptions options;  // dt unused
  std::vector<ModelConvergenceRow> rows;
  std::vector<MetricConvergence> metrics;  // parallel to Model::metrics
  std::string reference_solver;
  bool reference_available = false;
  std::string reference_note;
  ModelRunResult reference;
};

// The ladder's checks of ValidateConvergence, then the model's own for each step
// (ModelConfig::IsValid, FitsOptions); messages name the field.
bool ValidateModelConvergence(const ModelConfig& config, const SimulationOptions& base,
                              const ModelConvergenceOptions& options, std::string* error);

// Precondition: ValidateModelConvergence. The reference runs at the finest ladder step (a
// model whose scheme depends on the step, the relay's boundary layer, keeps that step's
// right-hand side), at a quarter of it for a fixed-step reference solver.
ModelConvergenceReport RunModelConvergence(const ModelConfig& config, const SimulationOptions& base,
                                           const ModelConvergenceOptions& options);

}  // namespace obsverify
