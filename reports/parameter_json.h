// Result JSON as a front end of the parameter table (models/parameter_table.h).
#pragma once

#include <nlohmann/json.hpp>

#include "solvers/systems/model_registry.h"

namespace obsverify::reports {

// Every row of the config's model that applies to its scheme, by row.name: numbers as
// numbers (null when not finite), integers as integers, booleans as booleans, pairs as
// two-element arrays, choices as strings.
nlohmann::json ParametersJson(const ModelConfig& config);

}  // namespace obsverify::reports
