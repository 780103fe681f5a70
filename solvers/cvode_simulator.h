// Continuous-time reference with SUNDIALS CVODES (BDF or Adams, Newton iteration, dense
// linear solver; solvers/cvode_session.h), event-aware on hybrid systems (docs/model.md §2).
//
// Metrics: CVODES quadratures q' = (e1^2, t|e1|, u^2) switched on at t_from (the run stops
// there and restarts with q = 0), error-controlled like the state.
//
// Events: between two events the held-mode right-hand side f_m (models/switching_mode.h) is
// integrated, which is smooth, so CVODE's order and error control stay valid. The witness
// functions g_m are CVODE root functions; at CV_ROOT_RETURN the simulator asks the model for
// the mode on the new side (ModeAfterWitness), and restarts (CVodeReInit + CVodeQuadReInit).
//
// Sliding (Zeno): the sign STA reaches its second-order sliding set eo = 0, e2 = xh2 - x2 = 0
// in finite time through infinitely many crossings of eo = 0 whose amplitudes contract
// geometrically. eo = xh1 - x1 is known to the integrator only to about
// atol + rtol max(|x1|, |xh1|) (both terms carry that error); once the next bounce of eo
// (NextExcursion) is below that resolution, further crossings are noise that CVODE cannot
// order (measured: without this rule the crossings stall at |e2| ~ sqrt(2 kis atol) and
// chatter for 1e5 roots). With |sigma_eq| < 1 the observer is then projected onto the set
// (xh = x: a jump of |e2| ~ sqrt(2 kis (1 - |sigma_eq|) resolution) in the velocity estimate,
// where the exact solution would reach the set within ~|e2| / kis seconds) and the Filippov
// sliding dynamics are integrated (xh = x, the injection at its equivalent value). Sliding
// ends where |sigma_eq| reaches 1 (a witness), on the side sign(sigma_eq).
//
// Never grinding silently: a total step limit, and a burst of more than kMaxBurst switchings
// each within kBurstGap of the previous one without reaching the sliding condition, end the
// run with status "failed", the time and the reason.
//
// Statistics: steps and rejected steps (error-test plus convergence failures) from CVODE,
// summed over restarts; rhs_evals counts model evaluations (right-hand side and quadrature
// integrand); jac_evals the analytic Jacobians; roots every located switching; and
// sliding_intervals the entries into sliding.
#pragma once

#include <fmt/format.h>
#include <nvector/nvector_serial.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <type_traits>

#include "solvers/cvode_session.h"
#include "solvers/metric_quadrature.h"
#include "solvers/run_outcome.h"
#include "solvers/simulation_options.h"
#include "solvers/system_concepts.h"

namespace obsverify {

namespace internal {

struct NoMode {};

template <class S>
constexpr int NumWitnesses() {
  if constexpr (HybridSystem<S>) {
    return S::kNumWitnesses;
  } else {
    return 0;
  }
}

template <class S>
struct ModeOf {
  using type = NoMode;
};
template <HybridSystem S>
struct ModeOf<S> {
  using type = typename S::Mode;
};

}  // namespace internal

template <SimulableSystem System>
class CvodeSimulator {
 public:
  static constexpr int kN = System::kSize;
  static constexpr int kRoots = internal::NumWitnesses<System>();
  static constexpr bool kHybrid = HybridSystem<System>;
  static constexpr bool kSliding = SlidingSystem<System>;
  using State = typename System::State;
  using Mode = typename internal::ModeOf<System>::type;

  // Chattering guard: this many consecutive switchings, each within kBurstGap of the
  // previous one, are chattering the reference does not resolve. A genuine Zeno approach
  // contracts geometrically and reaches the sliding rule within tens of roots.
  static constexpr double kBurstGap = 1e-5;
  static constexpr long kMaxBurst = 1000;

  CvodeSimulator(const System& system, const SimulationOptions& opt, CvodeMethod method)
      : sys_(system), opt_(opt), method_(method) {}
  CvodeSimulator(const CvodeSimulator&) = delete;  // CVODE holds a pointer to this
  CvodeSimulator& operator=(const CvodeSimulator&) = delete;

