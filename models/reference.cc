#include "models/reference.h"

#include <cmath>

namespace obsverify {
namespace {

// Multisine: xd''' = -(cos t + 9 cos 3t + 25 cos 5t).
double MultisineJerk(double t) {
  return -(std::cos(t) + 9.0 * std::cos(3.0 * t) + 25.0 * std::cos(5.0 * t));
}

}  // namespace

double Reference::Jerk(double t) const {
  return kind_ == ReferenceKind::kMultisine ? MultisineJerk(t)
                                            : reference_internal::PaperJerk<true>(t);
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
