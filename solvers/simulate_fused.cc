// The fused realisation (docs/model.md §4): the closed loop and its Euler run, compiled from the
// same source as the pinned build but with FMA contraction (-ffp-contract=fast, and -mfma on
// x86-64; solvers/CMakeLists.txt). Dispatched by solvers/simulate_arith.cc only where
// CpuHasFma().
//
// One definition rule, by construction. The headers below are all inline functions and
// templates (Acceleration(), the observers, ClosedLoop, EulerIntegrator, RunFixedStep,
// TrapezoidMetrics, ...). Compiled here with other flags under their usual names, each would be
// a second, different definition of the same weak symbol, and the linker would keep one copy
// for the whole program: the pinned path could run contracted code, or FMA instructions on a
// CPU without them. So this file renames the project's namespace with the preprocessor before
// it includes any project header: every project symbol compiled here is
// obsverify_fused::..., which no other translation unit defines. The non-inline model sources
// it needs (the reference, the configuration) are compiled here too, in the same namespace.
// Nothing of the project crosses the boundary except through builtin and standard types
// (solvers/fused_realisation.h, included before the renaming). The test
// tests/arithmetic_symbols.sh checks with nm that no weak symbol of this object is defined by
// any other object of the libraries.
//
// Invariants of this file: no project header may be included above the #define (it would
// compile into the pinned namespace with the fused flags), and the renaming must stay active
// over every project include.
#include <cstring>
#include <type_traits>

#include "solvers/fused_realisation.h"

namespace obsverify {
long GridSteps(double t, double h);           // solvers/simulation_options.cc, pinned
long KickStep(double t, double h);            // the same
std::string DivergenceMessage(double bound);  // the same
}  // namespace obsverify
#include "models/field_message.h"  // pinned; the renamed unit forwards to it below
namespace obsverify_pinned = obsverify;

#define obsverify obsverify_fused
// The reference stays a call here, its contraction confined to it (models/reference.h).
#define OBSVERIFY_REFERENCE_NOINLINE
namespace obsverify {
// Validation messages are text, not arithmetic: the pinned ones, so that the string code they
// instantiate is not compiled a second time with the fused unit's instruction set.
std::string FieldMessage(std::string_view f, double v, std::string_view p) {
  return obsverify_pinned::FieldMessage(f, v, p);
}
std::string FieldMessage(std::string_view f, const std::array<double, 2>& v, std::string_view p) {
  return obsverify_pinned::FieldMessage(f, v, p);
}
std::string FieldMessage(std::string_view f, std::string_view v, std::string_view p) {
  return obsverify_pinned::FieldMessage(f, v, p);
}
std::string FieldMessage(std::string_view f, std::string_view p) {
  return obsverify_pinned::FieldMessage(f, p);
}
}  // namespace obsverify
#include "../models/loop_config.cc"  // NOLINT(build/include): compiled here, renamed
#include "../models/reference.cc"    // NOLINT(build/include)
#include "models/loop_config.h"
#include "solvers/discrete_observer_euler.h"
#include "solvers/fixed_step_integrator.h"
#include "solvers/fixed_step_simulator.h"
#include "solvers/integrand.h"
#include "solvers/path_metrics.h"
#include "solvers/run_outcome.h"
#include "solvers/run_sample_tap.h"

namespace obsverify {
// The grid t_k = k h is not part of the realisation: the pinned count, so both runs take the
// same steps.
long GridSteps(double t, double h) { return obsverify_pinned::GridSteps(t, h); }
long KickStep(double t, double h) { return obsverify_pinned::KickStep(t, h); }
// Text, not arithmetic: the pinned message (its string code is not compiled a second time).
std::string DivergenceMessage(double bound) { return obsverify_pinned::DivergenceMessage(bound); }
}  // namespace obsverify
#undef obsverify

static_assert(std::is_trivially_copyable_v<obsverify_fused::LoopConfig>,
              "the fused realisation receives LoopConfig as its object representation");

namespace obsverify::fused_abi {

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
  // (docs/model.md §1.4b), every other scheme with the explicit step. Without a sink, every
  // sample goes inline to the path facts (as solvers/simulate_sta.cc does for plain).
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

}  // namespace obsverify::fused_abi
