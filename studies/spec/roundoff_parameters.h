// The parameter table of a study run's round-off ensemble (RoundoffSpec, studies/spec/study.h):
// study-file keys only, next to the model's and the solver options' rows.
#pragma once

#include <span>

#include "models/parameter_table.h"
#include "solvers/systems/model_registry.h"
#include "studies/spec/study.h"

namespace obsverify {

std::span<const Parameter<RoundoffSpec>> RoundoffParameters();

// The round-off keys as a table of their own, for the generic front ends (as OptionsTable()).
const Model& RoundoffTable();
const RoundoffSpec& RoundoffOf(const ModelConfig& config);
RoundoffSpec& RoundoffOf(ModelConfig& config);

}  // namespace obsverify