  SimulationResult Run(const Recording* rec) {
    internal::RecordSchedule schedule(rec);
    State x = sys_.initial_state();
    double t = 0;
    std::array<double, kNumMetrics> q{};
    accumulating_ = !(opt_.t_from > 0);
    if constexpr (kHybrid) mode_ = InitialMode(t, x);

    CvodeSettings s;
    s.method = method_;
    s.n = kN;
    s.n_quad = kNumMetrics;
    s.n_roots = kRoots;
    s.rtol = opt_.rtol;
    s.atol = opt_.atol;
    s.max_steps_per_call = std::max(500L, opt_.max_steps);
    s.rhs = &CvodeSimulator::Rhs;
    s.quad_rhs = &CvodeSimulator::Quad;
    if constexpr (kRoots > 0) s.roots = &CvodeSimulator::Roots;
    if constexpr (LinearizableSystem<System>) s.jacobian = &CvodeSimulator::Jac;
    s.user_data = this;
    CvodeSession session(s, t, x, q);
    if (!session.ok()) return internal::EndFailed(t, session.error(), Stats(session));

    auto emit = [&](double te, const State& xs) {
      schedule.Emit(te, Eval(te, xs, nullptr), std::span<const double>(xs.data(), kN));
    };
    if (schedule.active()) emit(0.0, x);
    long calls = 0;
    double last_root = -1;
    long burst = 0;
    while (!internal::SameTime(t, opt_.T)) {
      const double te =
          t < opt_.t_from && !internal::SameTime(t, opt_.t_from) ? opt_.t_from : opt_.T;
      if (++calls > opt_.max_steps) {
        return internal::EndFailed(t, internal::StepLimitMessage(opt_.max_steps, t),
                                   Stats(session));
      }
      double tnew = t;
      const CvodeSession::StepResult step = session.Step(te, &tnew);
      if (step == CvodeSession::StepResult::kFailed) {
        return internal::EndFailed(tnew, fmt::format("{} at t = {:.9g} s", session.error(), tnew),
                                   Stats(session));
      }
      t = tnew;
      std::copy(session.y().begin(), session.y().end(), x.begin());
      if (!internal::Bounded(x, kN, opt_.divergence_bound)) {
        return internal::EndDiverged(t, opt_.divergence_bound, Stats(session));
      }
      if (schedule.every_step()) {
        emit(t, x);
      } else {
        while (schedule.active() && schedule.next() <= t) {
          State xi;
          if (!session.Interpolate(schedule.next(), xi)) {
            return internal::EndFailed(t, session.error(), Stats(session));
          }
          emit(schedule.next(), xi);
        }
      }
      bool restart = false;
      if constexpr (kHybrid) {
        if (step == CvodeSession::StepResult::kRoot) {
          std::array<int, kRoots> dirs{};
          if (!session.RootInfo(dirs)) {
            return internal::EndFailed(t, session.error(), Stats(session));
          }
          burst = (last_root >= 0 && t - last_root < kBurstGap) ? burst + 1 : 0;
          last_root = t;
          if (burst > kMaxBurst) {
            return internal::EndFailed(t, ChatterMessage(t, x), Stats(session));
          }
          mode_ = ModeAfterRoots(t, &x, dirs);
          restart = true;
        } else if (!sys_.ModeHolds(mode_, t, x)) {
          mode_ = InitialMode(t, x);
          ++corrections_;
          restart = true;
        }
      }
      if (step == CvodeSession::StepResult::kStopTime && internal::SameTime(t, opt_.t_from) &&
          !accumulating_) {
        t = opt_.t_from;
        accumulating_ = true;
        q = {};
        if (!session.Restart(t, x, q)) {
          return internal::EndFailed(t, session.error(), Stats(session));
        }
        continue;
      }
      if (restart) {
        if (!session.GetQuadratures(q) || !session.Restart(t, x, q)) {
          return internal::EndFailed(t, session.error(), Stats(session));
        }
      }
    }
    if (!session.GetQuadratures(q)) return internal::EndFailed(t, session.error(), Stats(session));
    std::string message = "ok";
    if (corrections_ > 0) {
      message =
          fmt::format("ok ({} switchings found at a step end rather than by a root)", corrections_);
    }
    return internal::EndOk(opt_.T, MetricsFromQuadratures(q.data()), Stats(session), message);
  }

 private:
  LoopOutputs Eval(double t, const State& x, State* d) const {
    if constexpr (kHybrid) {
      return sys_.EvaluateInMode(mode_, t, x, d);
    } else {
      return sys_.Evaluate(t, x, d);
    }
  }

  static State Load(N_Vector y) {
    State x;
    const double* p = N_VGetArrayPointer(y);
    std::copy(p, p + kN, x.begin());
    return x;
  }

  static int Rhs(double t, N_Vector y, N_Vector ydot, void* data) {
    auto* self = static_cast<CvodeSimulator*>(data);
    State d;
    self->Eval(t, Load(y), &d);
    ++self->rhs_;
    double* out = N_VGetArrayPointer(ydot);
    bool finite = true;
    for (int i = 0; i < kN; ++i) {
      out[i] = d[i];
      finite &= std::isfinite(d[i]);
    }
    return finite ? 0 : 1;  // > 0: recoverable, CVODE retries with a smaller step
  }

