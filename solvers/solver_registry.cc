#include "solvers/solver_registry.h"

#include <array>

namespace obsverify {
namespace {

constexpr std::array kSolvers{
    SolverInfo{"euler", true, false,
               "explicit Euler on the whole loop, the paper's scheme (docs/model.md §2)"},
    SolverInfo{"odeint-euler", true, false, "Boost.Odeint euler stepper, same grid and metrics"},
    SolverInfo{"rk4", true, false, "Boost.Odeint classical Runge-Kutta 4, same grid and metrics"},
    SolverInfo{"dopri5", false, true,
               "Boost.Odeint Dormand-Prince 5(4), adaptive; metrics as quadrature states"},
    SolverInfo{"cash-karp54", false, true,
               "Boost.Odeint Cash-Karp 5(4), adaptive; metrics as quadrature states"},
    SolverInfo{"rosenbrock4", false, true,
               "Boost.Odeint Rosenbrock 4(3), adaptive, analytic Jacobian of the loop"},
    SolverInfo{"cvode-bdf", false, true,
               "SUNDIALS CVODES BDF reference: quadrature metrics, event location, sliding"},
    SolverInfo{"cvode-adams", false, true,
               "SUNDIALS CVODES Adams reference: quadrature metrics, event location, sliding"},
    SolverInfo{"sampled", true, true,
               "sampled-data: observer and controller by Euler at --dt with u held, plant by "
               "--plant-solver"},
};

}  // namespace

std::span<const SolverInfo> Solvers() { return kSolvers; }

const SolverInfo* FindSolver(std::string_view name) {
  for (const SolverInfo& s : kSolvers)
    if (s.name == name) return &s;
  return nullptr;
}

}  // namespace obsverify
