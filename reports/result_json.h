// JSON forms of configurations and results, shared by the subcommands.
#pragma once

#include <nlohmann/json.hpp>

#include "models/loop_config.h"
#include "solvers/simulation_options.h"
#include "solvers/simulation_result.h"

namespace obsverify::reports {

nlohmann::json ConfigJson(const LoopConfig& c, const SimulationOptions& o);
// Keys of the contract: ise, itae, isc, steps, status; plus the configuration, the solver
// statistics and, for a diverged run, diverged_at (metrics are then null, never garbage).
// The solver statistics as the keys steps, rhs_evals, rejected_steps, roots,
// sliding_intervals and jac_evals of `j`.
void AddStatisticsJson(const SolverStatistics& st, nlohmann::json* j);
nlohmann::json SimulationJson(const LoopConfig& c, const SimulationOptions& o,
                              const SimulationResult& r);

}  // namespace obsverify::reports
