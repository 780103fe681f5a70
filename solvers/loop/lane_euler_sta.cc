// The lane kernel of solvers/loop/lane_euler_sta.h. One step of lane l is the scalar step of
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
#include "solvers/loop/lane_euler_sta.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>

#include "models/observer_order.h"
#include "solvers/integrators/path_metrics.h"
#include "solvers/loop/reference_sample_cache.h"
#include "solvers/loop/simulate.h"
#include "solvers/realisations/vector_math.h"
#include "solvers/solver_registry.h"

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

// Where a lane stands: running, or finished with its result.
struct LaneEnd {
  bool done = false;
  SimulationResult result;
};

// All mutable state of a batch of W lanes stepping the grid t_k = k h: states, quadrature sums,
// path facts, lane ends, recording schedule and the current step. A copy is a checkpoint: it
// resumes bit for bit where the original stood (solvers/realisations/departure_runs.h). The
// parameters and the reference are read through a pointer and a value that the caller keeps alive.
template <int W, class Order, class Math, LaneScheme kScheme>
class LaneRun {
  struct Hot {
    Hot(double t_from, double sup_from, double T) : path(t_from, sup_from, T, true) {}
    alignas(64) double x1[W], x2[W], xh1[W], xh2[W];
    alignas(64) double q0[W], q1[W], q2[W];
    // Scratch of one step.
    alignas(64) double s1[W], a2[W], ah2[W], th2[W], thh2[W], eo[W], arg[W], sigma[W];
    alignas(64) double e1[W], u[W], u_raw[W], d1[W], dz0[W], dz1[W];
    PathMetricsLanes<W> path;
  };

 public:
  LaneRun(const LaneParams<W>& p, const Reference& reference, const SimulationOptions& o,
          int active, std::span<const Recording* const> recordings)
      : p_(&p),
        reference_(reference),
        h_(o.dt),
        bound_(o.divergence_bound),
        n_(GridSteps(o.T, o.dt)),
        k0_(GridSteps(o.t_from, o.dt)),
        active_(active),
        running_(active),
        hot_(o.t_from, std::isnan(o.sup_from) ? o.t_from : o.sup_from, o.T) {
    Hot& a = hot_;
    for (int l = 0; l < W; ++l) {
      a.x1[l] = p.x0[0][l];
      a.x2[l] = p.x0[1][l];
      a.xh1[l] = p.x0[2][l];
      a.xh2[l] = p.x0[3][l];
      a.q0[l] = a.q1[l] = a.q2[l] = 0;
      kick_step_[l] = -1;
    }
    next_kick_ = n_;
    // Lane l records the samples k = 0, stride, 2 stride, ... (k % stride == 0, as the scalar
    // schedule), found by counting up rather than by a division per lane and sample.
    stride_.fill(0);  // 0: no recording
    next_.fill(0);
    for (int l = 0; l < active && l < static_cast<int>(recordings.size()); ++l) {
      const Recording* rec = recordings[l];
      if (rec != nullptr && rec->sink) {
        stride_[l] = rec->every > 0 ? std::max(1L, std::lround(rec->every / h_)) : 1;
        recording_ = true;
      }
      recordings_[l] = rec;
    }
  }

  // Lane l's kick (models/timed_kick.h), applied at its grid step if that is still ahead.
  void SetKick(int l, const TimedKick& kick) {
    kick_step_[l] = kick.active() ? KickStep(kick.t, h_) : -1;
    kick_[l] = kick;
    next_kick_ = NextKickAfter(k_ - 1);
  }
  // Lanes [0, active) are the members from here on, none finished: a checkpoint of a run
  // whose lanes all still run becomes the start of a batch of `active` members.
  void SetActive(int active) {
    active_ = active;
    running_ = active;
  }

  // Steps k_, ..., k_stop - 1, or fewer once no lane runs.
  void Advance(long k_stop) {
    k_stop = std::min(k_stop, n_);
    Hot a = hot_;
    for (; k_ < k_stop && running_ > 0; ++k_) {
      const double t = static_cast<double>(k_) * h_;
      if (k_ == next_kick_) ApplyKicks(a);  // RunFixedStep: before the sample and the step
      Evaluate(a, t, true);
      Add(a, k_, t);
      Step(a);
      CheckBounds(a);
    }
    hot_ = a;
  }

