// A reusable primitive: integrate ANY system with the Boost.Odeint signature
//     void operator()(const State& x, State& dxdt, double t) const,   State = std::array<double, N>
// from t0 to t1 with a named solver, accurately, and again from t1 to t2, and so on.
//
// It is what a sampled-data loop needs between two samples: the sampled mode of the closed
// loop (solvers/integrators/sampled_simulator.h) integrates the plant under the held controller
// output; rig replay integrates a rig plant (models/held_input_plant.h with PlantParams::Rig())
// driven by a recorded duty held over each log period. Typical use:
//
//     HeldInputPlant plant(PlantParams::Rig(), Reference(ReferenceKind::kMultisine), {0, 0});
//     SystemAdvancer<HeldInputPlant> advancer(plant, {.solver = "cvode-bdf"});
//     HeldInputPlant::State x = plant.initial_state();
//     for (k = 0; k < n; ++k) {
//       plant.set_input(duty[k]);                        // held over [t_k, t_{k+1})
//       if (!advancer.Advance(x, t[k], t[k + 1])) { report advancer.error(); break; }
//     }
//     advancer.statistics();                             // steps, rhs_evals, ... summed
//
// Semantics of Advance(x, t0, t1): the solver restarts at t0 (its step history is dropped, so
// an input that jumped at t0 is handled exactly, never smoothed over) and stops exactly at t1
// (never integrates past it: the system is not evaluated beyond t1). The advancer keeps a
// reference to the system, which the caller may change between calls (the held input); the
// solver's memory is allocated on the first call and reused afterwards (CVODE is re-initialised
// with CVodeReInit, odeint's stepper reset), nothing is allocated per step.
//
// Solvers: cvode-bdf, cvode-adams (CVODES, Newton + dense, difference-quotient Jacobian),
// dopri5, cash-karp54 (Boost.Odeint controlled steppers on std::array). On failure Advance()
// returns false, error() says why and when (SUNDIALS flag name for CVODE), and x holds the
// state where the solver stopped.
#pragma once

#include <fmt/format.h>
#include <nvector/nvector_serial.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <tuple>
#include <variant>

#include "solvers/integrators/cvode_callbacks.h"
#include "solvers/integrators/cvode_session.h"
#include "solvers/integrators/odeint_steppers.h"
#include "solvers/integrators/run_outcome.h"
#include "solvers/simulation_result.h"
#include "solvers/solver_registry.h"

namespace obsverify {

struct AdvanceOptions {
  std::string solver = "cvode-bdf";
  double rtol = 1e-10;
  double atol = 1e-12;
  long max_steps = 1'000'000;  // per Advance() call
};

template <class S>
concept OdeintSystem = requires(const S& s, const typename S::State& x, typename S::State& d,
                                double t) {
  s(x, d, t);
  std::tuple_size<typename S::State>::value;
};

template <OdeintSystem System>
class SystemAdvancer {
 public:
  using State = typename System::State;
  static constexpr int kN = static_cast<int>(std::tuple_size<State>::value);

  // The solver name is parsed here, once (solvers/solver_registry.h); Advance() dispatches on
  // the stepper the variant holds.
  SystemAdvancer(const System& system, AdvanceOptions options)
      : sys_(system), opt_(std::move(options)) {
    const std::optional<SolverId> id = ParseSolver(opt_.solver);
    if (!id || !Info(*id).advances_intervals) {
      error_ = "unknown plant solver '" + opt_.solver + "'";
    } else if (!(opt_.rtol > 0) || !(opt_.atol > 0)) {
      error_ = "plant solver tolerances must be > 0";
    } else {
      switch (*id) {
        case SolverId::kDopri5:
          stepper_.template emplace<OdeintStepper<Dopri5>>();
          break;
        case SolverId::kCashKarp54:
          stepper_.template emplace<OdeintStepper<CashKarp>>();
          break;
        case SolverId::kCvodeAdams:
          stepper_.template emplace<CvodeStepper>(CvodeMethod::kAdams);
          break;
        default:  // advances_intervals: kCvodeBdf
          stepper_.template emplace<CvodeStepper>(CvodeMethod::kBdf);
          break;
      }
    }
  }
  SystemAdvancer(const SystemAdvancer&) = delete;  // CVODE holds a pointer to this
  SystemAdvancer& operator=(const SystemAdvancer&) = delete;

  bool ok() const { return error_.empty(); }
  const std::string& error() const { return error_; }

  // Statistics summed over all calls.
  SolverStatistics statistics() const {
    SolverStatistics s = std::visit([](const auto& st) { return StatisticsOf(st); }, stepper_);
    s.rhs_evals = rhs_;
    return s;
  }

  bool Advance(State& x, double t0, double t1) {
    if (!ok()) return false;
    if (!(t1 > t0)) {
      error_ = fmt::format("Advance needs t1 > t0 (got [{:.9g}, {:.9g}])", t0, t1);
      return false;
    }
    return std::visit([&](auto& st) { return AdvanceWith(st, x, t0, t1); }, stepper_);
  }

 private:
  struct Counted {  // pointer-sized functor: odeint copies the system it is given
    const SystemAdvancer* self;
    void operator()(const State& x, State& d, double t) const {
      self->sys_(x, d, t);
      ++self->rhs_;
    }
  };
  using Dopri5 = decltype(boost::numeric::odeint::make_controlled(
      1.0, 1.0, boost::numeric::odeint::runge_kutta_dopri5<State>()));
  using CashKarp = decltype(boost::numeric::odeint::make_controlled(
      1.0, 1.0, boost::numeric::odeint::runge_kutta_cash_karp54<State>()));

