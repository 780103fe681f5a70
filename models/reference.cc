#include "models/reference.h"

#include <cmath>

namespace obsverify {
namespace {

// Third derivative of eq. (ref), continuing the expansion in models/reference.h:
//   (ES)''' = E [(-216t^6 + 216t^3 + 882t^2 - 12) S + (756t^4 - 252t - 343) C],
// xd''' = -0.3 (ES)'''; at t = 0, xd'''(0) = -0.3 * -343 = 102.9. E = +0 from kPaperExpZero on,
// as in PaperReference().
template <bool kSkip>
double PaperJerk(double t) {
  const double t2 = t * t, t3 = t2 * t;
  const double e = kSkip && t >= reference_internal::kPaperExpZero ? 0.0 : std::exp(-2.0 * t3);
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

template <bool kSkip>
double Reference::JerkImpl(double t) const {
  return kind_ == ReferenceKind::kMultisine ? MultisineJerk(t) : PaperJerk<kSkip>(t);
}
template double Reference::JerkImpl<true>(double t) const;
template double Reference::JerkImpl<false>(double t) const;

std::optional<ReferenceKind> ParseReferenceKind(std::string_view name) {
  if (name == "paper") return ReferenceKind::kPaper;
  if (name == "multisine") return ReferenceKind::kMultisine;
  return std::nullopt;
}

std::string_view ReferenceKindName(ReferenceKind kind) {
  return kind == ReferenceKind::kMultisine ? "multisine" : "paper";
}

}  // namespace obsverify
