#include "solvers/integrators/cvode_session.h"

#include <cvodes/cvodes.h>
#include <cvodes/cvodes_ls.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <algorithm>
#include <cstdlib>
#include <string>
#include <type_traits>
#include <utility>

namespace obsverify {

static_assert(std::is_same_v<realtype, double>, "obsverify needs SUNDIALS with double realtype");
static_assert(std::is_same_v<CvodeRhsFn, CVRhsFn>);
static_assert(std::is_same_v<CvodeRhsFn, CVQuadRhsFn>);
static_assert(std::is_same_v<CvodeRootFn, CVRootFn>);
static_assert(std::is_same_v<CvodeJacFn, CVLsJacFn>);

struct CvodeSession::Impl {
  SUNContext ctx = nullptr;
  N_Vector y = nullptr;
  N_Vector q = nullptr;
  N_Vector scratch = nullptr;  // for Interpolate
  SUNMatrix A = nullptr;
  SUNLinearSolver ls = nullptr;
  void* mem = nullptr;
  int n = 0, n_quad = 0, n_roots = 0;
  bool ok = true;
  std::string error;
  std::string handler_message;  // last message of CVODE's error handler
  SolverStatistics folded;      // counters of the runs before the last restart

  ~Impl() {
    // Reverse order of creation; every pointer may be null after a failed construction.
    if (mem != nullptr) CVodeFree(&mem);
    if (ls != nullptr) SUNLinSolFree(ls);
    if (A != nullptr) SUNMatDestroy(A);
    if (scratch != nullptr) N_VDestroy(scratch);
    if (q != nullptr) N_VDestroy(q);
    if (y != nullptr) N_VDestroy(y);
    if (ctx != nullptr) SUNContext_Free(&ctx);
  }
};

namespace {

// CVODE's error handler: keep the message for the status line instead of printing it.
void StoreMessage(int /*code*/, const char* module, const char* function, char* msg, void* data) {
  auto* message = static_cast<std::string*>(data);
  *message = std::string(module != nullptr ? module : "CVODES") + "/" +
             (function != nullptr ? function : "?") + ": " + (msg != nullptr ? msg : "");
}

// The flag name functions return malloc'ed strings.
std::string FlagName(int flag, bool linear_solver) {
  char* name = linear_solver ? CVodeGetLinReturnFlagName(flag) : CVodeGetReturnFlagName(flag);
  std::string s = name != nullptr ? name : "unknown flag " + std::to_string(flag);
  std::free(name);
  return s;
}

}  // namespace

bool CvodeSession::Check(int flag, const char* call, bool linear_solver) {
  if (flag >= 0) return true;
  impl_->ok = false;
  impl_->error = std::string(call) + " failed: " + FlagName(flag, linear_solver);
  if (!impl_->handler_message.empty()) impl_->error += " (" + impl_->handler_message + ")";
  return false;
}

CvodeSession::CvodeSession(const CvodeSettings& s, double t0, std::span<const double> y0,
                           std::span<const double> q0)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.n = s.n;
  m.n_quad = s.n_quad;
  m.n_roots = s.n_roots;
  auto fail = [&](std::string what) {
    m.ok = false;
    m.error = std::move(what);
  };
  if (s.n <= 0 || static_cast<int>(y0.size()) != s.n || static_cast<int>(q0.size()) != s.n_quad ||
      s.rhs == nullptr || (s.n_quad > 0 && s.quad_rhs == nullptr) ||
      (s.n_roots > 0 && s.roots == nullptr)) {
    fail("CVODES session: inconsistent settings");
    return;
  }
  if (SUNContext_Create(nullptr, &m.ctx) != 0 || m.ctx == nullptr) {
    fail("SUNContext_Create failed");
    return;
  }
  m.y = N_VNew_Serial(s.n, m.ctx);
  m.scratch = N_VNew_Serial(s.n, m.ctx);
  if (m.y == nullptr || m.scratch == nullptr) {
    fail("N_VNew_Serial failed");
    return;
  }
  std::copy(y0.begin(), y0.end(), N_VGetArrayPointer(m.y));
  m.mem = CVodeCreate(s.method == CvodeMethod::kBdf ? CV_BDF : CV_ADAMS, m.ctx);
  if (m.mem == nullptr) {
    fail("CVodeCreate failed");
    return;
  }
  if (!Check(CVodeSetErrHandlerFn(m.mem, StoreMessage, &m.handler_message),
             "CVodeSetErrHandlerFn") ||
      !Check(CVodeInit(m.mem, s.rhs, t0, m.y), "CVodeInit") ||
      !Check(CVodeSetUserData(m.mem, s.user_data), "CVodeSetUserData") ||
      !Check(CVodeSStolerances(m.mem, s.rtol, s.atol), "CVodeSStolerances") ||
      !Check(CVodeSetMaxNumSteps(m.mem, s.max_steps_per_call), "CVodeSetMaxNumSteps")) {
    return;
  }
  if (s.max_step > 0 && !Check(CVodeSetMaxStep(m.mem, s.max_step), "CVodeSetMaxStep")) return;
  // Newton iteration with a dense direct solver for both methods: the loop is stiff (the
  // friction tanh(vt x2) gives th2 vt / J ~ 5.5e3 1/s, kv = 1100 a pole at -1098), and
  // fixed-point iteration would limit Adams to steps below the stiffness time scale.
  m.A = SUNDenseMatrix(s.n, s.n, m.ctx);
  if (m.A == nullptr) {
    fail("SUNDenseMatrix failed");
    return;
  }
  m.ls = SUNLinSol_Dense(m.y, m.A, m.ctx);
  if (m.ls == nullptr) {
    fail("SUNLinSol_Dense failed");
    return;
  }
  if (!Check(CVodeSetLinearSolver(m.mem, m.ls, m.A), "CVodeSetLinearSolver", true)) return;
  if (s.jacobian != nullptr && !Check(CVodeSetJacFn(m.mem, s.jacobian), "CVodeSetJacFn", true)) {
    return;
  }
  if (s.n_quad > 0) {
    m.q = N_VNew_Serial(s.n_quad, m.ctx);
    if (m.q == nullptr) {
      fail("N_VNew_Serial failed");
      return;
    }
    std::copy(q0.begin(), q0.end(), N_VGetArrayPointer(m.q));
    if (!Check(CVodeQuadInit(m.mem, s.quad_rhs, m.q), "CVodeQuadInit") ||
        !Check(CVodeQuadSStolerances(m.mem, s.rtol, s.atol), "CVodeQuadSStolerances") ||
        !Check(CVodeSetQuadErrCon(m.mem, SUNTRUE), "CVodeSetQuadErrCon")) {
      return;
    }
  }
  if (s.n_roots > 0) {
    if (!Check(CVodeRootInit(m.mem, s.n_roots, s.roots), "CVodeRootInit") ||
        !Check(CVodeSetNoInactiveRootWarn(m.mem), "CVodeSetNoInactiveRootWarn")) {
      return;
    }
  }
}