  // The last sample t_n and the result of every lane still running. Precondition: step() == n
  // or no lane runs.
  void Finish() {
    if (running_ == 0) return;
    Hot& a = hot_;
    const double t_n = static_cast<double>(n_) * h_;
    Evaluate(a, t_n, false);
    Add(a, n_, t_n);
    for (int l = 0; l < active_; ++l) {
      if (ends_[l].done) continue;
      SimulationResult& r = ends_[l].result;
      r.status = SimulationStatus::kOk;
      r.message = "ok";
      r.t_end = t_n;
      r.metrics = {h_ * a.q0[l], h_ * a.q1[l], h_ * a.q2[l]};  // TrapezoidQuadrature::Result
      r.stats.steps = r.stats.rhs_evals = n_;
      r.path = a.path.Result(l);
      ends_[l].done = true;
    }
    running_ = 0;
  }

  long step() const { return k_; }
  long steps() const { return n_; }
  int running() const { return running_; }
  LaneEnd& end(int l) { return ends_[l]; }

 private:
  long NextKickAfter(long k) const {
    long next = n_;
    for (int l = 0; l < W; ++l)
      if (kick_step_[l] > k) next = std::min(next, kick_step_[l]);
    return next;
  }

  void ApplyKicks(Hot& a) {
    double* const state[4] = {a.x1, a.x2, a.xh1, a.xh2};
    for (int l = 0; l < W; ++l) {
      if (kick_step_[l] != k_) continue;
      double& x = state[kick_[l].state][l];
      x = Kicked(kick_[l], x);
    }
    next_kick_ = NextKickAfter(k_);
  }

  // ClosedLoop::Evaluate at t_k for every lane: the outputs, and with derivs the derivatives.
  void Evaluate(Hot& a, double t, bool derivs) const {
    const LaneParams<W>& p = *p_;
    const ReferenceSample r = reference_.At(t);
    for (int l = 0; l < W; ++l) {
      a.a2[l] = p.vt[l] * a.x2[l];
      a.ah2[l] = p.vt[l] * a.xh2[l];
    }
    Math::template Sin<W>(a.x1, a.s1);
    Math::template Tanh<W>(a.ah2, a.thh2);
    for (int l = 0; l < W; ++l) {
      const ObserverEstimate est{a.xh2[l], p.prior0[l], p.prior1[l], a.thh2[l]};
      a.e1[l] = a.x1[l] - r.xd;
      a.u_raw[l] = CertaintyEquivalentControl(p.Plant(l), p.Gains(l), a.x1[l], a.s1[l], est, r);
      a.u[l] = Saturate(a.u_raw[l], p.u_max[l]);
    }
    if (!derivs) return;
    Math::template Tanh<W>(a.a2, a.th2);
    for (int l = 0; l < W; ++l) {
      a.d1[l] = Acceleration(p.Plant(l), a.s1[l], a.x2[l], a.th2[l], a.u[l], p.th1[l], p.th2[l]);
      a.eo[l] = a.xh1[l] - a.x1[l];
    }
    if constexpr (kScheme == LaneScheme::kBoundaryLayer) {
      for (int l = 0; l < W; ++l) a.arg[l] = a.eo[l] / p.width[l];
      Math::template Tanh<W>(a.arg, a.sigma);
    } else if constexpr (kScheme == LaneScheme::kSign) {
      for (int l = 0; l < W; ++l) a.sigma[l] = Sign(a.eo[l]);
    }
    if constexpr (kScheme != LaneScheme::kImplicit) {
      for (int l = 0; l < W; ++l) {
        a.dz0[l] = a.xh2[l] - p.kps[l] * std::sqrt(std::abs(a.eo[l])) * Sign(a.eo[l]);
        a.dz1[l] = Order::Acceleration(p.Plant(l), a.s1[l], a.xh2[l], a.thh2[l], a.u[l],
                                       p.prior0[l], p.prior1[l]) -
                   p.kis[l] * a.sigma[l];
      }
    }
  }

