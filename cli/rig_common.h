// Helpers shared by the rig-log commands (rig-synth, identify, replay).
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "replay/rig_log.h"
#include "reports/study_json.h"
#include "solvers/simulation_result.h"

namespace obsverify::cli {

using reports::NumberOrNull;
// A finite number, or null (also when absent).
nlohmann::json Optional(const std::optional<double>& x);

// The log at `path`; a malformed log is bad input (UsageError).
RigLog ReadLogOrThrow(const std::string& path);

// The log's ISE, ITAE, ISC, or nulls when it has no reference.
void PutLogMetrics(const std::optional<Metrics>& m, nlohmann::json* j);

}  // namespace obsverify::cli
