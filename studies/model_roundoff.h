// Round-off ensembles of any registered model (solvers/systems/model_registry.h; docs/model.md,
// "Round-off ensembles of a model"). Each member is the run with one kickable state moved at
// t = 0 by delta = +-m, m from one unit of round-off (eps max(|value|, scale)) to 1e-12: through
// the state's initial-value row where the model has one ("x0" or "x_0" for state "x"), else as
// a kick at t = 0 (ModelConfig::SetKick). A model with arithmetic realisations as a row (a model
// file's `realisation`: capabilities.realisations and a choice row of that name) also gets one
// unkicked member per realisation other than the default; the pendulum's realisations are its
// own ensemble's (studies/roundoff.h). The list is a fixed function of the model and the options,
// so results do not depend on the thread count; the figures are classified by AnalyseFigure.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "solvers/systems/model_registry.h"
#include "studies/roundoff.h"

namespace obsverify {

struct ModelRoundoffOptions {
  std::vector<double> magnitudes{0, 1e-15, 1e-14, 1e-13, 1e-12};  // 0: one unit of round-off
  double scale = 1.0;  // the unit of a one-ulp kick, eps max(|value|, scale)
  bool IsValid(std::string* error) const;
};

struct ModelRoundoffMember {
  int state = 0;    // index into Model::states
  double size = 0;  // 0: one unit of round-off
  double sign = 1;  // +1 or -1
  // Non-empty: an unkicked run in this word of the "realisation" row instead ("fma").
  std::string realisation;
  std::string Label(const Model& model) const;  // "x+1ulp", "x-1e-13", "fma"
  // The configuration of this member: `base` with the state moved at t = 0, or in the
  // realisation.
  std::unique_ptr<ModelConfig> Apply(const ModelConfig& base, double scale) const;
};

// For every kickable state, every magnitude with both signs (+ then -); then the realisation
// members, if the model has them. `note` receives what the ensemble leaves out for this model
// (no arithmetic realisations), or "".
std::vector<ModelRoundoffMember> ModelRoundoffMembers(const Model& model,
                                                      const ModelRoundoffOptions& o,
                                                      std::string* note = nullptr);

// The statistics of one metric over an ensemble.
struct ModelMetricSpread {
  double exact = 0;
  double min = 0, median = 0, max = 0;
  double spread = 0;  // (max - min) / |median|, 0 when the median is 0 and max == min
  FigureAnalysis analysis;
};

struct ModelEnsembleSummary {
  int members = 0;
  int failed = 0;
  std::vector<std::optional<ModelMetricSpread>> metrics;  // parallel to Model::metrics
  bool sensitive = false;  // some metric's class is not robust, or a member failed
};

ModelEnsembleSummary SummariseModelEnsemble(const Model& model, const ModelRunResult& exact,
                                            const std::vector<ModelRunResult>& members);

// The named statistic of a metric's spread: "min", "median", "max", "spread"; nullopt else.
std::optional<double> SpreadStat(const ModelMetricSpread& s, std::string_view stat);

}  // namespace obsverify
