// The N_Vector side of CVODE's callbacks for a fixed-size state (std::array<double, N>): the
// one adapter that CvodeSimulator (solvers/integrators/cvode_simulator.h) and SystemAdvancer
// (solvers/integrators/system_advancer.h) register as their right-hand side.
#pragma once

#include <nvector/nvector_serial.h>

#include <algorithm>
#include <cmath>
#include <tuple>

namespace obsverify::internal {

// CVODE's y as a State.
template <class State>
State LoadCvodeState(N_Vector y) {
  State x;
  const double* p = N_VGetArrayPointer(y);
  std::copy(p, p + std::tuple_size_v<State>, x.begin());
  return x;
}

template <class Member>
struct DerivativesMember;
template <class Self, class S>
struct DerivativesMember<void (Self::*)(double, const S&, S*)> {
  using Class = Self;
  using State = S;
};

// CVODE's right-hand side from a member void Self::f(double t, const State& x, State* d) of the
// object passed as user data: d goes to ydot, and a derivative that is not finite returns 1
// (> 0: recoverable, CVODE retries with a smaller step). Register it as
// &CvodeRhs<&Self::f>; f may be private.
template <auto kDerivatives>
int CvodeRhs(double t, N_Vector y, N_Vector ydot, void* data) {
  using M = DerivativesMember<decltype(kDerivatives)>;
  using State = typename M::State;
  State d;
  (static_cast<typename M::Class*>(data)->*kDerivatives)(t, LoadCvodeState<State>(y), &d);
  double* out = N_VGetArrayPointer(ydot);
  bool finite = true;
  for (std::size_t i = 0; i < d.size(); ++i) {
    out[i] = d[i];
    finite &= std::isfinite(d[i]);
  }
  return finite ? 0 : 1;
}

}  // namespace obsverify::internal
