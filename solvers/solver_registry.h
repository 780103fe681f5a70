// Solvers are chosen by scheme name from a plain options struct (Drake's
// IntegratorConfig pattern). The registry knows each name and what it needs.
#pragma once

#include <span>
#include <string_view>

namespace obsverify {

struct SolverInfo {
  std::string_view name;
  bool fixed_step;       // needs --dt
  bool uses_tolerances;  // reads --rtol/--atol
  std::string_view description;
};

std::span<const SolverInfo> Solvers();
const SolverInfo* FindSolver(std::string_view name);

}  // namespace obsverify
