#include "solvers/systems/relay_model.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <string>

#include "models/field_message.h"
#include "solvers/integrators/fixed_step_integrator.h"
#include "solvers/integrators/fixed_step_simulator.h"
#include "solvers/integrators/odeint_fixed_step.h"
#include "solvers/integrators/simulate_system.h"
#include "solvers/solver_registry.h"
#include "solvers/systems/table_model_config.h"

namespace obsverify {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// ise = int x^2 dt over the window.
struct RelayIntegrand {
  static constexpr int kSize = 1;
  std::array<double, kSize> operator()(double /*t*/, const RelayOutputs& out) const {
    return {out.x * out.x};
  }
  template <class State, int kN>
  void Linearize(double /*t*/, const State& x, const RelayOutputs& /*out*/,
                 const Linearization<kN>& /*lin*/, IntegrandJacobian<kSize, kN>* jac) const {
    jac->dgdx[0][0] = 2.0 * x[0];
    jac->dgdt[0] = 0.0;
  }
};

// The implicit Euler map of the relay on the euler grid (RelayImplicitStep); the outputs of a
// step are those at t_k with the relay term the step applied.
template <class System>
class RelayImplicitEulerIntegrator final
    : public FixedStepIntegrator<RelayImplicitEulerIntegrator<System>, System> {
  using Base = FixedStepIntegrator<RelayImplicitEulerIntegrator<System>, System>;
  friend Base;

 public:
  using State = typename Base::State;
  using Outputs = typename Base::Outputs;
  using Base::Base;
  static constexpr int kOrder = 1;

 protected:
  Outputs DoStep(double t, double h, State& x) {
    Outputs out;
    out.x = x[0];
    out.d = this->dynamics().Disturbance(t);
    this->CountRhs();
    out.u = RelayImplicitStep(this->dynamics().k(), h, out.d, &x[0]);
    return out;
  }
};

// Every sample of a run: the path metrics (sups, variation, the first zero, the invariant)
// read all of them, and the caller's recording gets the first sample at or after each
// multiple of its `every` (as solvers/loop/run_sample_tap.h does for the pendulum).
class RelayTap {
 public:
  RelayTap(const SimulationOptions& o, const ModelRecording* recording)
      : from_(o.t_from),
        span_(o.T - o.t_from),
        user_(recording != nullptr && recording->sink ? recording : nullptr),
        every_(user_ != nullptr ? user_->every : 0) {}

  void operator()(const BasicTrajectorySample<RelayOutputs>& s) {
    const double x = s.x[0];
    if (x == 0.0 && std::isnan(zero_time_)) {
      zero_time_ = s.t;
      zero_index_ = count_;
    }
    if (!std::isnan(zero_time_) && x != 0.0 && std::isnan(departed_at_)) departed_at_ = s.t;
    ++count_;
    x_end_ = x;
    if (!(s.t < from_) || from_ - s.t <= 1e-12 * std::max(1.0, from_)) {
      x_sup_ = std::max(x_sup_, std::abs(x));
      x_min_ = std::min(x_min_, x);
      x_max_ = std::max(x_max_, x);
      if (window_count_ > 0) tv_ += std::abs(s.out.u - u_prev_);
      u_prev_ = s.out.u;
      ++window_count_;
    }
    if (user_ == nullptr) return;
    if (every_ > 0) {
      if (s.t < next_ - 1e-9 * every_) return;
      while (next_ <= s.t + 1e-9 * every_) next_ += every_;
    }
    const std::array<double, 2> outputs{s.out.u, s.out.d};
    user_->sink(ModelSample{s.t, s.x, outputs});
  }

  BasicRecording<RelayOutputs> AsRecording() {
    BasicRecording<RelayOutputs> all;
    all.every = 0;
    all.sink = [this](const BasicTrajectorySample<RelayOutputs>& s) { (*this)(s); };
    return all;
  }

  // fixed_step: the sample index is the grid index.
  void Fill(bool fixed_step, ModelRunResult* r) const {
    std::vector<double>& m = r->metrics;
    m.assign(kRelayMetricCount, kNaN);
    if (window_count_ > 0) {
      m[kRelayXSup] = x_sup_;
      m[kRelayXPp] = x_max_ - x_min_;
      m[kRelayUTv] = tv_ / span_;
    }
    if (count_ > 0) m[kRelayXEnd] = x_end_;
    m[kRelayZeroTime] = zero_time_;
    if (fixed_step && !std::isnan(zero_time_)) m[kRelayZeroStep] = static_cast<double>(zero_index_);
    r->on_invariant = !std::isnan(zero_time_) && std::isnan(departed_at_);
    r->departed_at = departed_at_;
  }

 private:
  double from_, span_;
  const ModelRecording* user_;
  double every_;
  double next_ = 0;
  long count_ = 0, window_count_ = 0, zero_index_ = -1;
  double zero_time_ = kNaN, departed_at_ = kNaN, x_end_ = kNaN;
  double x_sup_ = 0, x_min_ = std::numeric_limits<double>::infinity(),
         x_max_ = -std::numeric_limits<double>::infinity(), tv_ = 0, u_prev_ = 0;
};

ModelRunResult Failed(std::string message) {
  ModelRunResult r;
  r.status = SimulationStatus::kFailed;
  r.message = std::move(message);
  r.metrics.assign(kRelayMetricCount, kNaN);
  return r;
}

// The run on the solver the options name, the kick applied on the fixed-step grid.
IntegrationResult<1> Run(const RelaySystem& sys, bool implicit_map, const SimulationOptions& o,
                         const TimedKick& kick, RelayTap* tap) {
  const RelayIntegrand g;
  switch (*ParseSolver(o.solver)) {
    case SolverId::kEuler:
      if (implicit_map) {
        return SimulateFixedStepEverySample<RelayImplicitEulerIntegrator>(sys, o, g, *tap, kick);
      }
      return SimulateFixedStepEverySample<EulerIntegrator>(sys, o, g, *tap, kick);
    case SolverId::kOdeintEuler:
      return SimulateFixedStepEverySample<OdeintEulerIntegrator>(sys, o, g, *tap, kick);
    case SolverId::kRk4:
      return SimulateFixedStepEverySample<Rk4Integrator>(sys, o, g, *tap, kick);
    default:
      break;
  }
  const BasicRecording<RelayOutputs> all = tap->AsRecording();
  return SimulateSystem(sys, o, g, &all);
}

}  // namespace