  // The integrand, the path facts and the recording of sample k (state x_k, outputs at t_k).
  void Add(Hot& a, long k, double t) {
    if (k >= k0_) {
      const double w = (k == k0_ || k == n_) ? 0.5 : 1.0;  // TrapezoidQuadrature::Add
      for (int l = 0; l < W; ++l) {
        a.q0[l] += w * (a.e1[l] * a.e1[l]);  // LoopMetricIntegrand
        a.q1[l] += w * (t * std::abs(a.e1[l]));
        a.q2[l] += w * (a.u[l] * a.u[l]);
      }
    }
    a.path.Add(t, a.x1, a.x2, a.xh1, a.xh2, a.xh2, a.u);  // v = xh2
    if (!recording_) return;
    for (int l = 0; l < active_; ++l) {
      if (stride_[l] == 0 || k != next_[l]) continue;
      next_[l] += stride_[l];
      if (ends_[l].done) continue;
      const std::array<double, 4> x{a.x1[l], a.x2[l], a.xh1[l], a.xh2[l]};
      recordings_[l]->sink({t, {a.e1[l], a.u[l], a.u_raw[l], a.xh2[l]}, x});
    }
  }

  // The state update from t_k: EulerIntegrator::DoStep, or for sta-implicit
  // DiscreteObserverEulerIntegrator::DoStep.
  void Step(Hot& a) const {
    const LaneParams<W>& p = *p_;
    const double h = h_;
    if constexpr (kScheme == LaneScheme::kImplicit) {
      for (int l = 0; l < W; ++l) {
        // ImplicitStaStep (sin x1 is s1, and tanh(vt xh2) is thh2: the same libm calls on the
        // same arguments).
        const double x1_next = a.x1[l] + h * a.x2[l];
        const double f = Order::Acceleration(p.Plant(l), a.s1[l], a.xh2[l], a.thh2[l], a.u[l],
                                             p.prior0[l], p.prior1[l]);
        const double w = a.xh1[l] + h * a.xh2[l] + h * h * f - x1_next;
        const ImplicitStaSolution sol = SolveImplicitSta(w, h, p.kps[l], p.kis[l]);
        a.xh2[l] = a.xh2[l] + h * f - h * p.kis[l] * sol.s;
        a.xh1[l] = x1_next + sol.z;
        a.x1[l] = x1_next;
        a.x2[l] += h * a.d1[l];
      }
    } else {
      for (int l = 0; l < W; ++l) {  // d = (x2, d1, dz0, dz1)
        a.x1[l] += h * a.x2[l];
        a.x2[l] += h * a.d1[l];
        a.xh1[l] += h * a.dz0[l];
        a.xh2[l] += h * a.dz1[l];
      }
    }
  }

  static bool LaneBounded(const Hot& a, int l, double bound) {
    // internal::StateIsBounded: !(|x| <= bound) is unbounded, NaN included.
    return std::abs(a.x1[l]) <= bound && std::abs(a.x2[l]) <= bound &&
           std::abs(a.xh1[l]) <= bound && std::abs(a.xh2[l]) <= bound;
  }

  // Ends every member lane whose state left the bound after the step from t_k.
  void CheckBounds(const Hot& a) {
    const double bound = bound_;
    int bounded = 1;
    for (int l = 0; l < W; ++l)
      bounded &= static_cast<int>(std::abs(a.x1[l]) <= bound) &
                 static_cast<int>(std::abs(a.x2[l]) <= bound) &
                 static_cast<int>(std::abs(a.xh1[l]) <= bound) &
                 static_cast<int>(std::abs(a.xh2[l]) <= bound);
    if (bounded) return;
    for (int l = 0; l < active_; ++l) {
      if (ends_[l].done || LaneBounded(a, l, bound)) continue;
      SimulationResult& r = ends_[l].result;
      r.status = SimulationStatus::kDiverged;
      r.diverged_at = static_cast<double>(k_ + 1) * h_;
      r.t_end = r.diverged_at;
      r.message = DivergenceMessage(bound);
      r.stats.steps = r.stats.rhs_evals = k_ + 1;
      r.metrics.ise = r.metrics.itae = r.metrics.isc = std::numeric_limits<double>::quiet_NaN();
      ends_[l].done = true;
      --running_;
    }
  }

  const LaneParams<W>* p_;
  Reference reference_;
  double h_, bound_;
  long n_, k0_;
  long k_ = 0;
  int active_, running_;
  // The state and sums the steps work on: Advance() takes a local copy, so that the compiler
  // sees arrays no parameter can alias (as the loop over locals it was written as).
  Hot hot_;
  std::array<LaneEnd, W> ends_;
  std::array<long, W> stride_, next_;
  std::array<const Recording*, W> recordings_{};
  bool recording_ = false;
  long kick_step_[W];
  TimedKick kick_[W];
  long next_kick_ = 0;
};