CvodeSession::CvodeSession(CvodeSession&&) noexcept = default;
CvodeSession& CvodeSession::operator=(CvodeSession&&) noexcept = default;
CvodeSession::~CvodeSession() = default;

bool CvodeSession::ok() const { return impl_ != nullptr && impl_->ok; }
const std::string& CvodeSession::error() const { return impl_->error; }

CvodeSession::StepResult CvodeSession::Step(double tstop, double* t) {
  Impl& m = *impl_;
  if (!m.ok) return StepResult::kFailed;
  if (!Check(CVodeSetStopTime(m.mem, tstop), "CVodeSetStopTime")) return StepResult::kFailed;
  const int flag = CVode(m.mem, tstop, m.y, t, CV_ONE_STEP);
  if (flag == CV_ROOT_RETURN) return StepResult::kRoot;
  if (flag == CV_TSTOP_RETURN) return StepResult::kStopTime;
  if (flag == CV_SUCCESS) return StepResult::kStep;
  double tcur = *t;
  CVodeGetCurrentTime(m.mem, &tcur);
  *t = tcur;
  Check(flag < 0 ? flag : CV_ILL_INPUT, "CVode");
  return StepResult::kFailed;
}

std::span<const double> CvodeSession::y() const {
  return {N_VGetArrayPointer(impl_->y), static_cast<std::size_t>(impl_->n)};
}

