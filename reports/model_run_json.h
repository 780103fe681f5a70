// The JSON of a run of any registered model (solvers/systems/model_registry.h), shared by simulate
// --model and the Python module: the model, its parameters (the rows that apply to its scheme),
// the solver options, the named metrics, the invariant's fields and the statistics
// (docs/cli.md, "models and --model").
#pragma once

#include <nlohmann/json.hpp>

#include "solvers/systems/model_registry.h"

namespace obsverify::reports {

nlohmann::json ModelRunJson(const ModelConfig& config, const SimulationOptions& options,
                            const ModelRunResult& result);

}  // namespace obsverify::reports
