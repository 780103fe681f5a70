// The Levant–Moreno gain-ratio invariant (paper eq. invariant, section "The published
// super-twisting gains"): kps / sqrt(kis) = 1.5 sqrt(L) / sqrt(1.1 L) = 1.5 / sqrt(1.1)
// for every admissible L. A published pair (alpha1 = integral, alpha2 = proportional gain) is
// checked against it: implied L = alpha1 / 1.1, required kps = 1.5 sqrt(L),
// ratio = alpha2 / sqrt(alpha1), excess = ratio / 1.430 (paper Table 4).
#pragma once

#include <cmath>
#include <string>

namespace obsverify {

inline const double kLevantRatio = 1.5 / std::sqrt(1.1);  // 1.4302...

struct GainRatioCheck {
  double alpha1 = 0, alpha2 = 0;
  double implied_L = 0;
  double required_kp = 0;
  double ratio = 0;
  double excess = 0;
};

// Precondition: alpha1 > 0, alpha2 > 0 (checked by ValidGainPair).
GainRatioCheck CheckGainPair(double alpha1, double alpha2);
bool ValidGainPair(double alpha1, double alpha2, std::string* error);

}  // namespace obsverify
