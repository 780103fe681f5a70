// Work-precision of one configuration of any registered model (solvers/systems/model_registry.h): a
// list of setups (a solver with its step or tolerance), each run up to `repeats` times for its
// median wall time, with its solver statistics and the absolute error of every named metric
// against a reference run. The pendulum's own sweep (studies/work_precision.h) is unchanged.
#pragma once

#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "solvers/simulation_options.h"
#include "solvers/systems/model_registry.h"

namespace obsverify {

struct ModelWorkSetup {
  std::string solver;
  // The step: of a fixed-step solver its grid, of an adaptive one the step the model's
  // right-hand side may depend on (the relay's boundary layer phi = nu h); NaN: none.
  double dt = std::numeric_limits<double>::quiet_NaN();
  // Adaptive solvers; NaN elsewhere (sampled keeps the base rtol of its plant solver).
  double rtol = std::numeric_limits<double>::quiet_NaN();
};

struct ModelWorkPrecisionOptions {
  std::vector<ModelWorkSetup> setups;
  double atol_per_rtol = 1e-2;  // atol = rtol * this
  int repeats = 3;              // timing: median over up to this many runs of a setup
  // A setup is run again only while its runs so far took less than this (s): its figures are
  // deterministic, only its time is noisy.
  double repeat_budget_seconds = 1.0;
  // Empty: the finest setup (the smallest step of a fixed-step setup, else the smallest rtol)
  // is the reference, and its own errors are 0.
  std::string reference_solver = "cvode-bdf";
  double reference_rtol = 1e-11;
  // The reference's step: of an adaptive reference the model's step, of a fixed-step one its
  // grid. NaN: the smallest step of the setups (a quarter of it for a fixed-step reference).
  double reference_dt = std::numeric_limits<double>::quiet_NaN();
};

struct ModelWorkPoint {
  ModelWorkSetup setup;
  ModelRunResult result;
  std::vector<double> error;  // |metric - reference|, parallel to Model::metrics; NaN: undefined
  double median_seconds = 0;
  int timed_runs = 0;
};

struct ModelWorkPrecisionResult {
  const Model* model = nullptr;
  std::unique_ptr<ModelConfig> config;
  SimulationOptions base;
  std::string reference;  // how the reference was computed
  ModelRunResult reference_result;
  std::vector<ModelWorkPoint> points;
};

// The sweep's own checks, then the model's for every setup and the reference (IsValid,
// FitsOptions); messages name the field ("ModelWorkPrecisionOptions::repeats",
// "SimulationOptions::dt").
bool ValidateModelWorkPrecision(const ModelConfig& config, const SimulationOptions& base,
                                const ModelWorkPrecisionOptions& options, std::string* error);

// The run of `setup` under `base` (its T, window and limits).
SimulationOptions SetupOptions(const SimulationOptions& base, const ModelWorkSetup& setup,
                               double atol_per_rtol);

// Precondition: ValidateModelWorkPrecision. Runs sequentially: the timings of concurrent runs
// on a shared machine would be noise. Unless the reference ends ok, no setup is run.
ModelWorkPrecisionResult RunModelWorkPrecision(const ModelConfig& config,
                                               const SimulationOptions& base,
                                               const ModelWorkPrecisionOptions& options);

}  // namespace obsverify
