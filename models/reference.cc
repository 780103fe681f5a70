#include "models/reference.h"

#include <cmath>

namespace obsverify {
namespace {

// Paper eq. (ref). With E = exp(-2t^3), S = sin 7t, C = cos 7t:
//   E' = -6t^2 E,  (ES)'  = E (7C - 6t^2 S),
//   (ES)'' = E [(36t^4 - 12t - 49) S - 84 t^2 C],
// so xd' = -0.3 (ES)' and xd'' = -0.3 (ES)''; xd(0) = 0.3, xd'(0) = -2.1, xd''(0) = 0.
ReferenceSample PaperReference(double t) {
  const double t2 = t * t;
  const double e = std::exp(-2.0 * t2 * t);
  const double s = std::sin(7.0 * t);
  const double c = std::cos(7.0 * t);
  ReferenceSample r;
  r.xd = 0.3 * (1.0 - e * s);
  r.xd_dot = -0.3 * e * (7.0 * c - 6.0 * t2 * s);
  r.xd_ddot = -0.3 * e * ((36.0 * t2 * t2 - 12.0 * t - 49.0) * s - 84.0 * t2 * c);
  return r;
}

// Hardware protocol: xd = sin t + sin(3t)/3 + sin(5t)/5,
//   xd' = cos t + cos 3t + cos 5t,  xd'' = -(sin t + 3 sin 3t + 5 sin 5t).
ReferenceSample MultisineReference(double t) {
  const double s1 = std::sin(t), s3 = std::sin(3.0 * t), s5 = std::sin(5.0 * t);
  ReferenceSample r;
  r.xd = s1 + s3 / 3.0 + s5 / 5.0;
  r.xd_dot = std::cos(t) + std::cos(3.0 * t) + std::cos(5.0 * t);
  r.xd_ddot = -(s1 + 3.0 * s3 + 5.0 * s5);
  return r;
}

// Third derivative of eq. (ref), continuing the expansion above:
//   (ES)''' = E [(-216t^6 + 216t^3 + 882t^2 - 12) S + (756t^4 - 252t - 343) C],
// xd''' = -0.3 (ES)'''; at t = 0, xd'''(0) = -0.3 * -343 = 102.9.
double PaperJerk(double t) {
  const double t2 = t * t, t3 = t2 * t;
  const double e = std::exp(-2.0 * t3);
  const double s = std::sin(7.0 * t);
  const double c = std::cos(7.0 * t);
  return -0.3 * e *
         ((-216.0 * t3 * t3 + 216.0 * t3 + 882.0 * t2 - 12.0) * s +
          (756.0 * t2 * t2 - 252.0 * t - 343.0) * c);
}

// Multisine: xd''' = -(cos t + 9 cos 3t + 25 cos 5t).
double MultisineJerk(double t) {
  return -(std::cos(t) + 9.0 * std::cos(3.0 * t) + 25.0 * std::cos(5.0 * t));
}

}  // namespace

double Reference::Jerk(double t) const {
  return kind_ == ReferenceKind::kMultisine ? MultisineJerk(t) : PaperJerk(t);
}

ReferenceSample Reference::At(double t) const {
  switch (kind_) {
    case ReferenceKind::kMultisine:
      return MultisineReference(t);
    case ReferenceKind::kPaper:
      break;
  }
  return PaperReference(t);
}

std::optional<ReferenceKind> ParseReferenceKind(std::string_view name) {
  if (name == "paper") return ReferenceKind::kPaper;
  if (name == "multisine") return ReferenceKind::kMultisine;
  return std::nullopt;
}

std::string_view ReferenceKindName(ReferenceKind kind) {
  return kind == ReferenceKind::kMultisine ? "multisine" : "paper";
}

}  // namespace obsverify
