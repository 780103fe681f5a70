#include "replay/smoothed_derivative.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

namespace obsverify {
namespace {

// Weights w_j (j = 0..2m) such that sum_j w_j x_j is the order-th derivative, at window
// position s (0..2m), of the degree-p least-squares polynomial through the window, for unit
// sample spacing. Abscissae are scaled by 1/m for conditioning.
Eigen::VectorXd Weights(int m, int p, int s, int order) {
  const int n = 2 * m + 1;
  Eigen::MatrixXd A(n, p + 1);
  const double scale = 1.0 / std::max(1, m);
  for (int j = 0; j < n; ++j) {
    const double z = (j - s) * scale;
    double zp = 1;
    for (int i = 0; i <= p; ++i, zp *= z) A(j, i) = zp;
  }
  // Row `order` of the pseudo-inverse: coefficient a_order of the fit, as weights on the data.
  const Eigen::MatrixXd pinv = A.completeOrthogonalDecomposition().pseudoInverse();
  double factorial = 1;
  for (int i = 2; i <= order; ++i) factorial *= i;
  return pinv.row(order).transpose() * factorial * std::pow(scale, order);
}

}  // namespace

std::vector<double> SmoothedDerivative(std::span<const double> x, double dt,
                                       const SmoothingOptions& options, int order) {
  const int n = static_cast<int>(x.size());
  std::vector<double> d(x.size(), 0.0);
  if (n < 2) return d;
  int m = std::max(1, static_cast<int>(std::lround(options.half_width / dt)));
  m = std::min(m, (n - 1) / 2);
  if (m < 1) {  // two samples: one difference
    const double v = (x[1] - x[0]) / dt;
    return order == 1 ? std::vector<double>{v, v} : std::vector<double>{0.0, 0.0};
  }
  const int p = std::clamp(options.degree, order, 2 * m);
  const double unit = 1.0 / std::pow(dt, order);
  const Eigen::VectorXd centre = Weights(m, p, m, order) * unit;
  for (int k = m; k < n - m; ++k) {
    double acc = 0;
    const double* w = x.data() + (k - m);
    for (int j = 0; j <= 2 * m; ++j) acc += centre[j] * w[j];
    d[k] = acc;
  }
  // The first and last m samples: the window stays at the edge, the evaluation point moves.
  for (int s = 0; s < m; ++s) {
    const Eigen::VectorXd head = Weights(m, p, s, order) * unit;
    const Eigen::VectorXd tail = Weights(m, p, 2 * m - s, order) * unit;
    double a = 0, b = 0;
    for (int j = 0; j <= 2 * m; ++j) {
      a += head[j] * x[j];
      b += tail[j] * x[n - 1 - 2 * m + j];
    }
    d[s] = a;
    d[n - 1 - s] = b;
  }
  return d;
}

}  // namespace obsverify
