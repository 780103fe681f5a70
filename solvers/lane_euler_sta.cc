// The lane kernel of solvers/lane_euler_sta.h. One step of lane l is the scalar step of
// EulerIntegrator (sta-sign, sta-bl) or DiscreteObserverEulerIntegrator (sta-implicit) on
// ClosedLoop::Evaluate, operation for operation:
//   outputs  e1 = x1 - xd, u = Sat(u_raw), v = xh2            (M21)-(M24),
//   CertaintyEquivalentControl plant    x1+ = x1 + h x2, x2+ = x2 + h Acceleration(...)   (M2),
//   (M30) observer xh+ = xh + h (sta-sign, sta-bl: StaObserverT::DerivativesWithSigma)  (M10)-(M12)
//            or the implicit step (M16)-(M18) (ImplicitStaStep with SolveImplicitSta)
// and the trapezoid and path facts exactly as RunFixedStep and Simulate() take them. The loops over
// lanes hold no libm call, so the compiler may vectorise them; under -ffp-contract=off and without
// fast-math that keeps every lane's IEEE operations. libm is called per lane (ScalarMath) or, in
// the vector realisation, four lanes per call (VectorMath).
#include "solvers/lane_euler_sta.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>

#include "models/observer_order.h"
#include "solvers/invariant_departure.h"
#include "solvers/reference_sample_cache.h"
#include "solvers/simulate.h"
#include "solvers/solver_registry.h"
#include "solvers/vector_math.h"

namespace obsverify {
namespace {

struct ScalarMath {
  template <int W>
  static void Sin(const double* x, double* y) {
    for (int l = 0; l < W; ++l) y[l] = std::sin(x[l]);
  }
  template <int W>
  static void Tanh(const double* x, double* y) {
    for (int l = 0; l < W; ++l) y[l] = obsverify::Tanh(x[l]);
  }
};

struct VectorMath {
  template <int W>
  static void Sin(const double* x, double* y) {
    static_assert(W % 4 == 0, "libmvec takes four doubles per call");
    vector_abi::Sin(x, y, W);
  }
  template <int W>
  static void Tanh(const double* x, double* y) {
    vector_abi::Tanh(x, y, W);
  }
};

enum class LaneScheme { kSign, kBoundaryLayer, kImplicit };

// The lanes' parameters, taken from the model objects the scalar run builds (MakeStaObserver,
// MakeStaLoop), so that every constant is the scalar run's bit for bit.
template <int W>
struct LaneParams {
  alignas(64) double J[W], th1[W], th2[W], mlg[W], vt[W], u_max[W];
  alignas(64) double kp[W], kv[W];
  alignas(64) double kps[W], kis[W], width[W], prior0[W], prior1[W];
  alignas(64) double x0[4][W];
  // Lane l's plant and gains as the model's structs (for the model's inline functions; the
  // compiler keeps their fields in registers).
  PlantParams Plant(int l) const { return {J[l], th1[l], th2[l], mlg[l], vt[l], u_max[l]}; }
  ControlGains Gains(int l) const { return {kp[l], kv[l]}; }
};

// PathMetricsAccumulator (solvers/path_metrics.h) for W lanes at once, field for field: every
// sample goes through Add(); the windows depend on t only and are taken once for all lanes.
template <int W>
class LanePathMetrics {
 public:
  LanePathMetrics(double t_from, double sup_from, double T)
      : t_from_(t_from), sup_from_(sup_from), T_(T) {
    for (int l = 0; l < W; ++l) {
      eo_zero_[l] = 1;
      eo_sup_[l] = e2_sup_[l] = tv_[l] = u_prev_[l] = 0;
    }
  }

  void Add(double t, const double* x1, const double* x2, const double* xh1, const double* v,
           const double* u) {
    for (int l = 0; l < W; ++l) eo_zero_[l] &= static_cast<int>(xh1[l] == x1[l]);
    for (int l = 0; l < W; ++l) departure_[l].Add(t, x1[l], x2[l], xh1[l], v[l]);  // v = xh2
    if (InWindow(t, sup_from_)) {
      for (int l = 0; l < W; ++l) {
        eo_sup_[l] = std::max(eo_sup_[l], std::abs(xh1[l] - x1[l]));
        e2_sup_[l] = std::max(e2_sup_[l], std::abs(v[l] - x2[l]));
      }
      ++sup_count_;
    }
    if (!InWindow(t, t_from_)) return;
    if (count_ > 0)
      for (int l = 0; l < W; ++l) tv_[l] += std::abs(u[l] - u_prev_[l]);
    for (int l = 0; l < W; ++l) u_prev_[l] = u[l];
    ++count_;
  }

