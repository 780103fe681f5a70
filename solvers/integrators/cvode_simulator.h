// Continuous-time reference with SUNDIALS CVODES (BDF or Adams, Newton iteration, dense
// linear solver; solvers/integrators/cvode_session.h), event-aware on hybrid systems (docs/model.md
// §2).
//
// Integrals: the caller's integrand (solvers/integrators/integrand.h; for the loop q' = (e1^2,
// t|e1|, u^2)) as CVODES quadratures, switched on at t_from (the run stops there and restarts with
// q = 0), error-controlled like the state.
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
// Statistics (reset at the start of every run): steps and rejected steps (error-test plus
// convergence failures) from CVODE, summed over restarts; rhs_evals counts model evaluations
// (right-hand side and quadrature integrand, difference quotients included); jac_evals the
// Jacobians (analytic, or CVODE's difference quotients under JacobianSource::kDifferenceQuotient);
// roots every located switching; and sliding_intervals the entries into sliding.
#pragma once

#include <fmt/format.h>
#include <nvector/nvector_serial.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <string>
#include <type_traits>

#include "models/switching_mode.h"
#include "solvers/integrators/cvode_callbacks.h"
#include "solvers/integrators/cvode_session.h"
#include "solvers/integrators/integrand.h"
#include "solvers/integrators/run_outcome.h"
#include "solvers/integrators/system_concepts.h"
#include "solvers/simulation_options.h"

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

template <SimulableSystem System, IntegrandOf<OutputsOf<System>> Integrand>
class CvodeSimulator {
 public:
  static constexpr int kN = System::kSize;
  static constexpr int kQuad = Integrand::kSize;
  static constexpr int kRoots = internal::NumWitnesses<System>();
  static constexpr bool kHybrid = HybridSystem<System>;
  static constexpr bool kSliding = SlidingSystem<System>;
  using State = typename System::State;
  using Outputs = OutputsOf<System>;
  using Mode = typename internal::ModeOf<System>::type;
  using Result = IntegrationResult<kQuad>;

  // Chattering guard: this many consecutive switchings, each within kBurstGap of the
  // previous one, are chattering the reference does not resolve. A genuine Zeno approach
  // contracts geometrically and reaches the sliding rule within tens of roots.
  static constexpr double kBurstGap = 1e-5;
  static constexpr long kMaxBurst = 1000;

  CvodeSimulator(const System& system, const Integrand& integrand, const SimulationOptions& opt,
                 CvodeMethod method)
      : sys_(system), integrand_(integrand), opt_(opt), method_(method) {}
  CvodeSimulator(const CvodeSimulator&) = delete;  // CVODE holds a pointer to this
  CvodeSimulator& operator=(const CvodeSimulator&) = delete;

  // One run over [0, T], as Drake's Simulator::AdvanceTo: initialise, then repeatedly advance
  // to min(next stop, T), record, and handle the switchings and the window start found there.
  // Every run starts from fresh statistics and a fresh CVODES session.
  Result Run(const BasicRecording<Outputs>* rec) {
    internal::RecordSchedule<Outputs> schedule(rec);
    if (std::optional<Result> failed = Initialize()) return *std::move(failed);
    if (schedule.active()) Emit(schedule, 0.0, run_.x);
    while (!internal::SameTime(run_.t, opt_.T)) {
      CvodeSession::StepResult step = CvodeSession::StepResult::kFailed;
      if (std::optional<Result> end = AdvanceTo(NextStop(), &step)) return *std::move(end);
      if (std::optional<Result> failed = Record(schedule)) return *std::move(failed);
      if (std::optional<Result> failed = HandleStop(step)) return *std::move(failed);
    }
    return Finish();
  }

 private:
  // What one run changes; Initialize() resets all of it.
  struct RunState {
    double t = 0;
    State x{};
    std::array<double, kQuad> q{};
    long calls = 0;         // CVODE steps asked for (the step limit)
    double last_root = -1;  // the chattering guard
    long burst = 0;
  };

