// Reference trajectories with analytic derivatives (docs/model.md §1.2 and §1.7).
#pragma once

#include <cmath>
#include <optional>
#include <string_view>

#include "models/reference_sample.h"
#include "models/reference_samples.h"

// The fused realisation (solvers/realisations/simulate_fused.cc) compiles this header with FMA
// contraction. Inlined into its loop, the reference's products would contract with the loop's sums
// (x1 - 0.3 w into one fma) and change that realisation's bits; its build defines
// OBSVERIFY_REFERENCE_NOINLINE so that At() stays an out-of-line call there, whose body is
// contracted on its own.
#ifdef OBSVERIFY_REFERENCE_NOINLINE
#define OBSVERIFY_REFERENCE_AT [[gnu::noinline]]
#else
#define OBSVERIFY_REFERENCE_AT
#endif

namespace obsverify {

enum class ReferenceKind {
  kPaper,      // xd = 0.3 (1 - exp(-2 t^3) sin 7t), paper eq. (ref)
  kMultisine,  // xd = sin t + sin(3t)/3 + sin(5t)/5, the hardware protocol
};

std::optional<ReferenceKind> ParseReferenceKind(std::string_view name);
std::string_view ReferenceKindName(ReferenceKind kind);

namespace reference_internal {

// From t = kPaperExpZero on, exp(-2t^3) is exactly +0, so the paper's reference takes +0 for it
// instead of calling exp: glibc's exp takes its slow underflow path there (4.5x an ordinary
// exp, and t > 7.2 s is 88% of a 60 s run). Why +0 exactly: for t >= 7.2 the argument
// -2 t^3 <= -746.49 (t*t*t is monotone in t under rounding, -2x is exact), and
// exp(-746.49) ~ 2^-1077.0 is less than a quarter of the smallest subnormal 2^-1074, so any
// exp with an error below 0.87 ulp returns +0 (a positive result rounds to +0, never -0); glibc
// does (for arguments below -1024, t > 8, by its explicit __math_uflow(0) branch, between by
// rounding its subnormal result), and tests/reference_samples_test.cc checks every grid point
// of the studies' grids bit for bit against the evaluation without the skip. The skip only replaces
// the value exp would have returned, the same operands then flow through the same expressions, so
// no algebra on signed zeros is involved (for the signs see models/reference_samples.h).
inline constexpr double kPaperExpZero = 7.2;

// Paper eq. (ref). With E = exp(-2t^3), S = sin 7t, C = cos 7t:
//   E' = -6t^2 E,  (ES)'  = E (7C - 6t^2 S),
//   (ES)'' = E [(36t^4 - 12t - 49) S - 84 t^2 C],
// so xd' = -0.3 (ES)' and xd'' = -0.3 (ES)''; xd(0) = 0.3, xd'(0) = -2.1, xd''(0) = 0.
// kSkip = false calls exp everywhere: the test of the skip compares the two.
template <bool kSkip>
inline ReferenceSample PaperReference(double t) {
  const double t2 = t * t;
  const double e = kSkip && t >= kPaperExpZero ? 0.0 : std::exp(-2.0 * t2 * t);
  const double s = std::sin(7.0 * t);
  const double c = std::cos(7.0 * t);
  ReferenceSample r;
  r.xd = 0.3 * (1.0 - e * s);
  r.xd_dot = -0.3 * e * (7.0 * c - 6.0 * t2 * s);
  r.xd_ddot = -0.3 * e * ((36.0 * t2 * t2 - 12.0 * t - 49.0) * s - 84.0 * t2 * c);
  return r;
}

// Third derivative, continuing the expansion above:
//   (ES)''' = E [(-216t^6 + 216t^3 + 882t^2 - 12) S + (756t^4 - 252t - 343) C],
// xd''' = -0.3 (ES)'''; at t = 0, xd'''(0) = -0.3 * -343 = 102.9.
template <bool kSkip>
inline double PaperJerk(double t) {
  const double t2 = t * t, t3 = t2 * t;
  const double e = kSkip && t >= kPaperExpZero ? 0.0 : std::exp(-2.0 * t3);
  const double s = std::sin(7.0 * t);
  const double c = std::cos(7.0 * t);
  return -0.3 * e *
         ((-216.0 * t3 * t3 + 216.0 * t3 + 882.0 * t2 - 12.0) * s +
          (756.0 * t2 * t2 - 252.0 * t - 343.0) * c);
}

// Hardware protocol: xd = sin t + sin(3t)/3 + sin(5t)/5,
//   xd' = cos t + cos 3t + cos 5t,  xd'' = -(sin t + 3 sin 3t + 5 sin 5t).
inline ReferenceSample MultisineReference(double t) {
  const double s1 = std::sin(t), s3 = std::sin(3.0 * t), s5 = std::sin(5.0 * t);
  ReferenceSample r;
  r.xd = s1 + s3 / 3.0 + s5 / 5.0;
  r.xd_dot = std::cos(t) + std::cos(3.0 * t) + std::cos(5.0 * t);
  r.xd_ddot = -(s1 + 3.0 * s3 + 5.0 * s5);
  return r;
}

}  // namespace reference_internal

// A value type, evaluated once per right-hand-side call and inlined into it; a switch rather
// than a virtual call keeps the hot loop free of indirect dispatch. It may point to a table of
// its own samples on a run's grid (models/reference_samples.h), owned by whoever runs the loop
// and outliving it; At() then reads the grid points from the table.
class Reference {
 public:
  constexpr explicit Reference(ReferenceKind kind = ReferenceKind::kPaper,
                               const ReferenceSamples* samples = nullptr)
      : kind_(kind), samples_(samples) {}
  ReferenceKind kind() const { return kind_; }
  const ReferenceSamples* samples() const { return samples_; }

  OBSVERIFY_REFERENCE_AT ReferenceSample At(double t) const {
    if (samples_ != nullptr) {
      ReferenceSample r;
      if (samples_->Find(t, &r)) return r;
    }
    return Evaluate(t);
  }
  // The formula, without the table.
  ReferenceSample Evaluate(double t) const {
    if (kind_ == ReferenceKind::kMultisine) return reference_internal::MultisineReference(t);
    return reference_internal::PaperReference<true>(t);
  }
  // xd''', needed only by the Jacobian's df/dt (rosenbrock4); kept out of At() so the Euler hot
  // loop does not pay for it.
  double Jerk(double t) const;

 private:
  ReferenceKind kind_;
  const ReferenceSamples* samples_;
};

}  // namespace obsverify
