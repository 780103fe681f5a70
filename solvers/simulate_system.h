// The solver dispatch for ANY system (solvers/system_concepts.h): State, kSize,
// initial_state(), Evaluate(t, x, dxdt*) -> LoopOutputs. The solver is chosen by name once
// per run; each solver is then instantiated on the concrete system type, so no step makes an
// indirect call. Solvers a system cannot support (rosenbrock4 without a Jacobian, sampled
// without a plant/controller split) end with status "failed" and the reason.
//
// Simulate(LoopConfig, ...) (solvers/simulate.h) is this on the configured ClosedLoop; tests
// and other tools call it directly on their own systems.
#pragma once

#include <string>

#include "solvers/cvode_simulator.h"
#include "solvers/fixed_step_integrator.h"
#include "solvers/fixed_step_simulator.h"
#include "solvers/odeint_adaptive_simulator.h"
#include "solvers/odeint_fixed_step.h"
#include "solvers/run_outcome.h"
#include "solvers/sampled_simulator.h"
#include "solvers/simulation_options.h"
#include "solvers/system_concepts.h"

namespace obsverify {

template <SimulableSystem System>
SimulationResult SimulateSystem(const System& system, const SimulationOptions& options,
                                const Recording* recording = nullptr) {
  std::string error;
  if (!options.IsValid(&error)) return internal::EndFailed(0, error, {});
  const std::string& s = options.solver;
  if (s == "euler") return SimulateFixedStep<EulerIntegrator>(system, options, recording);
  if (s == "odeint-euler") {
    return SimulateFixedStep<OdeintEulerIntegrator>(system, options, recording);
  }
  if (s == "rk4") return SimulateFixedStep<Rk4Integrator>(system, options, recording);
  if (s == "dopri5") {
    return SimulateOdeintAdaptive<OdeintAdaptiveMethod::kDopri5>(system, options, recording);
  }
  if (s == "cash-karp54") {
    return SimulateOdeintAdaptive<OdeintAdaptiveMethod::kCashKarp54>(system, options, recording);
  }
  if (s == "rosenbrock4") {
    if constexpr (LinearizableSystem<System>) {
      return SimulateOdeintAdaptive<OdeintAdaptiveMethod::kRosenbrock4>(system, options, recording);
    } else {
      return internal::EndFailed(0, "rosenbrock4 needs the system's Jacobian (Linearize)", {});
    }
  }
  if (s == "cvode-bdf") return SimulateCvode(system, options, CvodeMethod::kBdf, recording);
  if (s == "cvode-adams") return SimulateCvode(system, options, CvodeMethod::kAdams, recording);
  if (s == "sampled") {
    if constexpr (SampledDataLoop<System>) {
      return SimulateSampled(system, options, recording);
    } else {
      return internal::EndFailed(0, "sampled needs a closed loop with a plant/controller split",
                                 {});
    }
  }
  return internal::EndFailed(0, "solver '" + s + "' is not available", {});
}

}  // namespace obsverify
