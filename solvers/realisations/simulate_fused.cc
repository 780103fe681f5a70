// The fused realisation (docs/model.md §4): the closed loop and its Euler run, compiled from the
// pinned sources with FMA contraction as the object library obsverify_fused
// (solvers/CMakeLists.txt). Dispatched by solvers/realisations/simulate_arith.cc only where
// CpuHasFma().
//
// The build defines obsverify=obsverify_fused for this library's every translation unit, so each
// inline function and template compiled here with the fused flags is obsverify_fused::..., a
// symbol no pinned object defines: the linker cannot swap it for the pinned copy (one
// definition rule). The few pinned functions these objects call are forwarded by
// solvers/realisations/fused_forwarders.cc; tests/arithmetic_symbols.sh checks with nm that nothing
// else is shared.
#include <cstring>
#include <type_traits>

#include "models/loop_config.h"
#include "solvers/integrators/discrete_observer_euler.h"
#include "solvers/integrators/fixed_step_integrator.h"
#include "solvers/integrators/fixed_step_simulator.h"
#include "solvers/integrators/integrand.h"
#include "solvers/integrators/path_metrics.h"
#include "solvers/integrators/run_outcome.h"
#include "solvers/loop/run_sample_tap.h"
#include "solvers/realisations/fused_realisation.h"

#ifndef obsverify
#error "the fused sources are built by the obsverify_fused object library only"
#endif

static_assert(std::is_trivially_copyable_v<obsverify_fused::LoopConfig>,
              "the fused realisation receives LoopConfig as its object representation");

namespace obsverify_fused_abi {

Output RunFusedEuler(const Input& in) {
  namespace f = obsverify_fused;
  Output out;
  f::LoopConfig config;
  if (in.config == nullptr || in.config_size != sizeof config) {
    out.status = static_cast<int>(f::SimulationStatus::kFailed);
    out.message = "fused realisation: configuration of the wrong size (a build mismatch)";
    return out;
  }
  std::memcpy(&config, in.config, sizeof config);
  f::SimulationOptions o;
  o.solver = "euler";
  o.dt = in.dt;
  o.T = in.T;
  o.t_from = in.t_from;
  o.divergence_bound = in.divergence_bound;
  f::Recording recording;
  const f::Recording* rec = nullptr;
  if (in.sink != nullptr && in.sink->fn != nullptr) {
    recording.every = in.sink->every;
    recording.sink = [sink = in.sink](const f::TrajectorySample& s) {
      const double outputs[4] = {s.out.e1, s.out.u, s.out.u_raw, s.out.v};
      sink->fn(sink->context, s.t, outputs, s.x.data(), s.x.size());
    };
    rec = &recording;
  }
  // Euler at h as Simulate() runs it: sta-implicit with its discrete observer step
  // (docs/model.md §1.5), every other scheme with the explicit step. Without a sink, every
  // sample goes inline to the path facts (as SimulateContinuousLoop does for plain).
  f::PathMetricsAccumulator path(o.t_from, in.sup_from, o.T, f::IsSta(config.scheme));
  f::RunSampleTap tap(&path, nullptr);
  const f::SimulationResult r = f::VisitClosedLoop(config, [&](const auto& loop) {
    using Loop = std::decay_t<decltype(loop)>;
    if constexpr (f::DiscreteObserverLoop<Loop>) {
      if (rec == nullptr)
        return f::ToSimulationResult(
            f::SimulateFixedStepEverySample<f::DiscreteObserverEulerIntegrator>(
                loop, o, f::LoopMetricIntegrand{}, tap, config.kick));
      return f::ToSimulationResult(f::SimulateFixedStep<f::DiscreteObserverEulerIntegrator>(
          loop, o, f::LoopMetricIntegrand{}, rec, config.kick));
    } else {
      if (rec == nullptr)
        return f::ToSimulationResult(f::SimulateFixedStepEverySample<f::EulerIntegrator>(
            loop, o, f::LoopMetricIntegrand{}, tap, config.kick));
      return f::ToSimulationResult(f::SimulateFixedStep<f::EulerIntegrator>(
          loop, o, f::LoopMetricIntegrand{}, rec, config.kick));
    }
  });
  if (rec == nullptr && r.ok()) {
    const f::PathMetrics p = path.Result();
    out.has_path = true;
    out.eo_sup = p.eo_sup;
    out.e2_sup = p.e2_sup;
    out.u_tv = p.u_tv;
    out.on_invariant = p.on_invariant;
    out.started_on_invariant = p.started_on_invariant;
    out.departed_at = p.departed_at;
    out.eo_departed_at = p.eo_departed_at;
    out.time_off_invariant = p.time_off_invariant;
  }
  out.status = static_cast<int>(r.status);
  out.message = r.message;
  out.t_end = r.t_end;
  out.diverged_at = r.diverged_at;
  out.ise = r.metrics.ise;
  out.itae = r.metrics.itae;
  out.isc = r.metrics.isc;
  out.steps = r.stats.steps;
  out.rhs_evals = r.stats.rhs_evals;
  return out;
}

}  // namespace obsverify_fused_abi
