#include "replay/replay.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <tuple>
#include <utility>

#include "models/field_message.h"
#include "models/held_input_plant.h"
#include "models/ii_observer.h"
#include "models/loop_config.h"
#include "models/rig_parameters.h"
#include "models/sampled_observer.h"
#include "models/sta_implicit_observer.h"
#include "models/sta_observer.h"
#include "replay/rig_metrics.h"
#include "solvers/integrators/system_advancer.h"
#include "solvers/integrators/system_step.h"
#include "solvers/solver_registry.h"

namespace obsverify {
namespace {

const std::vector<std::string> kObservers{"sta-sign", "sta-bl", "sta-implicit", "ii", "fd"};

// Advances a held-input system over one sample interval [t0, t0 + h] with the solver `id`
// (parsed once by the registry, solvers/solver_registry.h): euler and rk4 take one step of h, the
// sample period itself (not a difference of time stamps: 0.006 - 0.004 != 0.002 in binary), so
// euler is exactly the rig's update; the adaptive solvers and CVODE go through the shared
// SystemAdvancer, restarted at every sample because the held inputs jump there.
template <class System>
class IntervalSolver {
 public:
  using State = typename System::State;

  // Precondition: Info(id).one_step_per_interval or Info(id).advances_intervals.
  IntervalSolver(const System& sys, SolverId id, const ReplayOptions& o) : sys_(sys), id_(id) {
    if (!Info(id).one_step_per_interval) {
      advancer_.emplace(sys,
                        AdvanceOptions{std::string(SolverName(id)), o.rtol, o.atol, o.max_steps});
    }
  }

  bool Advance(State& x, double t0, double h) {
    if (advancer_) {
      if (!advancer_->Advance(x, t0, t0 + h)) {
        error_ = advancer_->error();
        return false;
      }
    } else {
      ++fixed_.steps;
      if (id_ == SolverId::kEuler) {
        EulerSystemStep(sys_, x, t0, h);
        fixed_.rhs_evals += 1;
      } else {
        rk4_.Step(sys_, x, t0, h);
        fixed_.rhs_evals += 4;
      }
    }
    for (double xi : x) {
      if (!std::isfinite(xi)) {
        error_ = fmt::format("state became non-finite at t = {} s", t0 + h);
        return false;
      }
    }
    return true;
  }

  SolverStatistics statistics() const { return advancer_ ? advancer_->statistics() : fixed_; }
  const std::string& error() const { return error_; }

