// The definition of RunFileModel<N> (solvers/systems/file_model_runs.h), included only by the
// per-size translation units solvers/file_model_run_<N>.cc.
#pragma once

#include <algorithm>
#include <array>
#include <limits>

#include "solvers/integrators/fixed_step_integrator.h"
#include "solvers/integrators/fixed_step_simulator.h"
#include "solvers/integrators/odeint_fixed_step.h"
#include "solvers/integrators/simulate_system.h"
#include "solvers/solver_registry.h"
#include "solvers/systems/file_model_runs.h"
#include "solvers/systems/file_model_tap.h"
#include "solvers/systems/file_system.h"
#include "solvers/systems/table_model_config.h"

namespace obsverify {

template <int N>
ModelRunResult RunFileModel(const FileRunInput& in, const SimulationOptions& o,
                            const ModelRecording* recording) {
  std::array<double, N> x0{};
  std::copy_n(in.initial.begin(), N, x0.begin());
  const FileSystem<N> sys(in.file, in.parameters, in.realisation, x0);
  const FileIntegrand<N> g{&sys};
  FileModelTap tap(&sys.core(), recording);
  IntegrationResult<kMaxModelMetrics> run;
  // The fixed-step solvers call the tap at every grid point directly (and apply the kick);
  // the others through a recording of every sample.
  switch (*ParseSolver(o.solver)) {
    case SolverId::kEuler:
      run = SimulateFixedStepEverySample<EulerIntegrator>(sys, o, g, tap, in.kick);
      break;
    case SolverId::kOdeintEuler:
      run = SimulateFixedStepEverySample<OdeintEulerIntegrator>(sys, o, g, tap, in.kick);
      break;
    case SolverId::kRk4:
      run = SimulateFixedStepEverySample<Rk4Integrator>(sys, o, g, tap, in.kick);
      break;
    default: {
      const BasicRecording<FileOutputs> all = tap.AsRecording();
      run = SimulateSystem(sys, o, g, &all);
      break;
    }
  }
  ModelRunResult r = ModelOutcome(run);
  tap.Fill(&r);
  const std::size_t m = in.file->metrics.size();
  r.metrics.assign(m, std::numeric_limits<double>::quiet_NaN());
  if (run.ok()) {
    std::copy_n(run.integrals.begin(), std::min<std::size_t>(m, kMaxModelMetrics),
                r.metrics.begin());
  } else {
    r.on_invariant = false;
  }
  return r;
}

}  // namespace obsverify
