// Fixed-step integrators, Drake style: a non-virtual public Step() that counts and calls the
// protected DoStep() of the concrete integrator. CRTP instead of a virtual DoStep keeps the
// per-step call static, so the hot loop inlines into one function (no indirect dispatch).
#pragma once

#include "solvers/integrators/system_concepts.h"
#include "solvers/simulation_result.h"

namespace obsverify {

template <class Derived, class System>
class FixedStepIntegrator {
 public:
  using State = typename System::State;
  using Outputs = OutputsOf<System>;

  explicit FixedStepIntegrator(const System& system) : system_(system) {}

  // Advances x from t to t + h. Returns the system's outputs at (t, x) before the step, which
  // the first stage computes anyway: the integrand then costs no extra model call.
  Outputs Step(double t, double h, State& x) {
    ++stats_.steps;
    return static_cast<Derived*>(this)->DoStep(t, h, x);
  }

  const SolverStatistics& statistics() const { return stats_; }
  const System& dynamics() const { return system_; }

 protected:
  void CountRhs(long n = 1) { stats_.rhs_evals += n; }

 private:
  const System& system_;
  SolverStatistics stats_;
};

// Explicit Euler for the whole closed loop, docs/model.md §2: x_{k+1} = x_k + h f(t_k, x_k), with u
// computed (and held) from the state at the start of the step.
template <class System>
class EulerIntegrator final : public FixedStepIntegrator<EulerIntegrator<System>, System> {
  using Base = FixedStepIntegrator<EulerIntegrator<System>, System>;
  friend Base;

 public:
  using State = typename Base::State;
  using Outputs = typename Base::Outputs;
  using Base::Base;
  static constexpr int kOrder = 1;

 protected:
  Outputs DoStep(double t, double h, State& x) {
    State d;
    const Outputs out = this->dynamics().Evaluate(t, x, &d);
    this->CountRhs();
    for (int i = 0; i < System::kSize; ++i) x[i] += h * d[i];
    return out;
  }
};

}  // namespace obsverify