bool CvodeSession::GetQuadratures(std::span<double> q) {
  Impl& m = *impl_;
  if (m.n_quad == 0) return true;
  double tq = 0;
  if (!Check(CVodeGetQuad(m.mem, &tq, m.q), "CVodeGetQuad")) return false;
  const double* d = N_VGetArrayPointer(m.q);
  std::copy(d, d + std::min<std::size_t>(q.size(), m.n_quad), q.begin());
  return true;
}

bool CvodeSession::Interpolate(double t, std::span<double> y) {
  Impl& m = *impl_;
  if (!Check(CVodeGetDky(m.mem, t, 0, m.scratch), "CVodeGetDky")) return false;
  const double* d = N_VGetArrayPointer(m.scratch);
  std::copy(d, d + std::min<std::size_t>(y.size(), m.n), y.begin());
  return true;
}

bool CvodeSession::RootInfo(std::span<int> directions) {
  Impl& m = *impl_;
  if (static_cast<int>(directions.size()) < m.n_roots) return false;
  return Check(CVodeGetRootInfo(m.mem, directions.data()), "CVodeGetRootInfo");
}

bool CvodeSession::Fold() {
  Impl& m = *impl_;
  long nst = 0, netf = 0, ncfn = 0, nje = 0;
  if (!Check(CVodeGetNumSteps(m.mem, &nst), "CVodeGetNumSteps") ||
      !Check(CVodeGetNumErrTestFails(m.mem, &netf), "CVodeGetNumErrTestFails") ||
      !Check(CVodeGetNumNonlinSolvConvFails(m.mem, &ncfn), "CVodeGetNumNonlinSolvConvFails") ||
      !Check(CVodeGetNumJacEvals(m.mem, &nje), "CVodeGetNumJacEvals", true)) {
    return false;
  }
  m.folded.steps += nst;
  m.folded.rejected_steps += netf + ncfn;
  m.folded.jac_evals += nje;
  return true;
}

bool CvodeSession::Restart(double t, std::span<const double> y, std::span<const double> q) {
  Impl& m = *impl_;
  if (!m.ok || !Fold()) return false;
  std::copy(y.begin(), y.end(), N_VGetArrayPointer(m.y));
  if (!Check(CVodeReInit(m.mem, t, m.y), "CVodeReInit")) return false;
  if (m.n_quad > 0) {
    std::copy(q.begin(), q.end(), N_VGetArrayPointer(m.q));
    if (!Check(CVodeQuadReInit(m.mem, m.q), "CVodeQuadReInit")) return false;
  }
  return true;
}

bool CvodeSession::SetInitialStep(double h) {
  return Check(CVodeSetInitStep(impl_->mem, h), "CVodeSetInitStep");
}

double CvodeSession::LastStep() const {
  double h = 0;
  if (impl_->mem == nullptr || CVodeGetLastStep(impl_->mem, &h) < 0) return 0;
  return h;
}

SolverStatistics CvodeSession::Statistics() const {
  SolverStatistics s = impl_->folded;
  long nst = 0, netf = 0, ncfn = 0, nje = 0;
  if (impl_->mem != nullptr && CVodeGetNumSteps(impl_->mem, &nst) >= 0 &&
      CVodeGetNumErrTestFails(impl_->mem, &netf) >= 0 &&
      CVodeGetNumNonlinSolvConvFails(impl_->mem, &ncfn) >= 0 &&
      CVodeGetNumJacEvals(impl_->mem, &nje) >= 0) {
    s.steps += nst;
    s.rejected_steps += netf + ncfn;
    s.jac_evals += nje;
  }
  return s;
}

}  // namespace obsverify