template <int W, class Order, class Math, LaneScheme kScheme>
void RunLanes(const LaneParams<W>& p, const Reference& reference, const SimulationOptions& o,
              int active, std::span<const Recording* const> recordings,
              std::span<const TimedKick> kicks, std::array<LaneEnd, W>* ends) {
  auto run =
      std::make_unique<LaneRun<W, Order, Math, kScheme>>(p, reference, o, active, recordings);
  for (int l = 0; l < W; ++l) run->SetKick(l, kicks[l]);
  run->Advance(run->steps());
  run->Finish();
  for (int l = 0; l < active; ++l) (*ends)[l] = std::move(run->end(l));
}

// The lanes' instantiation for a scheme and a realisation, as a tag.
template <class Order, class Math, LaneScheme kScheme>
struct LaneKind {};

// Calls f(LaneKind<Order, Math, kScheme>{}) for the scheme and the realisation; nothing for a
// realisation W lanes do not instantiate (order-b, order-c and plain need W % 8 == 0).
template <int W, class F>
void VisitLaneKind(Scheme scheme, Arithmetic arithmetic, F&& f) {
  auto by_scheme = [&]<class Order, class Math>() {
    switch (scheme) {
      case Scheme::kStaBoundaryLayer:
        return f(LaneKind<Order, Math, LaneScheme::kBoundaryLayer>{});
      case Scheme::kStaImplicit:
        return f(LaneKind<Order, Math, LaneScheme::kImplicit>{});
      default:
        return f(LaneKind<Order, Math, LaneScheme::kSign>{});
    }
  };
  switch (arithmetic) {
    case Arithmetic::kObserverOrderB:
      if constexpr (W % 8 == 0) by_scheme.template operator()<ObserverOrderB, ScalarMath>();
      return;
    case Arithmetic::kObserverOrderC:
      if constexpr (W % 8 == 0) by_scheme.template operator()<ObserverOrderC, ScalarMath>();
      return;
    case Arithmetic::kVector:
      return by_scheme.template operator()<PlantOrder, VectorMath>();
    default:
      if constexpr (W % 8 == 0) by_scheme.template operator()<PlantOrder, ScalarMath>();
      return;
  }
}

// Lane l of p: configuration c's parameters, taken from the model objects the scalar run builds
// (MakeStaObserver, MakeStaLoop). Precondition: c resolved and valid.
template <int W>
void FillLane(const LoopConfig& c, int l, LaneParams<W>* p) {
  const StaObserver obs = MakeStaObserver(c);
  const ClosedLoop<StaObserver> loop = MakeStaLoop(c);
  const PlantParams& pl = loop.plant();
  p->J[l] = pl.J;
  p->th1[l] = pl.th1;
  p->th2[l] = pl.th2;
  p->mlg[l] = pl.mlg;
  p->vt[l] = pl.vt;
  p->u_max[l] = pl.u_max;
  p->kp[l] = loop.gains().kp;
  p->kv[l] = loop.gains().kv;
  p->kps[l] = obs.kps();
  p->kis[l] = obs.kis();
  p->width[l] = obs.params().layer_width;
  p->prior0[l] = obs.params().prior[0];
  p->prior1[l] = obs.params().prior[1];
  for (int j = 0; j < 4; ++j) p->x0[j][l] = loop.initial_state()[j];
}

// The nominal batch and its checkpoints (LaneDepartures) for one instantiation of the lanes.
template <class Order, class Math, LaneScheme kScheme>
class LaneDeparturesT final : public LaneDepartures {
  static constexpr int W = kDepartureLanes;
  using Run = LaneRun<W, Order, Math, kScheme>;

 public:
  LaneDeparturesT(const LaneParams<W>& p, ReferenceKind kind, const SimulationOptions& o,
                  long every, long* steps)
      : p_(p),
        samples_(EulerGridSamples(kind, o.dt, o.T)),
        reference_(kind, samples_.get()),
        options_(o) {
    // The nominal in every lane: a checkpoint is then a valid start for up to W members.
    auto run = std::make_unique<Run>(p_, reference_, options_, W, RecordingsNone());
    while (run->running() > 0 && run->step() < run->steps()) {
      checkpoints_.push_back(*run);
      run->Advance(run->step() + every);
    }
    run->Finish();
    every_ = every;
    nominal_ = run->end(0).result;
    *steps = run->step();
  }

