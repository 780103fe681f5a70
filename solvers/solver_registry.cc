#include "solvers/solver_registry.h"

#include <array>
#include <cstdlib>

namespace obsverify {
namespace {

using K = SolverKind;

// Registry order is the listing order (CLI help, reports, the solver test suite).
constexpr std::array kSolvers{
    SolverInfo{"euler", SolverId::kEuler, K::kFixedStep, true, false, false, true,
               "explicit Euler on the whole loop, the paper's scheme (docs/model.md §2)"},
    SolverInfo{"odeint-euler", SolverId::kOdeintEuler, K::kFixedStep, true, false, false, false,
               "Boost.Odeint euler stepper, same grid and metrics"},
    SolverInfo{"rk4", SolverId::kRk4, K::kFixedStep, true, false, false, true,
               "Boost.Odeint classical Runge-Kutta 4, same grid and metrics"},
    SolverInfo{"dopri5", SolverId::kDopri5, K::kAdaptive, false, true, true, false,
               "Boost.Odeint Dormand-Prince 5(4), adaptive; metrics as quadrature states"},
    SolverInfo{"cash-karp54", SolverId::kCashKarp54, K::kAdaptive, false, true, true, false,
               "Boost.Odeint Cash-Karp 5(4), adaptive; metrics as quadrature states"},
    SolverInfo{"rosenbrock4", SolverId::kRosenbrock4, K::kAdaptive, false, true, false, false,
               "Boost.Odeint Rosenbrock 4(3), adaptive, analytic Jacobian of the loop"},
    SolverInfo{"cvode-bdf", SolverId::kCvodeBdf, K::kAdaptive, false, true, true, false,
               "SUNDIALS CVODES BDF reference: quadrature metrics, event location, sliding"},
    SolverInfo{"cvode-adams", SolverId::kCvodeAdams, K::kAdaptive, false, true, true, false,
               "SUNDIALS CVODES Adams reference: quadrature metrics, event location, sliding"},
    SolverInfo{"sampled", SolverId::kSampled, K::kSampled, true, true, false, false,
               "sampled-data: observer and controller by Euler at --dt with u held, plant by "
               "--plant-solver"},
};

// Info(id) indexes the table by id.
constexpr bool IdsInOrder() {
  for (std::size_t i = 0; i < kSolvers.size(); ++i)
    if (static_cast<std::size_t>(kSolvers[i].id) != i) return false;
  return true;
}
static_assert(IdsInOrder());

constexpr std::array kAdvanceSolvers{SolverId::kCvodeBdf, SolverId::kCvodeAdams, SolverId::kDopri5,
                                     SolverId::kCashKarp54};
constexpr bool AdvanceListMatchesCapability() {
  std::size_t n = 0;
  for (const SolverInfo& s : kSolvers) n += s.advances_intervals ? 1 : 0;
  for (SolverId id : kAdvanceSolvers)
    if (!kSolvers[static_cast<std::size_t>(id)].advances_intervals) return false;
  return n == kAdvanceSolvers.size();
}
static_assert(AdvanceListMatchesCapability());

}  // namespace

std::span<const SolverInfo> Solvers() { return kSolvers; }

const SolverInfo* FindSolver(std::string_view name) {
  for (const SolverInfo& s : kSolvers)
    if (s.name == name) return &s;
  return nullptr;
}

std::optional<SolverId> ParseSolver(std::string_view name) {
  const SolverInfo* info = FindSolver(name);
  if (info == nullptr) return std::nullopt;
  return info->id;
}

const SolverInfo& Info(SolverId id) {
  const auto i = static_cast<std::size_t>(id);
  if (i >= kSolvers.size()) std::abort();  // not a SolverId
  return kSolvers[i];
}

std::span<const SolverId> AdvanceSolvers() { return kAdvanceSolvers; }

std::string AdvanceSolverNames() {
  std::string names;
  for (SolverId id : kAdvanceSolvers)
    names += (names.empty() ? "" : ", ") + std::string(SolverName(id));
  return names;
}

bool IsAdvanceSolver(std::string_view name) {
  const SolverInfo* info = FindSolver(name);
  return info != nullptr && info->advances_intervals;
}

}  // namespace obsverify