bool RelayFitsOptions(const RelayConfig& c, const TimedKick& kick, const SimulationOptions& o,
                      std::string* error) {
  if (!o.IsValid(error)) return false;
  const SolverId id = *ParseSolver(o.solver);
  if (id == SolverId::kSampled) {
    *error = MissingCapability(RelayModel(), "plant/controller split", false, "solver sampled");
    return false;
  }
  if (!KickFitsOptions(kick, o, error)) return false;
  if (c.scheme == RelayScheme::kBl && std::isnan(o.dt)) {
    *error = FieldMessage("SimulationOptions::dt",
                          "the boundary layer needs the step for its width phi = nu h, also "
                          "under solver " +
                              o.solver);
    return false;
  }
  const bool sign = c.scheme == RelayScheme::kSign ||
                    (c.scheme == RelayScheme::kImplicit && id != SolverId::kEuler);
  if (sign && Info(id).kind == SolverKind::kAdaptive && id != SolverId::kCvodeBdf &&
      id != SolverId::kCvodeAdams) {
    // Measured: dopri5 at the default tolerances spends its 5e6 steps before t = 1.1 of a
    // 2 s run, each step crossing x = 0 once its size is down to the tolerance.
    *error = "scheme " + std::string(RelaySchemeName(c.scheme)) + " under solver " + o.solver +
             ": x' is discontinuous at x = 0, and an error-controlled solver without event "
             "location shrinks its steps there to the tolerance; use cvode-bdf or cvode-adams "
             "(x = 0 located as a root, then Filippov sliding), a fixed-step solver, or scheme bl";
    return false;
  }
  error->clear();
  return true;
}

ModelRunResult SimulateRelay(const RelayConfig& c, const TimedKick& kick,
                             const SimulationOptions& o, const ModelRecording* recording) {
  std::string error;
  if (!RelayFitsOptions(c, kick, o, &error)) return Failed(error);
  const SolverId id = *ParseSolver(o.solver);
  const double phi = c.scheme == RelayScheme::kBl ? c.nu * o.dt : kNaN;
  const bool implicit_map = c.scheme == RelayScheme::kImplicit && id == SolverId::kEuler;
  RelayScheme realised = c.scheme;
  std::string note;
  if (c.scheme == RelayScheme::kImplicit && !implicit_map) {
    realised = RelayScheme::kSign;
    note = "solver " + o.solver +
           " integrates the continuous-time system, which for implicit is the relay with sign "
           "(docs/model.md, \"The relay model\")";
  }
  const RelaySystem sys(c, implicit_map ? RelayScheme::kImplicit : realised, phi);
  RelayTap tap(o, recording);
  const IntegrationResult<1> run = Run(sys, implicit_map, o, kick, &tap);
  ModelRunResult r = ModelOutcome(run);
  r.note = note;
  tap.Fill(Info(id).kind == SolverKind::kFixedStep, &r);
  r.metrics[kRelayIse] = run.integrals[0];
  if (!run.ok()) {
    r.metrics.assign(kRelayMetricCount, kNaN);
    r.on_invariant = false;
  }
  return r;
}

const Model& RelayModel() {
  static const Model model = [] {
    Model m;
    m.name = "relay";
    m.description = "the relay x' = -k sign(x) + d_amp sin(d_freq t), canonical chattering example";
    m.parameters = RowsOf(RelayParameters());
    m.schemes = {"sign", "bl", "implicit"};
    m.states = {{"x", true, "the relay's state"}};
    m.outputs = {"u", "d"};
    m.metrics = {
        {"ise", "s", "integral of x^2 over the window (docs/model.md, \"The relay model\")"},
        {"x_sup", "", "sup |x| over the window's samples"},
        {"x_pp", "", "peak to peak max x - min x over the window's samples"},
        {"u_tv", "1/s^2", "total variation of u = -k sigma over the window, per second"},
        {"x_end", "", "x(T)"},
        {"zero_time", "s", "time of the first sample with x == 0 exactly (whole run)"},
        {"zero_step", "", "grid index of that sample (fixed-step solvers)"},
    };
    m.invariant = InvariantInfo{
        "x = 0",
        "once reached, x stays exactly 0 to T (on_invariant); departed_at: first sample off it"};
    m.capabilities.switching_surfaces = true;
    m.capabilities.sliding = true;
    m.capabilities.jacobian = true;
    m.make = []() -> std::unique_ptr<ModelConfig> {
      ModelFunctions<RelayConfig> f;
      f.valid = &RelayConfigIsValid;
      f.simulate = &SimulateRelay;
      f.fits = &RelayFitsOptions;
      return std::make_unique<TableModelConfig<RelayConfig>>(&RelayModel(), RelayParameters(), f);
    };
    return m;
  }();
  return model;
}

}  // namespace obsverify