  const SimulationResult& nominal() const override { return nominal_; }

  std::vector<SimulationResult> RunBatch(std::span<const TimedKick> kicks,
                                         long* steps) const override {
    long first = std::numeric_limits<long>::max();
    for (const TimedKick& k : kicks) first = std::min(first, KickStep(k.t, options_.dt));
    const std::size_t j =
        std::min(static_cast<std::size_t>(first / every_), checkpoints_.size() - 1);
    auto run = std::make_unique<Run>(checkpoints_[j]);
    const long start = run->step();
    run->SetActive(static_cast<int>(kicks.size()));
    for (int l = 0; l < static_cast<int>(kicks.size()); ++l) run->SetKick(l, kicks[l]);
    run->Advance(run->steps());
    run->Finish();
    *steps = run->step() - start;
    std::vector<SimulationResult> out;
    for (int l = 0; l < static_cast<int>(kicks.size()); ++l)
      out.push_back(std::move(run->end(l).result));
    return out;
  }

 private:
  static std::span<const Recording* const> RecordingsNone() { return {}; }

  LaneParams<W> p_;
  std::shared_ptr<const ReferenceSamples> samples_;
  Reference reference_;
  SimulationOptions options_;
  long every_ = 1;
  std::vector<Run> checkpoints_;
  SimulationResult nominal_;
};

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
      if (ResolveConfig(configs[i], options).IsValid(&error) &&
          KickFitsOptions(configs[i].kick, options, &error))
        valid.push_back(i);
  }
  for (int i = 0; i < static_cast<int>(configs.size()); ++i)
    if (std::find(valid.begin(), valid.end(), i) == valid.end())
      out[i] = Simulate(configs[i], options);
  if (valid.empty()) return out;
  const int active = static_cast<int>(valid.size());
  LaneParams<W> p;
  std::array<const Recording*, W> rec{};
  std::array<TimedKick, W> kicks{};
  for (int l = 0; l < W; ++l) {
    const int i = valid[std::min(l, active - 1)];
    const LoopConfig c = ResolveConfig(configs[i], options);
    FillLane(c, l, &p);
    kicks[l] = c.kick;
    if (l < active && i < static_cast<int>(recordings.size())) rec[l] = recordings[i];
  }
  auto ends = std::make_unique<std::array<LaneEnd, W>>();
  // The grid's shared reference table (bit-identical, models/reference_samples.h), as Simulate()
  // reads it for plain: the lanes then look the reference up rather than evaluate it.
  const ReferenceKind kind = configs[valid.front()].reference;
  const std::shared_ptr<const ReferenceSamples> samples =
      EulerGridSamples(kind, options.dt, options.T);
  const Reference reference(kind, samples.get());
  VisitLaneKind<W>(
      configs[valid.front()].scheme, options.arithmetic,
      [&]<class Order, class Math, LaneScheme kScheme>(LaneKind<Order, Math, kScheme>) {
        RunLanes<W, Order, Math, kScheme>(p, reference, options, active, rec, kicks, ends.get());
      });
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

std::unique_ptr<const LaneDepartures> MakeLaneDepartures(const LoopConfig& base,
                                                         const SimulationOptions& options,
                                                         long every, long* steps) {
  const LoopConfig c = ResolveConfig(base, options);
  if (!options.IsValid(nullptr) || !c.IsValid(nullptr) || c.kick.active() ||
      !LanesSupport(std::span(&c, 1), options, nullptr))
    return nullptr;
  if (options.arithmetic == Arithmetic::kVector && !vector_abi::Available()) return nullptr;
  constexpr int W = kDepartureLanes;
  LaneParams<W> p;
  for (int l = 0; l < W; ++l) FillLane(c, l, &p);
  std::unique_ptr<const LaneDepartures> out;
  VisitLaneKind<W>(
      c.scheme, options.arithmetic,
      [&]<class Order, class Math, LaneScheme kScheme>(LaneKind<Order, Math, kScheme>) {
        out = std::make_unique<LaneDeparturesT<Order, Math, kScheme>>(p, c.reference, options,
                                                                      every, steps);
      });
  return out;
}

}  // namespace obsverify
