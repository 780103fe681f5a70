// Boost.Odeint adaptive steppers on the one right-hand side: dopri5 and cash-karp54 (explicit
// embedded Runge–Kutta pairs) and rosenbrock4 (linearly implicit, with the model's analytic
// Jacobian and df/dt). The caller's integrand is integrated as quadrature states
// (solvers/integrators/metric_quadrature.h).
//
// The loop is ours, not integrate_adaptive(): it counts accepted and rejected steps, stops
// exactly at t_from (where the quadratures switch on) and at T, checks divergence after every
// step, and ends with status "failed" and the time when the step limit is reached or the
// step size underflows, instead of grinding or throwing.
//
// dopri5 and cash-karp54 work on std::array (no allocation at all); rosenbrock4 is hard-wired
// to ublas vectors and matrices (solvers/integrators/rosenbrock4_stepper.h), allocated once per
// run.
#pragma once

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <utility>

#include "solvers/integrators/metric_quadrature.h"
#include "solvers/integrators/odeint_steppers.h"
#include "solvers/integrators/rosenbrock4_stepper.h"
#include "solvers/integrators/run_outcome.h"
#include "solvers/integrators/system_concepts.h"
#include "solvers/simulation_options.h"

namespace obsverify {

enum class OdeintAdaptiveMethod { kDopri5, kCashKarp54, kRosenbrock4 };

namespace internal {

namespace odeint = boost::numeric::odeint;

// Explicit pairs on std::array.
template <class Aug, class ErrorStepper>
class ExplicitAdaptiveStepper {
 public:
  using State = typename Aug::State;
  ExplicitAdaptiveStepper(const Aug& aug, const SimulationOptions& opt)
      : aug_(aug), controlled_(odeint::make_controlled<ErrorStepper>(opt.atol, opt.rtol)) {}
  void Reset(const State& x) {
    x_ = x;
    if constexpr (requires { controlled_.reset(); }) controlled_.reset();  // FSAL derivative
  }
  bool TryStep(double& t, double& dt) {
    return controlled_.try_step(aug_, x_, t, dt) == odeint::success;
  }
  const State& state() const { return x_; }

 private:
  const Aug& aug_;
  decltype(odeint::make_controlled<ErrorStepper>(1.0, 1.0)) controlled_;
  State x_{};
};

// rosenbrock4 (solvers/integrators/rosenbrock4_stepper.h) with the analytic Jacobian of the
// augmented system.
template <class Aug>
class RosenbrockAdaptiveStepper {
 public:
  using State = typename Aug::State;

  RosenbrockAdaptiveStepper(const Aug& aug, const SimulationOptions& opt, long* jac_counter)
      : aug_(aug),
        jac_counter_(jac_counter),
        stepper_(Aug::kSize, opt.atol, opt.rtol, &Rhs, &Jac, this) {}
  RosenbrockAdaptiveStepper(const RosenbrockAdaptiveStepper&) = delete;  // stepper points here

  void Reset(const State& x) { stepper_.set_state(x.data()); }
  bool TryStep(double& t, double& dt) { return stepper_.TryStep(t, dt); }
  State state() const {
    State s;
    std::copy(stepper_.state(), stepper_.state() + Aug::kSize, s.begin());
    return s;
  }

 private:
  struct RowMajor {
    double* p;
    double& operator()(int i, int j) const { return p[i * Aug::kSize + j]; }
  };
  struct Plain {
    double* p;
    double& operator[](int i) const { return p[i]; }
  };
  static State Load(const double* x) {
    State xs;
    std::copy(x, x + Aug::kSize, xs.begin());
    return xs;
  }
  static void Rhs(const double* x, double* dxdt, double t, void* data) {
    const auto* self = static_cast<const RosenbrockAdaptiveStepper*>(data);
    State ds;
    self->aug_.Evaluate(t, Load(x), &ds);
    std::copy(ds.begin(), ds.end(), dxdt);
  }
  static void Jac(const double* x, double* jac, double t, double* dfdt, void* data) {
    auto* self = static_cast<RosenbrockAdaptiveStepper*>(data);
    RowMajor j{jac};
    Plain d{dfdt};
    self->aug_.Jacobian(t, Load(x), &j, &d);
    ++*self->jac_counter_;
  }

