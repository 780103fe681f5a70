// The parameter table of the solver options (models/parameter_table.h): every
// SimulationOptions field a front end sets, one row each. A row without a flag is not on the
// command line; one without a key is not in study files.
#pragma once

#include <span>

#include "models/parameter_fields.h"
#include "models/parameter_table.h"
#include "solvers/simulation_options.h"
#include "solvers/systems/model_registry.h"

namespace obsverify {

std::span<const Parameter<SimulationOptions>> OptionParameters();

// The solver options as a table of their own (not a model): its name is "solver options", it
// has no scheme, and its make() gives SimulationOptions{} behind a TableModelConfig, so that the
// generic front ends (ApplyParameterArgs, ApplyParameterKeys, ParametersJson) serve it as they
// serve a model's configuration.
const Model& OptionsTable();

// The SimulationOptions fields that SimulationOptions::IsValid names, by the row that sets them.
std::span<const FieldRow> OptionFields();

// The options inside a configuration made by OptionsTable().make().
const SimulationOptions& OptionsOf(const ModelConfig& config);
SimulationOptions& OptionsOf(ModelConfig& config);

}  // namespace obsverify
