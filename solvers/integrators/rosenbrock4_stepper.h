// Boost.Odeint's rosenbrock4 (with its rosenbrock4_controller) behind a plain interface, with
// one coefficient of Boost 1.74 corrected (d4, the sign of a time-derivative weight; see the
// .cc: with Boost's value the method is first order on non-autonomous systems).
//
// Why a separate, C++17-compiled translation unit: odeint's rosenbrock4 is hard-wired to
// boost::numeric::ublas vectors and matrices, and the ublas of Boost 1.74 (Debian's) calls
// std::allocator<T>::construct/destroy, which C++20 removed — it does not compile as C++20.
// This header is valid C++17 and C++20; only rosenbrock4_stepper.cc sees ublas. The
// callbacks cost one indirect call per right-hand side / Jacobian evaluation, negligible
// next to the LU factorisation of every step. The ublas storage is allocated once, at the
// first step, and reused (no allocation per step).
#pragma once

#include <memory>

namespace obsverify {

class Rosenbrock4Stepper {
 public:
  // dxdt = f(t, x); jac (row-major n x n) = df/dx and dfdt = df/dt at (t, x).
  using RhsFn = void (*)(const double* x, double* dxdt, double t, void* data);
  using JacFn = void (*)(const double* x, double* jac, double t, double* dfdt, void* data);

  Rosenbrock4Stepper(int n, double atol, double rtol, RhsFn rhs, JacFn jac, void* data);
  Rosenbrock4Stepper(Rosenbrock4Stepper&&) noexcept;
  Rosenbrock4Stepper& operator=(Rosenbrock4Stepper&&) noexcept;
  ~Rosenbrock4Stepper();

  void set_state(const double* x);
  const double* state() const;
  // rosenbrock4_controller::try_step: on success advances t and the state and returns true;
  // either way dt becomes the controller's next proposal.
  bool TryStep(double& t, double& dt);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace obsverify