  const Aug& aug_;
  long* jac_counter_;
  Rosenbrock4Stepper stepper_;
};

// Drives a stepper over [0, t_from] (quadratures off) and [t_from, T] (on).
template <class Aug, class Stepper>
IntegrationResult<Aug::kQuad> RunAdaptive(Aug& aug, Stepper& stepper, const SimulationOptions& opt,
                                          const BasicRecording<typename Aug::Outputs>* rec,
                                          SolverStatistics* stats) {
  using State = typename Aug::State;
  constexpr int kQ = Aug::kQuad;
  RecordSchedule<typename Aug::Outputs> schedule(rec);
  State x = aug.Augment(aug.dynamics().initial_state());
  double t = 0;
  // A first trial step; the controllers correct it within a few attempts.
  double dt = std::min(1e-6, opt.T);
  auto emit = [&](double te, const State& xs) {
    schedule.Emit(te, aug.Evaluate(te, xs, nullptr),
                  std::span<const double>(xs.data(), Aug::kBase));
  };
  if (schedule.active()) emit(0.0, x);
  const double ends[2] = {opt.t_from, opt.T};
  for (double te : ends) {
    if (!(te > t)) continue;
    aug.set_accumulating(te > opt.t_from);
    stepper.Reset(x);
    long consecutive_rejects = 0;
    while (!SameTime(t, te)) {
      if (stats->steps + stats->rejected_steps >= opt.max_steps) {
        return EndFailed<kQ>(
            t, StepLimitMessage(opt.max_steps, t, stats->steps, stats->rejected_steps), *stats);
      }
      const double target = std::min(te, schedule.next());
      const bool clamped = dt >= target - t;
      double trial = clamped ? target - t : dt;
      const double t0 = t;
      if (stepper.TryStep(t, trial)) {
        ++stats->steps;
        consecutive_rejects = 0;
        // After a step cut short to land on a stop, keep the unconstrained size unless the
        // controller asks for less.
        dt = clamped ? std::max(trial, dt) : trial;
        if (clamped) t = target;
        x = stepper.state();
        if (!Bounded(x, Aug::kBase, opt.divergence_bound)) {
          return EndDiverged<kQ>(t, opt.divergence_bound, *stats);
        }
        if (schedule.every_step() || (schedule.active() && SameTime(t, schedule.next()))) {
          emit(t, x);
        }
      } else {
        ++stats->rejected_steps;
        ++consecutive_rejects;
        dt = trial;
        if (!(dt > 1e-14 * std::max(1.0, std::abs(t0))) || consecutive_rejects > 500) {
          return EndFailed<kQ>(
              t0,
              fmt::format("step size underflow at t = {:.9g} s (h = {:.3g} s after "
                          "{} rejected steps in a row)",
                          t0, dt, consecutive_rejects),
              *stats);
        }
      }
    }
    t = te;
  }
  x = stepper.state();
  return EndOk<kQ>(t, Aug::Quadratures(x), *stats);
}

}  // namespace internal

// Precondition: opt.IsValid(). rosenbrock4 needs a LinearizableSystem and a differentiable
// integrand.
template <OdeintAdaptiveMethod kMethod, SimulableSystem System,
          IntegrandOf<OutputsOf<System>> Integrand>
IntegrationResult<Integrand::kSize> SimulateOdeintAdaptive(
    const System& system, const SimulationOptions& opt, const Integrand& integrand,
    const BasicRecording<OutputsOf<System>>* rec = nullptr) {
  namespace odeint = boost::numeric::odeint;
  SolverStatistics stats;
  long rhs = 0;
  using Aug = QuadratureAugmented<System, Integrand>;
  Aug aug(system, integrand, &rhs);
  IntegrationResult<Integrand::kSize> r;
  if constexpr (kMethod == OdeintAdaptiveMethod::kRosenbrock4) {
    static_assert(LinearizableSystem<System>, "rosenbrock4 needs the system's Jacobian");
    long jac = 0;
    internal::RosenbrockAdaptiveStepper<Aug> stepper(aug, opt, &jac);
    r = internal::RunAdaptive(aug, stepper, opt, rec, &stats);
    r.stats.jac_evals = jac;
  } else if constexpr (kMethod == OdeintAdaptiveMethod::kDopri5) {
    internal::ExplicitAdaptiveStepper<Aug, odeint::runge_kutta_dopri5<typename Aug::State>> stepper(
        aug, opt);
    r = internal::RunAdaptive(aug, stepper, opt, rec, &stats);
  } else {
    internal::ExplicitAdaptiveStepper<Aug, odeint::runge_kutta_cash_karp54<typename Aug::State>>
        stepper(aug, opt);
    r = internal::RunAdaptive(aug, stepper, opt, rec, &stats);
  }
  r.stats.rhs_evals = rhs;
  return r;
}

}  // namespace obsverify
