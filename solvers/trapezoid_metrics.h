// Trapezoidal-rule metrics on the grid t_k = k h, k = k0..N (docs/model.md §2): every grid point
// of the window weighs h, its two end points h/2. ITAE weighs by absolute t.
#pragma once

#include <cmath>

#include "solvers/simulation_result.h"

namespace obsverify {

class TrapezoidMetrics {
 public:
  TrapezoidMetrics(double h, long k0, long n) : h_(h), k0_(k0), n_(n) {}

  void Add(long k, double e1, double u) {
    if (k < k0_) return;
    const double w = (k == k0_ || k == n_) ? 0.5 : 1.0;
    const double t = static_cast<double>(k) * h_;
    ise_ += w * e1 * e1;
    itae_ += w * t * std::abs(e1);
    isc_ += w * u * u;
  }

  Metrics Result() const { return {h_ * ise_, h_ * itae_, h_ * isc_}; }

 private:
  double h_;
  long k0_, n_;
  double ise_ = 0, itae_ = 0, isc_ = 0;
};

}  // namespace obsverify
