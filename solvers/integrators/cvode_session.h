// A move-only RAII owner of one SUNDIALS CVODES integration: the SUNContext, the state and
// quadrature N_Vectors, the dense SUNMatrix and SUNLinearSolver, and the CVODE memory. It is
// not a template: the typed callbacks live in the simulator (solvers/integrators/cvode_simulator.h)
// and reach their system through user_data.
//
// Every SUNDIALS return code is checked. A failure leaves the session !ok() and error() holds
// one line naming the call, the SUNDIALS flag (CVodeGetReturnFlagName /
// CVodeGetLinReturnFlagName) and the message CVODE's error handler produced; nothing is
// printed to stderr.
//
// Why CVODES and CVodeQuadInit: the metrics ISE, ITAE, ISC are integrated as CVODES quadrature
// variables. They are advanced by the same multistep formula and, with CVodeSetQuadErrCon, held
// to the same tolerances as the state, but they stay out of the Newton iteration: the nonlinear
// system keeps the size of the loop and the Jacobian needs no quadrature rows. (CVODES is
// CVODE plus quadratures and sensitivities; its integrator is CVODE's.)
#pragma once

#include <memory>
#include <span>
#include <string>

#include "solvers/simulation_result.h"

// SUNDIALS types, forward-declared so that users of the session need no SUNDIALS headers.
struct _generic_N_Vector;
struct _generic_SUNMatrix;

namespace obsverify {

enum class CvodeMethod { kBdf, kAdams };

// Callback signatures: CVRhsFn, CVQuadRhsFn, CVRootFn and CVLsJacFn of SUNDIALS 6 (realtype is
// double in the Debian build; checked by a static_assert in the .cc).
using CvodeRhsFn = int (*)(double t, _generic_N_Vector* y, _generic_N_Vector* ydot, void* data);
using CvodeRootFn = int (*)(double t, _generic_N_Vector* y, double* g, void* data);
using CvodeJacFn = int (*)(double t, _generic_N_Vector* y, _generic_N_Vector* fy,
                           _generic_SUNMatrix* jac, void* data, _generic_N_Vector* tmp1,
                           _generic_N_Vector* tmp2, _generic_N_Vector* tmp3);

struct CvodeSettings {
  CvodeMethod method = CvodeMethod::kBdf;
  int n = 0;       // states
  int n_quad = 0;  // quadrature variables (0: none)
  int n_roots = 0;
  double rtol = 1e-8;
  double atol = 1e-10;
  double max_step = 0;  // 0: unlimited
  long max_steps_per_call = 1'000'000;
  CvodeRhsFn rhs = nullptr;
  CvodeRhsFn quad_rhs = nullptr;  // same signature as CVQuadRhsFn
  CvodeRootFn roots = nullptr;
  CvodeJacFn jacobian = nullptr;  // nullptr: CVODE's difference-quotient dense Jacobian
  void* user_data = nullptr;      // must outlive the session
};

class CvodeSession {
 public:
  // Creates and initialises everything at (t0, y0) with quadratures q0 (size n_quad).
  CvodeSession(const CvodeSettings& settings, double t0, std::span<const double> y0,
               std::span<const double> q0);
  CvodeSession(CvodeSession&&) noexcept;
  CvodeSession& operator=(CvodeSession&&) noexcept;
  CvodeSession(const CvodeSession&) = delete;
  CvodeSession& operator=(const CvodeSession&) = delete;
  ~CvodeSession();

  bool ok() const;
  const std::string& error() const;

  // Outcome of Step().
  enum class StepResult { kStep, kStopTime, kRoot, kFailed };

  // One internal step (CV_ONE_STEP) that never passes tstop. On kFailed error() says why and
  // t is the time CVODE reached.
  StepResult Step(double tstop, double* t);
  // The current solution after Step() (valid until the next call).
  std::span<const double> y() const;
  // Quadratures at the last returned time.
  bool GetQuadratures(std::span<double> q);
  // Interpolated state at t within the last step (CVodeGetDky, k = 0).
  bool Interpolate(double t, std::span<double> y);
  // Which roots were found at a kRoot return: +1 rising, -1 falling, 0 none.
  bool RootInfo(std::span<int> directions);
  // Restart at (t, y) with quadratures q: the history is dropped (the right-hand side may have
  // changed, e.g. a new mode), counters are folded into the statistics first.
  bool Restart(double t, std::span<const double> y, std::span<const double> q);
  // The first step CVODE tries after the next (re)start (0: its own estimate), and the size
  // of the last step it took.
  bool SetInitialStep(double h);
  double LastStep() const;
  // Statistics so far, summed over restarts: steps, rejected steps (error-test and
  // convergence failures), Jacobian evaluations by CVODE. Callers add their own counts.
  SolverStatistics Statistics() const;

 private:
  struct Impl;
  bool Check(int flag, const char* call, bool linear_solver = false);
  bool Fold();
  std::unique_ptr<Impl> impl_;
};

}  // namespace obsverify
