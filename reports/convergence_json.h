// JSON of a step-convergence report: rows, observed_order, richardson, gci, reference.
#pragma once

#include <nlohmann/json.hpp>

#include "studies/convergence.h"

namespace obsverify::reports {

nlohmann::json ConvergenceJson(const ConvergenceReport& r);
std::string ConvergenceText(const ConvergenceReport& r);

}  // namespace obsverify::reports
