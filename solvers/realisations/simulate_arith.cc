// SimulateRealisation() (solvers/realisations/simulate_realisation.h): the operation orders
// instantiated here, in the pinned arithmetic, on the Euler loop; the fused build through its
// boundary.
#include <cmath>
#include <cstddef>
#include <type_traits>

#include "models/observer_order.h"
#include "models/sta_implicit_observer.h"
#include "solvers/integrators/discrete_observer_euler.h"
#include "solvers/integrators/fixed_step_integrator.h"
#include "solvers/integrators/fixed_step_simulator.h"
#include "solvers/integrators/integrand.h"
#include "solvers/integrators/run_outcome.h"
#include "solvers/loop/lane_euler_sta.h"
#include "solvers/realisations/fused_realisation.h"
#include "solvers/realisations/simulate_realisation.h"

namespace obsverify {
namespace {

// The configured loop with its observer's model in another operation order; everything else
// (plant, law, gains, reference, start) is the configured loop's.
template <class Order, template <class> class ObserverT>
ClosedLoop<ObserverT<Order>> WithOrder(const ClosedLoop<ObserverT<PlantOrder>>& loop) {
  const ObserverT<Order> observer(loop.plant(), loop.observer().params());
  return {loop.plant(), loop.gains(), loop.reference(), observer, loop.initial_state()};
}

// sta-implicit keeps its discrete observer step in the other order (an overload, so that the
// implicit loop is never sliced to its explicit sign base).
template <class Order>
StaImplicitLoopT<Order> WithOrder(const StaImplicitLoop& loop) {
  const StaObserverT<Order> observer(loop.plant(), loop.observer().params());
  return {loop.plant(), loop.gains(), loop.reference(), observer, loop.initial_state()};
}

// Euler at h for the loop: the explicit step, or for sta-implicit the discrete observer step
// (docs/model.md §1.5, solvers/loop/simulate_sta_implicit.cc).
template <class Loop>
SimulationResult RunEuler(const Loop& loop, const SimulationOptions& o, const Recording* rec,
                          const TimedKick& kick) {
  if constexpr (DiscreteObserverLoop<Loop>) {
    return ToSimulationResult(SimulateFixedStep<DiscreteObserverEulerIntegrator>(
        loop, o, LoopMetricIntegrand{}, rec, kick));
  } else {
    return ToSimulationResult(
        SimulateFixedStep<EulerIntegrator>(loop, o, LoopMetricIntegrand{}, rec, kick));
  }
}

template <class Order>
SimulationResult RunOrder(const LoopConfig& c, const SimulationOptions& o, const Recording* rec) {
  return VisitClosedLoop(
      c, [&](const auto& loop) { return RunEuler(WithOrder<Order>(loop), o, rec, c.kick); });
}

void ForwardSample(void* context, double t, const double* outputs, const double* x, std::size_t n) {
  const auto* rec = static_cast<const Recording*>(context);
  const LoopOutputs out{outputs[0], outputs[1], outputs[2], outputs[3]};
  rec->sink({t, out, std::span<const double>(x, n)});
}

SimulationResult RunFused(const LoopConfig& c, const SimulationOptions& o, const Recording* rec) {
  static_assert(std::is_trivially_copyable_v<LoopConfig>,
                "the fused realisation receives LoopConfig as its object representation");
  SimulationResult r;
  if (!CpuHasFma()) {  // ArithmeticIsValid() refuses this first; never run FMA code without FMA
    r.status = SimulationStatus::kFailed;
    r.message = "--arith fused needs a CPU with FMA instructions; this one has none";
    return r;
  }
  obsverify_fused_abi::Input in;
  in.config = reinterpret_cast<const std::byte*>(&c);
  in.config_size = sizeof c;
  in.dt = o.dt;
  in.T = o.T;
  in.t_from = o.t_from;
  in.divergence_bound = o.divergence_bound;
  in.sup_from = std::isnan(o.sup_from) ? o.t_from : o.sup_from;
  obsverify_fused_abi::Sink sink;
  if (rec != nullptr && rec->sink) {
    sink.every = rec->every;
    sink.context = const_cast<Recording*>(rec);
    sink.fn = &ForwardSample;
    in.sink = &sink;
  }
  const obsverify_fused_abi::Output out = obsverify_fused_abi::RunFusedEuler(in);
  r.status = static_cast<SimulationStatus>(out.status);
  r.message = out.message;
  r.t_end = out.t_end;
  r.diverged_at = out.diverged_at;
  r.metrics = {out.ise, out.itae, out.isc};
  r.stats.steps = out.steps;
  r.stats.rhs_evals = out.rhs_evals;
  if (out.has_path) {
    r.path.eo_sup = out.eo_sup;
    r.path.e2_sup = out.e2_sup;
    r.path.u_tv = out.u_tv;
    r.path.on_invariant = out.on_invariant;
    r.path.started_on_invariant = out.started_on_invariant;
    r.path.departed_at = out.departed_at;
    r.path.eo_departed_at = out.eo_departed_at;
    r.path.time_off_invariant = out.time_off_invariant;
  }
  return r;
}

}  // namespace

SimulationResult SimulateRealisation(const LoopConfig& c, const SimulationOptions& o,
                                     const Recording* rec) {
  switch (o.arithmetic) {
    case Arithmetic::kFused:
      return RunFused(c, o, rec);
    case Arithmetic::kObserverOrderB:
      return RunOrder<ObserverOrderB>(c, o, rec);
    case Arithmetic::kObserverOrderC:
      return RunOrder<ObserverOrderC>(c, o, rec);
    case Arithmetic::kVector:
      return SimulateVector(c, o, rec);  // the lane kernel with libmvec (lane_euler_sta.h)
    case Arithmetic::kPlain:
      break;
  }
  return RunOrder<PlantOrder>(c, o, rec);  // not reached: Simulate() runs plain itself
}

}  // namespace obsverify
