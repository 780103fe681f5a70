// The solver dispatch for ANY system (solvers/integrators/system_concepts.h): State, kSize,
// initial_state(), Evaluate(t, x, dxdt*) -> outputs, with what to integrate along the run
// supplied by the caller (solvers/integrators/integrand.h). The solver name is parsed once per run
// by the registry (solvers/solver_registry.h) and dispatched on its id; each solver is then
// instantiated on the concrete system and integrand types, so no step makes an indirect call.
// Solvers a system cannot support (rosenbrock4 without a Jacobian, sampled
// without a plant/controller split) end with status "failed" and the reason.
//
// Simulate(LoopConfig, ...) (solvers/loop/simulate.h) is this on the configured ClosedLoop; tests
// and other tools call it directly on their own systems.
#pragma once

#include <concepts>
#include <string>

#include "solvers/integrators/cvode_simulator.h"
#include "solvers/integrators/fixed_step_integrator.h"
#include "solvers/integrators/fixed_step_simulator.h"
#include "solvers/integrators/integrand.h"
#include "solvers/integrators/odeint_adaptive_simulator.h"
#include "solvers/integrators/odeint_fixed_step.h"
#include "solvers/integrators/run_outcome.h"
#include "solvers/integrators/sampled_simulator.h"
#include "solvers/integrators/system_concepts.h"
#include "solvers/simulation_options.h"
#include "solvers/solver_registry.h"

namespace obsverify {

// Any system, any integrand (solvers/integrators/integrand.h): the state is integrated by the
// solver options.solver names and the integrand over [t_from, T] with it (a trapezoid on the grid
// of the fixed-step solvers, quadratures for the others).
template <SimulableSystem System, IntegrandOf<OutputsOf<System>> Integrand>
IntegrationResult<Integrand::kSize> SimulateSystem(
    const System& system, const SimulationOptions& options, const Integrand& integrand,
    const BasicRecording<OutputsOf<System>>* recording = nullptr) {
  constexpr int kQ = Integrand::kSize;
  std::string error;
  if (!options.IsValid(&error)) return internal::EndFailed<kQ>(0, error, {});
  // IsValid() accepted the name, so it parses.
  switch (*ParseSolver(options.solver)) {
    case SolverId::kEuler:
      return SimulateFixedStep<EulerIntegrator>(system, options, integrand, recording);
    case SolverId::kOdeintEuler:
      return SimulateFixedStep<OdeintEulerIntegrator>(system, options, integrand, recording);
    case SolverId::kRk4:
      return SimulateFixedStep<Rk4Integrator>(system, options, integrand, recording);
    case SolverId::kDopri5:
      return SimulateOdeintAdaptive<OdeintAdaptiveMethod::kDopri5>(system, options, integrand,
                                                                   recording);
    case SolverId::kCashKarp54:
      return SimulateOdeintAdaptive<OdeintAdaptiveMethod::kCashKarp54>(system, options, integrand,
                                                                       recording);
    case SolverId::kRosenbrock4:
      if constexpr (LinearizableSystem<System> &&
                    DifferentiableIntegrand<Integrand, typename System::State, OutputsOf<System>,
                                            System::kSize>) {
        return SimulateOdeintAdaptive<OdeintAdaptiveMethod::kRosenbrock4>(system, options,
                                                                          integrand, recording);
      } else if constexpr (LinearizableSystem<System>) {
        return internal::EndFailed<kQ>(0, "rosenbrock4 needs the integrand's Jacobian", {});
      } else {
        return internal::EndFailed<kQ>(0, "rosenbrock4 needs the system's Jacobian (Linearize)",
                                       {});
      }
    case SolverId::kCvodeBdf:
      return SimulateCvode(system, options, CvodeMethod::kBdf, integrand, recording);
    case SolverId::kCvodeAdams:
      return SimulateCvode(system, options, CvodeMethod::kAdams, integrand, recording);
    case SolverId::kSampled:
      if constexpr (SampledDataLoop<System> && IntegrandOf<Integrand, LoopOutputs>) {
        return SimulateSampled(system, options, integrand, recording);
      } else {
        return internal::EndFailed<kQ>(
            0, "sampled needs a closed loop with a plant/controller split", {});
      }
  }
  return internal::EndFailed<kQ>(0, "solver '" + options.solver + "' is not available", {});
}

// The paper's metrics (docs/model.md §2) on a system whose outputs are LoopOutputs.
template <SimulableSystem System>
requires std::same_as<OutputsOf<System>, LoopOutputs> SimulationResult SimulateSystem(
    const System& system, const SimulationOptions& options, const Recording* recording = nullptr) {
  return ToSimulationResult(SimulateSystem(system, options, LoopMetricIntegrand{}, recording));
}

}  // namespace obsverify