  std::optional<Result> Initialize() {
    run_ = RunState{};
    run_.x = sys_.initial_state();
    rhs_ = roots_ = sliding_intervals_ = corrections_ = 0;
    accumulating_ = !(opt_.t_from > 0);
    mode_ = Mode{};
    if constexpr (kHybrid) mode_ = InitialMode(run_.t, run_.x);

    CvodeSettings s;
    s.method = method_;
    s.n = kN;
    s.n_quad = kQuad;
    s.n_roots = kRoots;
    s.rtol = opt_.rtol;
    s.atol = opt_.atol;
    s.max_steps_per_call = std::max(500L, opt_.max_steps);
    s.rhs = &internal::CvodeRhs<&CvodeSimulator::Derivatives>;
    s.quad_rhs = &CvodeSimulator::Quad;
    if constexpr (kRoots > 0) s.roots = &CvodeSimulator::Roots;
    if constexpr (LinearizableSystem<System>) {
      if (opt_.jacobian == JacobianSource::kAnalytic) s.jacobian = &CvodeSimulator::Jac;
    }
    s.user_data = this;
    session_.emplace(s, run_.t, run_.x, run_.q);
    if (!session_->ok()) return Fail(run_.t, session_->error());
    return std::nullopt;
  }

  // The window start while before it (the quadratures switch on there), else the end.
  double NextStop() const {
    return run_.t < opt_.t_from && !internal::SameTime(run_.t, opt_.t_from) ? opt_.t_from : opt_.T;
  }

  // One CVODE step towards te (never past it): the step limit, a CVODE failure and divergence
  // end the run.
  std::optional<Result> AdvanceTo(double te, CvodeSession::StepResult* step) {
    if (++run_.calls > opt_.max_steps) {
      return Fail(run_.t, internal::StepLimitMessage(opt_.max_steps, run_.t));
    }
    double tnew = run_.t;
    *step = session_->Step(te, &tnew);
    if (*step == CvodeSession::StepResult::kFailed) {
      return Fail(tnew, fmt::format("{} at t = {:.9g} s", session_->error(), tnew));
    }
    run_.t = tnew;
    std::copy(session_->y().begin(), session_->y().end(), run_.x.begin());
    if (!internal::Bounded(run_.x, kN, opt_.divergence_bound)) {
      return internal::EndDiverged<kQuad>(run_.t, opt_.divergence_bound, Stats());
    }
    return std::nullopt;
  }

  // Every accepted step, or the samples of the schedule passed by the last step
  // (interpolated within it).
  std::optional<Result> Record(internal::RecordSchedule<Outputs>& schedule) {
    if (schedule.every_step()) {
      Emit(schedule, run_.t, run_.x);
      return std::nullopt;
    }
    while (schedule.active() && schedule.next() <= run_.t) {
      State xi;
      if (!session_->Interpolate(schedule.next(), xi)) return Fail(run_.t, session_->error());
      Emit(schedule, schedule.next(), xi);
    }
    return std::nullopt;
  }

  void Emit(internal::RecordSchedule<Outputs>& schedule, double t, const State& x) {
    schedule.Emit(t, Eval(t, x, nullptr), std::span<const double>(x.data(), kN));
  }

  // At the end of a step: a located switching or a mode found not to hold (the new mode), the
  // window start (the quadratures restart at 0), and the CVODES restart either needs.
  std::optional<Result> HandleStop(CvodeSession::StepResult step) {
    bool restart = false;
    if constexpr (kHybrid) {
      if (step == CvodeSession::StepResult::kRoot) {
        if (std::optional<Result> failed = HandleRoots()) return failed;
        restart = true;
      } else if (!sys_.ModeHolds(mode_, run_.t, run_.x)) {
        mode_ = InitialMode(run_.t, run_.x);
        ++corrections_;
        restart = true;
      }
    }
    if (step == CvodeSession::StepResult::kStopTime && internal::SameTime(run_.t, opt_.t_from) &&
        !accumulating_) {
      run_.t = opt_.t_from;
      accumulating_ = true;
      run_.q = {};
      if (!session_->Restart(run_.t, run_.x, run_.q)) return Fail(run_.t, session_->error());
      return std::nullopt;
    }
    if (restart) {
      if (!session_->GetQuadratures(run_.q) || !session_->Restart(run_.t, run_.x, run_.q)) {
        return Fail(run_.t, session_->error());
      }
    }
    return std::nullopt;
  }

