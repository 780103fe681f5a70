// The parameter table of the paper's closed loop (models/parameter_table.h): every LoopConfig
// field a front end sets, one row each. The command line, study files, map axes, result JSON,
// the Python keywords and docs/parameters.md are generated from it.
#pragma once

#include <span>

#include "models/loop_config.h"
#include "models/parameter_fields.h"
#include "models/parameter_table.h"

namespace obsverify {

std::span<const Parameter<LoopConfig>> LoopParameters();

// The row named `name` (or with that key or flag) of LoopParameters(), or null.
const Parameter<LoopConfig>* FindLoopParameter(std::string_view name);

// The LoopConfig fields that LoopConfig::IsValid names, by the row that sets them; the
// boundary layer's h is the solver options' step (row "dt").
std::span<const FieldRow> LoopFields();

}  // namespace obsverify