  static int Quad(double t, N_Vector y, N_Vector qdot, void* data) {
    auto* self = static_cast<CvodeSimulator*>(data);
    const LoopOutputs out = self->Eval(t, Load(y), nullptr);
    ++self->rhs_;
    const auto w = MetricIntegrand(t, out);
    double* p = N_VGetArrayPointer(qdot);
    for (int i = 0; i < kNumMetrics; ++i) p[i] = self->accumulating_ ? w[i] : 0.0;
    return 0;
  }

  static int Roots(double t, N_Vector y, double* g, void* data) {
    if constexpr (kRoots > 0) {
      auto* self = static_cast<CvodeSimulator*>(data);
      self->sys_.CalcWitnesses(self->mode_, t, Load(y), std::span<double, kRoots>(g, kRoots));
    }
    return 0;
  }

  static int Jac(double t, N_Vector y, N_Vector /*fy*/, SUNMatrix jac, void* data,
                 N_Vector /*tmp1*/, N_Vector /*tmp2*/, N_Vector /*tmp3*/) {
    if constexpr (LinearizableSystem<System>) {
      auto* self = static_cast<CvodeSimulator*>(data);
      Linearization<kN> lin;
      if constexpr (LinearizableHybrid<System>) {
        Linearize(self->sys_, self->mode_, t, Load(y), &lin);
      } else {
        Linearize(self->sys_, t, Load(y), &lin);
      }
      for (int i = 0; i < kN; ++i) {
        for (int j = 0; j < kN; ++j) SM_ELEMENT_D(jac, i, j) = lin.dfdx[i][j];
      }
    }
    return 0;
  }

  // The mode at (t, x) when nothing is held yet: the free loop's, and on the sliding set
  // sliding if admissible, else the side the injection pushes to.
  Mode InitialMode(double t, const State& x) {
    Mode m = sys_.ModeAt(t, x);
    if constexpr (kSliding) {
      if (sys_.HasSwitchingSurface() && m.branch == 0) {
        if (sys_.SlidingAdmissible(t, x)) {
          m.sliding = true;
          ++sliding_intervals_;
        } else {
          m.branch = sys_.EquivalentSigma(t, x) > 0 ? 1 : -1;
        }
      }
    }
    return m;
  }

  Mode ModeAfterRoots(double t, State* x, const std::array<int, kRoots>& dirs) {
    Mode m = mode_;
    bool slide = false;
    for (int i = 0; i < kRoots; ++i) {
      if (dirs[i] == 0) continue;
      ++roots_;
      if constexpr (kSliding) {
        if (i == kWitnessSurface && !m.sliding && sys_.HasSwitchingSurface()) {
          const double resolution = opt_.atol + opt_.rtol * sys_.SurfaceScale(*x);
          slide = sys_.SlidingAdmissible(t, *x) && sys_.NextExcursion(t, *x) <= resolution;
        }
      }
      m = sys_.ModeAfterWitness(m, i, dirs[i]);
    }
    if constexpr (kSliding) {
      if (slide) {
        sys_.ProjectOntoSlidingSet(x);
        m.sliding = true;
        m.branch = 0;
        ++sliding_intervals_;
      }
    }
    return m;
  }

  std::string ChatterMessage(double t, const State& x) const {
    std::string what = fmt::format(
        "unresolved chattering at t = {:.9g} s: more than {} switchings, each within {:g} s of "
        "the previous one",
        t, kMaxBurst, kBurstGap);
    if constexpr (kSliding) {
      what += fmt::format(" (|e2| = {:.3g}, sigma_eq = {:.6g}: no admissible sliding)",
                          std::abs(sys_.SlidingResidual(x)), sys_.EquivalentSigma(t, x));
    }
    return what;
  }

  SolverStatistics Stats(CvodeSession& session) const {
    SolverStatistics s = session.Statistics();
    s.rhs_evals = rhs_;
    s.roots = roots_;
    s.sliding_intervals = sliding_intervals_;
    return s;
  }

  const System& sys_;
  SimulationOptions opt_;
  CvodeMethod method_;
  Mode mode_{};
  bool accumulating_ = false;
  long rhs_ = 0;
  long roots_ = 0;
  long sliding_intervals_ = 0;
  long corrections_ = 0;
};

// Precondition: opt.IsValid().
template <SimulableSystem System>
SimulationResult SimulateCvode(const System& system, const SimulationOptions& opt,
                               CvodeMethod method, const Recording* rec = nullptr) {
  CvodeSimulator<System> sim(system, opt, method);
  return sim.Run(rec);
}

}  // namespace obsverify