  // A CV_ROOT_RETURN: which witnesses fired, the chattering guard, the mode on the new side.
  std::optional<Result> HandleRoots() {
    if constexpr (kRoots > 0) {
      std::array<int, kRoots> dirs{};
      if (!session_->RootInfo(dirs)) return Fail(run_.t, session_->error());
      run_.burst =
          (run_.last_root >= 0 && run_.t - run_.last_root < kBurstGap) ? run_.burst + 1 : 0;
      run_.last_root = run_.t;
      if (run_.burst > kMaxBurst) return Fail(run_.t, ChatterMessage(run_.t, run_.x));
      mode_ = ModeAfterRoots(run_.t, &run_.x, dirs);
    }
    return std::nullopt;
  }

  Result Finish() {
    if (!session_->GetQuadratures(run_.q)) return Fail(run_.t, session_->error());
    std::string message = "ok";
    if (corrections_ > 0) {
      message =
          fmt::format("ok ({} switchings found at a step end rather than by a root)", corrections_);
    }
    return internal::EndOk<kQuad>(opt_.T, run_.q, Stats(), message);
  }

  Result Fail(double t, std::string message) const {
    return internal::EndFailed<kQuad>(t, std::move(message), Stats());
  }

  Outputs Eval(double t, const State& x, State* d) const {
    if constexpr (kHybrid) {
      return sys_.EvaluateInMode(mode_, t, x, d);
    } else {
      return sys_.Evaluate(t, x, d);
    }
  }

  static State Load(N_Vector y) { return internal::LoadCvodeState<State>(y); }

  // The right-hand side CVODE calls (through internal::CvodeRhs), counted.
  void Derivatives(double t, const State& x, State* d) {
    Eval(t, x, d);
    ++rhs_;
  }

  static int Quad(double t, N_Vector y, N_Vector qdot, void* data) {
    auto* self = static_cast<CvodeSimulator*>(data);
    const Outputs out = self->Eval(t, Load(y), nullptr);
    ++self->rhs_;
    const auto w = self->integrand_(t, out);
    double* p = N_VGetArrayPointer(qdot);
    for (int i = 0; i < kQuad; ++i) p[i] = self->accumulating_ ? w[i] : 0.0;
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

  SolverStatistics Stats() const {
    SolverStatistics s = session_ ? session_->Statistics() : SolverStatistics{};
    s.rhs_evals = rhs_;
    s.roots = roots_;
    s.sliding_intervals = sliding_intervals_;
    return s;
  }

  const System& sys_;
  Integrand integrand_;
  SimulationOptions opt_;
  CvodeMethod method_;
  std::optional<CvodeSession> session_;
  RunState run_;
  Mode mode_{};
  bool accumulating_ = false;
  long rhs_ = 0;
  long roots_ = 0;
  long sliding_intervals_ = 0;
  long corrections_ = 0;
};

// Precondition: opt.IsValid().
template <SimulableSystem System, IntegrandOf<OutputsOf<System>> Integrand>
IntegrationResult<Integrand::kSize> SimulateCvode(
    const System& system, const SimulationOptions& opt, CvodeMethod method,
    const Integrand& integrand, const BasicRecording<OutputsOf<System>>* rec = nullptr) {
  CvodeSimulator<System, Integrand> sim(system, integrand, opt, method);
  return sim.Run(rec);
}

}  // namespace obsverify
