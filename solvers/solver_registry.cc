#include "solvers/solver_registry.h"

#include <array>
#include <cstdlib>

namespace obsverify {
namespace {

using K = SolverKind;

// Registry order is the listing order (CLI help, reports, the solver test suite). A row names
// the capabilities it has; the others are false.
constexpr std::array kSolvers{
    SolverInfo{
        .name = "euler",
        .id = SolverId::kEuler,
        .kind = K::kFixedStep,
        .fixed_step = true,
        .one_step_per_interval = true,
        .description = "explicit Euler on the whole loop, the paper's scheme (docs/model.md §2)"},
    SolverInfo{.name = "odeint-euler",
               .id = SolverId::kOdeintEuler,
               .kind = K::kFixedStep,
               .fixed_step = true,
               .description = "Boost.Odeint euler stepper, same grid and metrics"},
    SolverInfo{.name = "rk4",
               .id = SolverId::kRk4,
               .kind = K::kFixedStep,
               .fixed_step = true,
               .one_step_per_interval = true,
               .description = "Boost.Odeint classical Runge-Kutta 4, same grid and metrics"},
    SolverInfo{
        .name = "dopri5",
        .id = SolverId::kDopri5,
        .kind = K::kAdaptive,
        .uses_tolerances = true,
        .advances_intervals = true,
        .description = "Boost.Odeint Dormand-Prince 5(4), adaptive; metrics as quadrature states"},
    SolverInfo{
        .name = "cash-karp54",
        .id = SolverId::kCashKarp54,
        .kind = K::kAdaptive,
        .uses_tolerances = true,
        .advances_intervals = true,
        .description = "Boost.Odeint Cash-Karp 5(4), adaptive; metrics as quadrature states"},
    SolverInfo{
        .name = "rosenbrock4",
        .id = SolverId::kRosenbrock4,
        .kind = K::kAdaptive,
        .uses_tolerances = true,
        .description = "Boost.Odeint Rosenbrock 4(3), adaptive, analytic Jacobian of the loop"},
    SolverInfo{.name = "cvode-bdf",
               .id = SolverId::kCvodeBdf,
               .kind = K::kAdaptive,
               .uses_tolerances = true,
               .advances_intervals = true,
               .description =
                   "SUNDIALS CVODES BDF reference: quadrature metrics, event location, sliding"},
    SolverInfo{.name = "cvode-adams",
               .id = SolverId::kCvodeAdams,
               .kind = K::kAdaptive,
               .uses_tolerances = true,
               .advances_intervals = true,
               .description =
                   "SUNDIALS CVODES Adams reference: quadrature metrics, event location, sliding"},
    SolverInfo{.name = "sampled",
               .id = SolverId::kSampled,
               .kind = K::kSampled,
               .fixed_step = true,
               .uses_tolerances = true,
               .description =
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