 private:
  const System& sys_;
  SolverId id_;
  std::optional<SystemAdvancer<System>> advancer_;
  Rk4SystemStepper<std::tuple_size_v<State>> rk4_;
  SolverStatistics fixed_;
  std::string error_;
};

struct Resolved {
  PlantParams model;
  ControlGains gains;
  double L, nu, k1;
  std::array<double, 2> gamma, thh_0, prior;
};

Resolved Resolve(const RigLog& log, const ReplayOptions& o) {
  const RigLogMetadata& m = log.meta;
  const PlantParams rig = PlantParams::Rig();
  Resolved r;
  r.model = rig;
  r.model.J = o.J.value_or(m.J.value_or(rig.J));
  r.model.th1 = o.b.value_or(m.b.value_or(rig.th1));
  r.model.th2 = o.c.value_or(m.c.value_or(rig.th2));
  r.model.vt = o.vt.value_or(m.vt.value_or(rig.vt));
  r.gains = {o.kp.value_or(m.kp.value_or(kPaperRig.kp)),
             o.kv.value_or(m.kv.value_or(kPaperRig.kv))};
  r.L = o.L.value_or(m.L.value_or(kPaperRig.L));
  r.nu = o.nu.value_or(m.nu.value_or(kPaperRig.nu));
  r.k1 = o.k1.value_or(m.k1.value_or(kPaperRig.k1));
  r.gamma = o.gamma.value_or(m.gamma.value_or(kPaperRig.gamma));
  r.thh_0 = o.thh_0.value_or(m.thh_0.value_or(kPaperRig.thh_0));
  r.prior = o.prior.value_or(m.prior.value_or(std::array<double, 2>{r.model.th1, r.model.th2}));
  return r;
}

LoopConfig ObserverConfig(const Resolved& r, Scheme scheme, double dt) {
  LoopConfig c;
  c.scheme = scheme;
  c.plant = r.model;
  c.gains = r.gains;
  c.L = r.L;
  c.nu = r.nu;
  c.layer_h = dt;
  c.prior = r.prior;
  c.k1 = r.k1;
  c.gamma = r.gamma;
  c.thh_0 = r.thh_0;
  return c;
}

// What every run shares: the log, its smoothed velocity and the comparison window.
struct Context {
  const RigLog& log;
  const ReplayOptions& options;
  const Resolved& resolved;
  double dt;              // sample period
  std::vector<double> y;  // position, rad
  std::vector<double> w;  // smoothed velocity
  std::optional<std::vector<ReferenceSample>> reference;
  std::size_t compare_begin = 0, compare_end = 0;  // [begin, end): smoothed velocity trusted
  std::size_t spectrum_begin = 0;
};

void CompareVelocity(const Context& ctx, const std::vector<double>& v, ReplayRun* run) {
  double s = 0, mx = 0;
  for (std::size_t k = ctx.compare_begin; k < ctx.compare_end; ++k) {
    const double e = v[k] - ctx.w[k];
    s += e * e;
    mx = std::max(mx, std::abs(e));
  }
  const double n =
      static_cast<double>(std::max<std::size_t>(1, ctx.compare_end - ctx.compare_begin));
  run->velocity_rms_error = std::sqrt(s / n);
  run->velocity_max_error = mx;
}

void FinishControl(const Context& ctx, const std::vector<double>& u, ReplayRun* run) {
  const std::vector<FrequencyBand> bands = PaperBands(ctx.log.meta.sample_period);
  if (!ctx.reference) return;
  double s = 0, isc = 0;
  for (std::size_t k = 0; k < u.size(); ++k) {
    const double e = u[k] - ctx.log.duty[k];
    s += e * e;
    if (k + 1 < u.size())
      isc += 0.5 * (ctx.log.t[k + 1] - ctx.log.t[k]) * (u[k] * u[k] + u[k + 1] * u[k + 1]);
  }
  run->control_rms_vs_log = std::sqrt(s / static_cast<double>(u.size()));
  run->isc_replayed = isc;
  run->bands = BandEnergies(std::span<const double>(u).subspan(ctx.spectrum_begin),
                            ctx.log.meta.sample_period, bands);
}

double Control(const Context& ctx, std::size_t k, const ObserverEstimate& est) {
  return ctx.reference
             ? ControlAt(ctx.resolved.model, ctx.resolved.gains, ctx.y[k], est, (*ctx.reference)[k])
             : 0.0;
}

// A run's per-sample values must be numbers: an estimate or a control that left the finite
// doubles (an overflowed state or gain) makes every figure of the run meaningless.
bool FiniteSample(const char* what, double x, double t, ReplayRun* run) {
  if (std::isfinite(x)) return true;
  run->status = SimulationStatus::kFailed;
  run->message = fmt::format("{} became non-finite ({}) at t = {} s", what, x, t);
  return false;
}

// The first figure of a completed run that is not a finite number, or nullptr. A figure
// overflows when its intermediate does (a squared error beyond ~1.3e154 sums to inf), so a
// run whose errors are at the overflow scale is caught here even where its state stayed finite.
const char* NonFiniteFigure(const ReplayRun& r) {
  const std::pair<const char*, std::optional<double>> figures[] = {
      {"velocity_rms_error", r.velocity_rms_error}, {"velocity_max_error", r.velocity_max_error},
      {"position_rms_error", r.position_rms_error}, {"position_max_error", r.position_max_error},
      {"control_rms_vs_log", r.control_rms_vs_log}, {"isc_replayed", r.isc_replayed},
  };
  for (const auto& [name, x] : figures)
    if (x && !std::isfinite(*x)) return name;
  if (r.bands) {
    if (!std::isfinite(r.bands->total)) return "spectrum.total";
    for (const BandEnergy& b : r.bands->bands)
      if (!std::isfinite(b.energy) || !std::isfinite(b.fraction)) return "spectrum band energy";
  }
  return nullptr;
}

// Marks a run ok, unless one of its figures is not finite: then it failed, naming the figure,
// and keeps none of them (a failed run has no figures, as docs/cli.md §19 says).
void Complete(ReplayRun* run) {
  if (const char* figure = NonFiniteFigure(*run)) {
    run->status = SimulationStatus::kFailed;
    run->message = fmt::format(
        "{} is not finite: the run's values overflow the doubles (a gain, model parameter or "
        "logged value at the overflow scale)",
        figure);
    run->velocity_rms_error = run->velocity_max_error = std::numeric_limits<double>::quiet_NaN();
    run->position_rms_error.reset();
    run->position_max_error.reset();
    run->control_rms_vs_log.reset();
    run->isc_replayed.reset();
    run->bands.reset();
    return;
  }
  run->status = SimulationStatus::kOk;
  run->message = "ok";
}

template <class Observer>
ReplayRun RunObserver(const Context& ctx, const std::string& name, const Observer& observer,
                      typename SampledObserver<Observer>::State z, SolverId solver) {
  ReplayRun run;
  run.observer = name;
  run.solver = SolverName(solver);
  const std::size_t n = ctx.log.size();
  SampledObserver<Observer> so(observer);
  IntervalSolver<SampledObserver<Observer>> advance(so, solver, ctx.options);
  std::vector<double> v(n), u(n);
  for (std::size_t k = 0; k < n; ++k) {
    const ObserverEstimate est = so.Estimate(ctx.y[k], z);
    v[k] = est.v;
    u[k] = Control(ctx, k, est);
    if (!FiniteSample("velocity estimate", v[k], ctx.log.t[k], &run) ||
        !FiniteSample("replayed control", u[k], ctx.log.t[k], &run)) {
      run.stats = advance.statistics();
      return run;
    }
    if (k + 1 == n) break;
    so.set_inputs(ctx.y[k], ctx.log.duty[k]);
    if (!advance.Advance(z, ctx.log.t[k], ctx.dt)) {
      run.status = SimulationStatus::kFailed;
      run.message = "observer: " + advance.error();
      if (name == "sta-sign")
        run.message +=
            " (expected: under a held measurement the sign STA reaches its sliding set eo = 0 "
            "inside the sample interval, where its right-hand side switches without end; a "
            "smooth solver cannot step through that, only a fixed step can)";
      run.stats = advance.statistics();
      return run;
    }
  }
  run.stats = advance.statistics();
  CompareVelocity(ctx, v, &run);
  FinishControl(ctx, u, &run);
  Complete(&run);
  return run;
}

// The implicit STA (docs/model.md §1.5) as the rig would run it: a discrete map, not an ODE,
// so it has no solver. Each sample's update takes the next logged position as x1+ and the duty
// held over the interval, exactly the sampled-data step (M16)-(M18).
ReplayRun RunImplicitSta(const Context& ctx, const StaObserver& obs) {
  ReplayRun run;
  run.observer = "sta-implicit";
  run.solver = "none";
  const std::size_t n = ctx.log.size();
  const auto z0 = obs.InitialState(ctx.y[0], 0.0);
  std::array<double, 2> z{z0[0], z0[1]};
  std::vector<double> v(n), u(n);
  for (std::size_t k = 0; k < n; ++k) {
    const ObserverEstimate est = obs.Estimate(ctx.y[k], std::span<const double, 2>(z));
    v[k] = est.v;
    u[k] = Control(ctx, k, est);
    if (!FiniteSample("observer state", z[0], ctx.log.t[k], &run) ||
        !FiniteSample("observer state", z[1], ctx.log.t[k], &run) ||
        !FiniteSample("velocity estimate", v[k], ctx.log.t[k], &run) ||
        !FiniteSample("replayed control", u[k], ctx.log.t[k], &run)) {
      run.stats.steps = static_cast<long>(k);
      return run;
    }
    if (k + 1 == n) break;
    std::array<double, 2> next{};
    ImplicitStaStep(obs, ctx.resolved.model, ctx.log.t[k + 1] - ctx.log.t[k], ctx.y[k], z[0], z[1],
                    ctx.log.duty[k], ctx.y[k + 1], next.data());
    z = next;
  }
  run.stats.steps = static_cast<long>(n);
  CompareVelocity(ctx, v, &run);
  FinishControl(ctx, u, &run);
  Complete(&run);
  return run;
}

ReplayRun RunFiniteDifference(const Context& ctx) {
  ReplayRun run;
  run.observer = "fd";
  run.solver = "none";
  const std::size_t n = ctx.log.size();
  const double dt = ctx.log.meta.sample_period;
  std::vector<double> v(n, 0.0), u(n);
  for (std::size_t k = 0; k < n; ++k) {
    if (k > 0) v[k] = (ctx.y[k] - ctx.y[k - 1]) / dt;
    const ObserverEstimate est{v[k], ctx.resolved.prior[0], ctx.resolved.prior[1],
                               std::tanh(ctx.resolved.model.vt * v[k])};
    u[k] = Control(ctx, k, est);
    if (!FiniteSample("replayed control", u[k], ctx.log.t[k], &run)) {
      run.stats.steps = static_cast<long>(k);
      return run;
    }
  }
  run.stats.steps = static_cast<long>(n);
  CompareVelocity(ctx, v, &run);
  FinishControl(ctx, u, &run);
  Complete(&run);
  return run;
}

ReplayRun RunModel(const Context& ctx, SolverId solver) {
  ReplayRun run;
  run.observer = "model";
  run.solver = SolverName(solver);
  const std::size_t n = ctx.log.size();
  const std::size_t m = static_cast<std::size_t>(ctx.log.meta.latency_samples());
  const HeldInputPlant::State x0{ctx.y[0], ctx.options.initial_velocity.value_or(ctx.w[0])};
  HeldInputPlant model(ctx.resolved.model, Reference(), x0);
  HeldInputPlant::State x = x0;
  IntervalSolver<HeldInputPlant> advance(model, solver, ctx.options);
  std::vector<double> v(n);
  double se = 0, emax = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const double e = x[0] - ctx.y[k];
    se += e * e;
    emax = std::max(emax, std::abs(e));
    v[k] = x[1];
    if (k + 1 == n) break;
    // Before the first logged duty reaches the plant the rig was at rest: input 0.
    model.set_input(k >= m ? ctx.log.duty[k - m] : 0.0);
    if (!advance.Advance(x, ctx.log.t[k], ctx.dt)) {
      run.status = SimulationStatus::kFailed;
      run.message = "model: " + advance.error();
      run.stats = advance.statistics();
      return run;
    }
  }
  run.stats = advance.statistics();
  run.position_rms_error = std::sqrt(se / static_cast<double>(n));
  run.position_max_error = emax;
  CompareVelocity(ctx, v, &run);
  run.bands = BandEnergies(std::span<const double>(ctx.log.duty).subspan(ctx.spectrum_begin),
                           ctx.log.meta.sample_period, PaperBands(ctx.log.meta.sample_period));
  Complete(&run);
  return run;
}

}  // namespace

