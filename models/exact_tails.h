// tanh and log cosh with their saturated tails answered without libm, bit for bit what the full
// evaluation gives there (docs/model.md §2, "Exact shortcuts"). The loop calls tanh(vt v) three
// to four times a step with vt = 330, so |vt v| is past the tail whenever |v| > 0.067 rad/s,
// and the I&I's log cosh costs an exp and a log1p per call.
//
// Tanh(x), |x| >= 22: 1 - tanh 22 = 2 e^-44 / (1 + e^-44) < 1.6e-19, far below half an ulp of
// 1 (2^-54 = 5.6e-17), so the correctly rounded tanh is exactly +-1 there; glibc's tanh has a
// branch of its own for |x| >= 22 that returns +-1 exactly. A libm that returned the double
// below 1 would still be faithful, so tests/exact_tails_test.cc checks std::tanh itself, at the
// threshold and over the tail. NaN goes to std::tanh (the comparison is false).
//
// LogCosh(z) = |z| + log1p(exp(-2|z|)) - log 2 (no overflow). For a = |z| >= 20:
// exp(-2a) <= e^-40 = 4.3e-18 and 0 <= log1p(y) <= y, while half an ulp of a is at least
// 2^-49 = 1.8e-15, so a + log1p(exp(-2a)) rounds to a exactly, for any faithful exp and log1p,
// and the result is a - log 2 (a = inf gives inf either way).
#pragma once

#include <cmath>

namespace obsverify {

inline constexpr double kTanhTail = 22.0;
inline constexpr double kLogCoshTail = 20.0;
inline constexpr double kLog2 = 0.69314718055994530942;

inline double Tanh(double x) {
  if (std::abs(x) >= kTanhTail) return std::copysign(1.0, x);
  return std::tanh(x);
}

// log(cosh z) without overflow: |z| + log1p(exp(-2|z|)) - log 2.
inline double LogCosh(double z) {
  const double a = std::abs(z);
  if (a >= kLogCoshTail) return a - kLog2;
  return a + std::log1p(std::exp(-2.0 * a)) - kLog2;
}

}  // namespace obsverify
