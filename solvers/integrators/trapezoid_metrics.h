// Trapezoidal-rule integrals on the grid t_k = k h, k = k0..N (docs/model.md §2, (M32)): every
// grid point of the window weighs h, its two end points h/2. The integrand is the caller's
// (solvers/integrators/integrand.h); for the paper's metrics ITAE weighs by absolute t.
#pragma once

#include <array>

namespace obsverify {

template <int kSize>
class TrapezoidQuadrature {
 public:
  TrapezoidQuadrature(double h, long k0, long n) : h_(h), k0_(k0), n_(n) {}

  bool InWindow(long k) const { return k >= k0_; }

  // g = the integrand at t_k; points before the window are ignored.
  void Add(long k, const std::array<double, kSize>& g) {
    if (k < k0_) return;
    const double w = (k == k0_ || k == n_) ? 0.5 : 1.0;
    for (int i = 0; i < kSize; ++i) sum_[i] += w * g[i];
  }

  std::array<double, kSize> Result() const {
    std::array<double, kSize> q;
    for (int i = 0; i < kSize; ++i) q[i] = h_ * sum_[i];
    return q;
  }

 private:
  double h_;
  long k0_, n_;
  std::array<double, kSize> sum_{};
};

}  // namespace obsverify