std::vector<std::string> ReplaySolvers() {
  std::vector<std::string> names;
  for (const SolverInfo& s : Solvers())
    if (s.one_step_per_interval) names.emplace_back(s.name);
  for (SolverId id : AdvanceSolvers()) names.emplace_back(SolverName(id));
  return names;
}

std::vector<std::string> DefaultReplaySolvers() {
  std::vector<std::string> names;
  for (SolverId id : {SolverId::kEuler, SolverId::kRk4, SolverId::kDopri5, SolverId::kCvodeBdf})
    names.emplace_back(SolverName(id));
  return names;
}

bool ReplayOptions::IsValid(std::string* error) const {
  auto fail = [&](std::string msg) {
    if (error != nullptr) *error = std::move(msg);
    return false;
  };
  auto check = [&](bool ok, std::string_view field, const std::optional<double>& x,
                   std::string_view problem) {
    return ok || !x || fail(FieldMessage(field, *x, problem));
  };
  auto positive = [&](std::string_view field, const std::optional<double>& x) {
    return check(!x || (std::isfinite(*x) && *x > 0), field, x, "must be > 0");
  };
  auto non_negative = [&](std::string_view field, const std::optional<double>& x) {
    return check(!x || (std::isfinite(*x) && *x >= 0), field, x, "must be >= 0");
  };
  auto finite = [&](std::string_view field, const std::optional<double>& x) {
    return check(!x || std::isfinite(*x), field, x, "must be finite");
  };
  if (!positive("ReplayOptions::J", J) || !non_negative("ReplayOptions::b", b) ||
      !non_negative("ReplayOptions::c", c) || !positive("ReplayOptions::vt", vt) ||
      !finite("ReplayOptions::kp", kp) || !finite("ReplayOptions::kv", kv) ||
      !positive("ReplayOptions::L", L) || !positive("ReplayOptions::nu", nu) ||
      !positive("ReplayOptions::k1", k1) ||
      !finite("ReplayOptions::spectrum_from", spectrum_from) ||
      !finite("ReplayOptions::initial_velocity", initial_velocity) ||
      !positive("ReplayOptions::rtol", rtol) || !positive("ReplayOptions::atol", atol))
    return false;
  if (max_steps < 1)
    return fail(
        FieldMessage("ReplayOptions::max_steps", static_cast<double>(max_steps), "must be >= 1"));
  for (const std::string& o : observers)
    if (std::find(kObservers.begin(), kObservers.end(), o) == kObservers.end())
      return fail(FieldMessage("ReplayOptions::observers", o,
                               "unknown observer (sta-sign, sta-bl, sta-implicit, ii, fd)"));
  const std::vector<std::string> known = ReplaySolvers();
  for (const std::string& s : solvers) {
    if (std::find(known.begin(), known.end(), s) == known.end()) {
      std::string names;
      for (const std::string& k : known) names += (names.empty() ? "" : ", ") + k;
      return fail(
          FieldMessage("ReplayOptions::solvers", s, "unknown solver (known: " + names + ")"));
    }
  }
  return true;
}

