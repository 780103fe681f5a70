// Compiled as C++17 (see the header): the only translation unit that includes ublas.
#include "solvers/integrators/rosenbrock4_stepper.h"

#include <boost/numeric/odeint/stepper/rosenbrock4.hpp>
#include <boost/numeric/odeint/stepper/rosenbrock4_controller.hpp>
#include <utility>

namespace obsverify {

namespace odeint = boost::numeric::odeint;
using Vector = boost::numeric::ublas::vector<double>;
using Matrix = boost::numeric::ublas::matrix<double>;

// odeint's rosenbrock4 is Hairer & Wanner's RODAS4 (the coefficient set of rodas.f, METH = 1).
// Boost 1.74's default_rosenbrock_coefficients have the time-derivative coefficient
//   d4 = gamma_4 = +0.3620000000000023e-01,
// but RODAS has D4 = -0.3620000000000023D-01 (Hairer's rodas.f; the same value in KPP's
// Rodas4, OpenFOAM's rodas34 and Numerical Recipes 3's StepperRoss). d4 multiplies h df/dt
// in stage 4, so the sign error is invisible on autonomous systems and ruins non-autonomous
// ones: measured on x' = cos t over [0, 3], the error at tol 1e-6/1e-8/1e-10 is
// 1e-3/1e-4/1e-5 (first order) with odeint's sign and 5e-10/2e-12/5e-15 with D4 < 0. The
// closed loop is non-autonomous (the reference xd(t)), so we use the corrected set; the
// solver suite's forced-decay model (tests/solver_suite_test.cc) fails with odeint's.
struct CorrectedRodasCoefficients : odeint::default_rosenbrock_coefficients<double> {
  const double d4 = -0.3620000000000023e-01;  // shadows the base's +0.0362
};

struct Rosenbrock4Stepper::Impl {
  int n;
  odeint::rosenbrock4_controller<odeint::rosenbrock4<double, CorrectedRodasCoefficients>>
      controller;
  Vector x;
  Matrix jac_buffer;  // row-major copy target for the callback
  RhsFn rhs;
  JacFn jac;
  void* data;

  Impl(int n_, double atol, double rtol, RhsFn r, JacFn j, void* d)
      : n(n_), controller(atol, rtol), x(n_, 0.0), jac_buffer(n_, n_), rhs(r), jac(j), data(d) {}
};

namespace {

struct Rhs {
  Rosenbrock4Stepper::RhsFn fn;
  void* data;
  void operator()(const Vector& x, Vector& dxdt, double t) const {
    fn(&x.data()[0], &dxdt.data()[0], t, data);
  }
};

struct Jac {
  Rosenbrock4Stepper::JacFn fn;
  void* data;
  // ublas::matrix<double> is row-major with contiguous storage.
  void operator()(const Vector& x, Matrix& jac, double t, Vector& dfdt) const {
    fn(&x.data()[0], &jac.data()[0], t, &dfdt.data()[0], data);
  }
};

}  // namespace

Rosenbrock4Stepper::Rosenbrock4Stepper(int n, double atol, double rtol, RhsFn rhs, JacFn jac,
                                       void* data)
    : impl_(std::make_unique<Impl>(n, atol, rtol, rhs, jac, data)) {}
Rosenbrock4Stepper::Rosenbrock4Stepper(Rosenbrock4Stepper&&) noexcept = default;
Rosenbrock4Stepper& Rosenbrock4Stepper::operator=(Rosenbrock4Stepper&&) noexcept = default;
Rosenbrock4Stepper::~Rosenbrock4Stepper() = default;

void Rosenbrock4Stepper::set_state(const double* x) {
  for (int i = 0; i < impl_->n; ++i) impl_->x[i] = x[i];
}

const double* Rosenbrock4Stepper::state() const { return &impl_->x.data()[0]; }

bool Rosenbrock4Stepper::TryStep(double& t, double& dt) {
  const Rhs rhs{impl_->rhs, impl_->data};
  const Jac jac{impl_->jac, impl_->data};
  return impl_->controller.try_step(std::make_pair(rhs, jac), impl_->x, t, dt) == odeint::success;
}

}  // namespace obsverify
