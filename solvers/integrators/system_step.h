// One fixed step of explicit Euler or classical RK4 for ANY odeint-signature system
// sys(x, dxdt, t) with a std::array state: the plant under a held input, an observer driven by
// a held measurement. The caller owns the grid; nothing is allocated.
//
// Euler is written out because it IS the rig's update (x + h f, with f at the start of the
// step); RK4 is Boost.Odeint's runge_kutta4, the stepper `simulate --solver rk4` uses, so
// "rk4" means one thing everywhere. (For adaptive solvers and CVODE over an interval use
// SystemAdvancer, solvers/integrators/system_advancer.h.)
#pragma once

#include <array>
#include <cstddef>

#include "solvers/integrators/odeint_steppers.h"

namespace obsverify {

template <class System, std::size_t N>
void EulerSystemStep(const System& sys, std::array<double, N>& x, double t, double h) {
  std::array<double, N> d;
  sys(x, d, t);
  for (std::size_t i = 0; i < N; ++i) x[i] += h * d[i];
}

// Keeps odeint's stepper (its scratch arrays) across steps.
template <std::size_t N>
class Rk4SystemStepper {
 public:
  template <class System>
  void Step(const System& sys, std::array<double, N>& x, double t, double h) {
    // A pointer-sized functor: odeint takes the system by value.
    const System* s = &sys;
    stepper_.do_step([s](const std::array<double, N>& xs, std::array<double, N>& ds,
                         double ts) { (*s)(xs, ds, ts); },
                     x, t, h);
  }

 private:
  boost::numeric::odeint::runge_kutta4<std::array<double, N>> stepper_;
};

}  // namespace obsverify
