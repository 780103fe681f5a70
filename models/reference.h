// Reference trajectories with analytic derivatives (docs/model.md §1.2 and §1.6).
#pragma once

#include <optional>
#include <string_view>

namespace obsverify {

struct ReferenceSample {
  double xd = 0;
  double xd_dot = 0;
  double xd_ddot = 0;
};

enum class ReferenceKind {
  kPaper,      // xd = 0.3 (1 - exp(-2 t^3) sin 7t), paper eq. (ref)
  kMultisine,  // xd = sin t + sin(3t)/3 + sin(5t)/5, the hardware protocol
};

std::optional<ReferenceKind> ParseReferenceKind(std::string_view name);
std::string_view ReferenceKindName(ReferenceKind kind);

// A value type, evaluated once per right-hand-side call; a switch rather than a virtual call
// keeps the hot loop free of indirect dispatch.
class Reference {
 public:
  constexpr explicit Reference(ReferenceKind kind = ReferenceKind::kPaper) : kind_(kind) {}
  ReferenceKind kind() const { return kind_; }
  ReferenceSample At(double t) const;
  // xd''', needed only by the Jacobian's df/dt (rosenbrock4); kept out of At() so the Euler hot
  // loop does not pay for it.
  double Jerk(double t) const;

 private:
  ReferenceKind kind_;
};

}  // namespace obsverify
