// The exact identity of one simulation: every field of its configuration and options, doubles
// bit for bit (so that an unset NaN equals an unset NaN). Simulate() is a pure function of
// these, so two runs with equal keys give bit-identical results, and one of them can stand in
// for the other.
#pragma once

#include <string>

#include "models/loop_config.h"
#include "solvers/simulation_options.h"

namespace obsverify {

std::string RunKey(const LoopConfig& config, const SimulationOptions& options);

}  // namespace obsverify