ReplayResult Replay(const RigLog& log, const ReplayOptions& options) {
  const Resolved resolved = Resolve(log, options);
  const double dt = log.meta.sample_period;
  Context ctx{log, options, resolved, dt, log.PositionRad(), {}, LogReference(log), 0, 0, 0};
  ctx.w = SmoothedDerivative(ctx.y, dt, options.smoothing, 1);
  const std::size_t n = log.size();
  const std::size_t reach =
      std::min(n / 2, static_cast<std::size_t>(std::lround(options.smoothing.half_width / dt)));
  ctx.compare_begin = reach;
  ctx.compare_end = std::max(reach + 1, n - reach);
  ctx.spectrum_begin = static_cast<std::size_t>(
      std::lower_bound(log.t.begin(), log.t.end(), options.spectrum_from) - log.t.begin());
  if (ctx.spectrum_begin + 2 > n) ctx.spectrum_begin = 0;  // a log shorter than the offset

  ReplayResult result;
  result.samples = n;
  result.sample_period = dt;
  result.t_begin = log.t.front();
  result.t_end = log.t.back();
  result.latency_samples = log.meta.latency_samples();
  result.model = resolved.model;
  result.gains = resolved.gains;
  result.L = resolved.L;
  result.nu = resolved.nu;
  result.k1 = resolved.k1;
  result.gamma = resolved.gamma;
  result.thh_0 = resolved.thh_0;
  result.prior = resolved.prior;
  result.log_metrics = LogTrackingMetrics(log);
  result.log_bands = BandEnergies(std::span<const double>(log.duty).subspan(ctx.spectrum_begin), dt,
                                  PaperBands(dt));

  // The names were checked by IsValid(); parsed here, once.
  std::vector<SolverId> solvers;
  for (const std::string& s : options.solvers.empty() ? DefaultReplaySolvers() : options.solvers)
    solvers.push_back(*ParseSolver(s));
  for (const std::string& name : options.observers) {
    if (name == "fd") {
      result.runs.push_back(RunFiniteDifference(ctx));
      continue;
    }
    const Scheme scheme = *ParseScheme(name);
    const LoopConfig c = ObserverConfig(resolved, scheme, dt);
    if (scheme == Scheme::kStaImplicit) {
      result.runs.push_back(RunImplicitSta(ctx, MakeStaObserver(c)));
      continue;
    }
    for (SolverId solver : solvers) {
      if (IsSta(scheme)) {
        const StaObserver obs = MakeStaObserver(c);
        const auto z0 = obs.InitialState(ctx.y[0], 0.0);
        result.runs.push_back(RunObserver(ctx, name, obs, {z0[0], z0[1]}, solver));
      } else {
        const IiObserver obs = MakeIiObserver(c);
        result.runs.push_back(
            RunObserver(ctx, name, obs, obs.InitialState(ctx.y[0], 0.0, c.thh_0), solver));
      }
    }
  }
  for (SolverId solver : solvers) result.runs.push_back(RunModel(ctx, solver));
  return result;
}

}  // namespace obsverify