  PathMetrics Result(int l) const {
    PathMetrics m;
    departure_[l].Fill(&m);
    if (count_ == 0) return m;
    if (sup_count_ > 0) m.eo_sup = eo_sup_[l];
    m.on_invariant = eo_zero_[l] != 0;
    if (sup_count_ > 0) m.e2_sup = e2_sup_[l];
    m.u_tv = tv_[l] / (T_ - t_from_);
    return m;
  }

 private:
  static bool InWindow(double t, double from) {
    return !(t < from) || from - t <= 1e-12 * std::max(1.0, from);
  }

  double t_from_, sup_from_, T_;
  alignas(64) int eo_zero_[W];
  alignas(64) double eo_sup_[W], e2_sup_[W], tv_[W], u_prev_[W];
  std::array<InvariantDeparture, W> departure_;
  long count_ = 0, sup_count_ = 0;
};

// Where a lane stands: running, or finished with its result.
struct LaneEnd {
  bool done = false;
  SimulationResult result;
};

template <int W, class Order, class Math, LaneScheme kScheme>
void RunLanes(const LaneParams<W>& p, const Reference& reference, const SimulationOptions& o,
              int active, std::span<const Recording* const> recordings,
              std::array<LaneEnd, W>* ends) {
  const double h = o.dt;
  const long n = GridSteps(o.T, h);
  const long k0 = GridSteps(o.t_from, h);
  alignas(64) double x1[W], x2[W], xh1[W], xh2[W];
  for (int l = 0; l < W; ++l) {
    x1[l] = p.x0[0][l];
    x2[l] = p.x0[1][l];
    xh1[l] = p.x0[2][l];
    xh2[l] = p.x0[3][l];
  }
  alignas(64) double s1[W], a2[W], ah2[W], th2[W], thh2[W], eo[W], arg[W], sigma[W];
  alignas(64) double e1[W], u[W], u_raw[W], d1[W], dz0[W], dz1[W];
  alignas(64) double q0[W] = {}, q1[W] = {}, q2[W] = {};
  LanePathMetrics<W> path(o.t_from, std::isnan(o.sup_from) ? o.t_from : o.sup_from, o.T);
  // Lane l records the samples k = 0, stride, 2 stride, ... (k % stride == 0, as the scalar
  // schedule), found by counting up rather than by a division per lane and sample.
  std::array<long, W> stride, next;
  stride.fill(0);  // 0: no recording
  next.fill(0);
  bool recording = false;
  for (int l = 0; l < active && l < static_cast<int>(recordings.size()); ++l) {
    const Recording* rec = recordings[l];
    if (rec != nullptr && rec->sink) {
      stride[l] = rec->every > 0 ? std::max(1L, std::lround(rec->every / h)) : 1;
      recording = true;
    }
  }
  int running = active;

  // ClosedLoop::Evaluate at t_k for every lane: the outputs, and with kDerivs the derivatives.
  auto evaluate = [&](double t, bool derivs) {
    const ReferenceSample r = reference.At(t);
    for (int l = 0; l < W; ++l) {
      a2[l] = p.vt[l] * x2[l];
      ah2[l] = p.vt[l] * xh2[l];
    }
    Math::template Sin<W>(x1, s1);
    Math::template Tanh<W>(ah2, thh2);
    for (int l = 0; l < W; ++l) {
      const ObserverEstimate est{xh2[l], p.prior0[l], p.prior1[l], thh2[l]};
      e1[l] = x1[l] - r.xd;
      u_raw[l] = CertaintyEquivalentControl(p.Plant(l), p.Gains(l), x1[l], s1[l], est, r);
      u[l] = Saturate(u_raw[l], p.u_max[l]);
    }
    if (!derivs) return;
    Math::template Tanh<W>(a2, th2);
    for (int l = 0; l < W; ++l) {
      d1[l] = Acceleration(p.Plant(l), s1[l], x2[l], th2[l], u[l], p.th1[l], p.th2[l]);
      eo[l] = xh1[l] - x1[l];
    }
    if constexpr (kScheme == LaneScheme::kBoundaryLayer) {
      for (int l = 0; l < W; ++l) arg[l] = eo[l] / p.width[l];
      Math::template Tanh<W>(arg, sigma);
    } else if constexpr (kScheme == LaneScheme::kSign) {
      for (int l = 0; l < W; ++l) sigma[l] = Sign(eo[l]);
    }
    if constexpr (kScheme != LaneScheme::kImplicit) {
      for (int l = 0; l < W; ++l) {
        dz0[l] = xh2[l] - p.kps[l] * std::sqrt(std::abs(eo[l])) * Sign(eo[l]);
        dz1[l] = Order::Acceleration(p.Plant(l), s1[l], xh2[l], thh2[l], u[l], p.prior0[l],
                                     p.prior1[l]) -
                 p.kis[l] * sigma[l];
      }
    }
  };
  // The integrand, the path facts and the recording of sample k (state x_k, outputs at t_k).
  auto add = [&](long k, double t) {
    if (k >= k0) {
      const double w = (k == k0 || k == n) ? 0.5 : 1.0;  // TrapezoidQuadrature::Add
      for (int l = 0; l < W; ++l) {
        q0[l] += w * (e1[l] * e1[l]);  // LoopMetricIntegrand
        q1[l] += w * (t * std::abs(e1[l]));
        q2[l] += w * (u[l] * u[l]);
      }
    }
    path.Add(t, x1, x2, xh1, xh2, u);  // v = xh2
    if (!recording) return;
    for (int l = 0; l < active; ++l) {
      if (stride[l] == 0 || k != next[l]) continue;
      next[l] += stride[l];
      if ((*ends)[l].done) continue;
      const std::array<double, 4> x{x1[l], x2[l], xh1[l], xh2[l]};
      recordings[l]->sink({t, {e1[l], u[l], u_raw[l], xh2[l]}, x});
    }
  };

  for (long k = 0; k < n && running > 0; ++k) {
    const double t = static_cast<double>(k) * h;
    evaluate(t, true);
    add(k, t);
    if constexpr (kScheme == LaneScheme::kImplicit) {
      for (int l = 0; l < W; ++l) {
        // DiscreteObserverEulerIntegrator::DoStep and ImplicitStaStep (sin x1 is s1, and
        // tanh(vt xh2) is thh2: the same libm calls on the same arguments).
        const double x1_next = x1[l] + h * x2[l];
        const double f =
            Order::Acceleration(p.Plant(l), s1[l], xh2[l], thh2[l], u[l], p.prior0[l], p.prior1[l]);
        const double w = xh1[l] + h * xh2[l] + h * h * f - x1_next;
        const ImplicitStaSolution sol = SolveImplicitSta(w, h, p.kps[l], p.kis[l]);
        xh2[l] = xh2[l] + h * f - h * p.kis[l] * sol.s;
        xh1[l] = x1_next + sol.z;
        x1[l] = x1_next;
        x2[l] += h * d1[l];
      }
    } else {
      for (int l = 0; l < W; ++l) {  // EulerIntegrator::DoStep, d = (x2, d1, dz0, dz1)
        x1[l] += h * x2[l];
        x2[l] += h * d1[l];
        xh1[l] += h * dz0[l];
        xh2[l] += h * dz1[l];
      }
    }
    const double bound = o.divergence_bound;
    int bounded = 1;
    for (int l = 0; l < W; ++l)
      bounded &=
          static_cast<int>(std::abs(x1[l]) <= bound) & static_cast<int>(std::abs(x2[l]) <= bound) &
          static_cast<int>(std::abs(xh1[l]) <= bound) & static_cast<int>(std::abs(xh2[l]) <= bound);
    if (bounded) continue;
    for (int l = 0; l < active; ++l) {
      if ((*ends)[l].done) continue;
      // internal::StateIsBounded: !(|x| <= bound) is unbounded, NaN included.
      if (std::abs(x1[l]) <= bound && std::abs(x2[l]) <= bound && std::abs(xh1[l]) <= bound &&
          std::abs(xh2[l]) <= bound)
        continue;
      SimulationResult& r = (*ends)[l].result;
      r.status = SimulationStatus::kDiverged;
      r.diverged_at = static_cast<double>(k + 1) * h;
      r.t_end = r.diverged_at;
      r.message = DivergenceMessage(bound);
      r.stats.steps = r.stats.rhs_evals = k + 1;
      r.metrics.ise = r.metrics.itae = r.metrics.isc = std::numeric_limits<double>::quiet_NaN();
      (*ends)[l].done = true;
      --running;
    }
  }
  if (running == 0) return;
  const double t_n = static_cast<double>(n) * h;
  evaluate(t_n, false);
  add(n, t_n);
  for (int l = 0; l < active; ++l) {
    if ((*ends)[l].done) continue;
    SimulationResult& r = (*ends)[l].result;
    r.status = SimulationStatus::kOk;
    r.message = "ok";
    r.t_end = t_n;
    r.metrics = {h * q0[l], h * q1[l], h * q2[l]};  // TrapezoidQuadrature::Result
    r.stats.steps = r.stats.rhs_evals = n;
    r.path = path.Result(l);
    (*ends)[l].done = true;
  }
}

template <int W, class Order, class Math>
void DispatchScheme(Scheme scheme, const LaneParams<W>& p, const Reference& ref,
                    const SimulationOptions& o, int active, std::span<const Recording* const> rec,
                    std::array<LaneEnd, W>* ends) {
  switch (scheme) {
    case Scheme::kStaBoundaryLayer:
      return RunLanes<W, Order, Math, LaneScheme::kBoundaryLayer>(p, ref, o, active, rec, ends);
    case Scheme::kStaImplicit:
      return RunLanes<W, Order, Math, LaneScheme::kImplicit>(p, ref, o, active, rec, ends);
    default:
      return RunLanes<W, Order, Math, LaneScheme::kSign>(p, ref, o, active, rec, ends);
  }
}

template <int W>
void Dispatch(Scheme scheme, const LaneParams<W>& p, const Reference& ref,
              const SimulationOptions& o, int active, std::span<const Recording* const> rec,
              std::array<LaneEnd, W>* ends) {
  switch (o.arithmetic) {
    case Arithmetic::kObserverOrderB:
      if constexpr (W % 8 == 0)
        return DispatchScheme<W, ObserverOrderB, ScalarMath>(scheme, p, ref, o, active, rec, ends);
      break;
    case Arithmetic::kObserverOrderC:
      if constexpr (W % 8 == 0)
        return DispatchScheme<W, ObserverOrderC, ScalarMath>(scheme, p, ref, o, active, rec, ends);
      break;
    case Arithmetic::kVector:
      return DispatchScheme<W, PlantOrder, VectorMath>(scheme, p, ref, o, active, rec, ends);
    default:
      if constexpr (W % 8 == 0)
        return DispatchScheme<W, PlantOrder, ScalarMath>(scheme, p, ref, o, active, rec, ends);
      break;
  }
}

}  // namespace

bool LanesSupport(std::span<const LoopConfig> configs, const SimulationOptions& options,
                  std::string* why) {
  const auto fail = [why](std::string m) {
    if (why != nullptr) *why = std::move(m);
    return false;
  };
  if (configs.empty()) return fail("no configuration");
  if (ParseSolver(options.solver) != SolverId::kEuler)
    return fail("lanes run the explicit Euler loop only (got solver '" + options.solver + "')");
  const Arithmetic a = options.arithmetic;
  if (a == Arithmetic::kFused)
    return fail("the fused realisation runs in its own translation unit, one run at a time");
  const Scheme scheme = configs.front().scheme;
  if (!IsSta(scheme)) return fail("lanes run the STA schemes only");
  for (const LoopConfig& c : configs) {
    if (c.scheme != scheme) return fail("lanes share one scheme");
    if (c.reference != configs.front().reference) return fail("lanes share one reference");
  }
  return true;
}

template <int W>
std::vector<SimulationResult> SimulateLanes(std::span<const LoopConfig> configs,
                                            const SimulationOptions& options,
                                            std::span<const Recording* const> recordings) {
  std::vector<SimulationResult> out(configs.size());
  std::string error;
  if constexpr (W % 8 != 0) {
    if (options.arithmetic != Arithmetic::kVector) {  // not instantiated: say so, run nothing
      for (SimulationResult& r : out) {
        r.status = SimulationStatus::kFailed;
        r.message = "lane width 4 is instantiated for the vector realisation only";
      }
      return out;
    }
  }
  // Simulate()'s checks, lane by lane; a lane that fails them gets Simulate()'s own failure and
  // its slot runs a valid lane's configuration, unused.
  std::vector<int> valid;
  if (options.IsValid(&error)) {
    for (int i = 0; i < static_cast<int>(configs.size()); ++i)
      if (ResolveConfig(configs[i], options).IsValid(&error)) valid.push_back(i);
  }
  for (int i = 0; i < static_cast<int>(configs.size()); ++i)
    if (std::find(valid.begin(), valid.end(), i) == valid.end())
      out[i] = Simulate(configs[i], options);
  if (valid.empty()) return out;
  const int active = static_cast<int>(valid.size());
  LaneParams<W> p;
  std::array<const Recording*, W> rec{};
  for (int l = 0; l < W; ++l) {
    const int i = valid[std::min(l, active - 1)];
    const LoopConfig c = ResolveConfig(configs[i], options);
    const StaObserver obs = MakeStaObserver(c);
    const ClosedLoop<StaObserver> loop = MakeStaLoop(c);
    const PlantParams& pl = loop.plant();
    p.J[l] = pl.J;
    p.th1[l] = pl.th1;
    p.th2[l] = pl.th2;
    p.mlg[l] = pl.mlg;
    p.vt[l] = pl.vt;
    p.u_max[l] = pl.u_max;
    p.kp[l] = loop.gains().kp;
    p.kv[l] = loop.gains().kv;
    p.kps[l] = obs.kps();
    p.kis[l] = obs.kis();
    p.width[l] = obs.params().layer_width;
    p.prior0[l] = obs.params().prior[0];
    p.prior1[l] = obs.params().prior[1];
    for (int j = 0; j < 4; ++j) p.x0[j][l] = loop.initial_state()[j];
    if (l < active && i < static_cast<int>(recordings.size())) rec[l] = recordings[i];
  }
  auto ends = std::make_unique<std::array<LaneEnd, W>>();
  // The grid's shared reference table (bit-identical, models/reference_samples.h), as Simulate()
  // reads it for plain: the lanes then look the reference up rather than evaluate it.
  const ReferenceKind kind = configs[valid.front()].reference;
  const std::shared_ptr<const ReferenceSamples> samples =
      EulerGridSamples(kind, options.dt, options.T);
  Dispatch<W>(configs[valid.front()].scheme, p, Reference(kind, samples.get()), options, active,
              rec, ends.get());
  for (int l = 0; l < active; ++l) out[valid[l]] = std::move((*ends)[l].result);
  return out;
}

template std::vector<SimulationResult> SimulateLanes<4>(std::span<const LoopConfig>,
                                                        const SimulationOptions&,
                                                        std::span<const Recording* const>);
template std::vector<SimulationResult> SimulateLanes<8>(std::span<const LoopConfig>,
                                                        const SimulationOptions&,
                                                        std::span<const Recording* const>);
template std::vector<SimulationResult> SimulateLanes<16>(std::span<const LoopConfig>,
                                                         const SimulationOptions&,
                                                         std::span<const Recording* const>);

SimulationResult SimulateVector(const LoopConfig& config, const SimulationOptions& options,
                                const Recording* recording) {
  SimulationResult failed;
  failed.status = SimulationStatus::kFailed;
  std::string why;
  const std::span<const LoopConfig> one(&config, 1);
  if (!vector_abi::Available()) {
    failed.message = "--arith vector needs glibc's libmvec and a CPU with AVX2 and FMA";
    return failed;
  }
  if (!LanesSupport(one, options, &why)) {
    failed.message = "--arith vector: " + why;
    return failed;
  }
  const Recording* const rec[] = {recording};
  return SimulateLanes<4>(one, options, rec).front();
}

}  // namespace obsverify
