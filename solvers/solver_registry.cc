#include "solvers/solver_registry.h"

#include <array>

namespace obsverify {
namespace {

constexpr std::array kSolvers{
    SolverInfo{"euler", true, "explicit Euler on the whole loop, the paper's scheme (DESIGN §2)"},
};

}  // namespace

std::span<const SolverInfo> Solvers() { return kSolvers; }

const SolverInfo* FindSolver(std::string_view name) {
  for (const SolverInfo& s : kSolvers)
    if (s.name == name) return &s;
  return nullptr;
}

}  // namespace obsverify