  // An odeint controlled stepper, created at the first interval.
  template <class Controlled>
  struct OdeintStepper {
    std::optional<Controlled> controlled;
    SolverStatistics stats;
    double dt = 0;  // last step size, the next interval's first trial
  };
  // A CVODES session, created at the first interval (it needs t0 and x).
  struct CvodeStepper {
    explicit CvodeStepper(CvodeMethod m) : method(m) {}
    CvodeMethod method;
    std::optional<CvodeSession> session;
  };

  static SolverStatistics StatisticsOf(const std::monostate&) { return {}; }
  template <class Controlled>
  static SolverStatistics StatisticsOf(const OdeintStepper<Controlled>& st) {
    return st.stats;
  }
  static SolverStatistics StatisticsOf(const CvodeStepper& st) {
    return st.session ? st.session->Statistics() : SolverStatistics{};
  }

  bool AdvanceWith(std::monostate&, State&, double, double) { return false; }

  template <class Controlled>
  bool AdvanceWith(OdeintStepper<Controlled>& st, State& x, double t0, double t1) {
    namespace odeint = boost::numeric::odeint;
    if (!st.controlled) {
      st.controlled.emplace(
          odeint::make_controlled(opt_.atol, opt_.rtol, typename Controlled::stepper_type()));
    }
    auto& stepper = *st.controlled;
    if constexpr (requires { stepper.reset(); }) stepper.reset();  // FSAL: input may have jumped
    double t = t0;
    double dt = st.dt > 0 ? std::min(st.dt, t1 - t0) : t1 - t0;
    long tries = 0;
    while (!internal::SameTime(t, t1)) {
      if (++tries > opt_.max_steps) {
        error_ = internal::StepLimitMessage(opt_.max_steps, t);
        return false;
      }
      const bool clamped = dt >= t1 - t;
      double trial = clamped ? t1 - t : dt;
      const double tb = t;
      if (stepper.try_step(Counted{this}, x, t, trial) == odeint::success) {
        ++st.stats.steps;
        dt = clamped ? std::max(trial, dt) : trial;
        if (clamped) t = t1;
      } else {
        ++st.stats.rejected_steps;
        dt = trial;
        if (!(dt > 1e-14 * std::max(1.0, std::abs(tb)))) {
          error_ = fmt::format("step size underflow at t = {:.9g} s", tb);
          return false;
        }
      }
    }
    st.dt = dt;
    return true;
  }

  bool AdvanceWith(CvodeStepper& st, State& x, double t0, double t1) {
    if (!st.session) {
      CvodeSettings s;
      s.method = st.method;
      s.n = kN;
      s.rtol = opt_.rtol;
      s.atol = opt_.atol;
      s.max_steps_per_call = std::max(500L, opt_.max_steps);
      s.rhs = &internal::CvodeRhs<&SystemAdvancer::Derivatives>;
      s.user_data = this;
      st.session.emplace(s, t0, x, std::span<const double>());
    } else {
      // After a restart CVODE would estimate a cautious first step every interval; the last
      // interval's final step is a good first trial (the error test corrects it if not).
      const double h_last = st.session->LastStep();
      st.session->Restart(t0, x, std::span<const double>());
      if (h_last > 0) st.session->SetInitialStep(std::min(h_last, t1 - t0));
    }
    CvodeSession& session = *st.session;
    if (!session.ok()) {
      error_ = session.error();
      return false;
    }
    double t = t0;
    long calls = 0;
    while (true) {
      if (++calls > opt_.max_steps) {
        error_ = internal::StepLimitMessage(opt_.max_steps, t);
        return false;
      }
      const CvodeSession::StepResult r = session.Step(t1, &t);
      std::copy(session.y().begin(), session.y().end(), x.begin());
      if (r == CvodeSession::StepResult::kFailed) {
        error_ = fmt::format("{} at t = {:.9g} s", session.error(), t);
        return false;
      }
      if (r == CvodeSession::StepResult::kStopTime) return true;
    }
  }

  // The right-hand side CVODE calls (through internal::CvodeRhs), counted.
  void Derivatives(double t, const State& x, State* d) {
    sys_(x, *d, t);
    ++rhs_;
  }

  const System& sys_;
  AdvanceOptions opt_;
  std::string error_;
  std::variant<std::monostate, OdeintStepper<Dopri5>, OdeintStepper<CashKarp>, CvodeStepper>
      stepper_;
  mutable long rhs_ = 0;
};

// One-shot convenience: integrates x over [t0, t1] with a fresh advancer and adds its
// statistics to *stats (if given). For repeated intervals keep a SystemAdvancer instead.
template <OdeintSystem System>
bool AdvanceSystem(const System& system, const AdvanceOptions& options, typename System::State& x,
                   double t0, double t1, SolverStatistics* stats = nullptr,
                   std::string* error = nullptr) {
  SystemAdvancer<System> advancer(system, options);
  const bool ok = advancer.Advance(x, t0, t1);
  if (stats != nullptr) {
    const SolverStatistics s = advancer.statistics();
    stats->steps += s.steps;
    stats->rhs_evals += s.rhs_evals;
    stats->rejected_steps += s.rejected_steps;
    stats->jac_evals += s.jac_evals;
  }
  if (!ok && error != nullptr) *error = advancer.error();
  return ok;
}

}  // namespace obsverify
