#include "studies/gain_ratio.h"

#include "models/sta_observer.h"

namespace obsverify {

GainRatioCheck CheckGainPair(double alpha1, double alpha2) {
  GainRatioCheck g;
  g.alpha1 = alpha1;
  g.alpha2 = alpha2;
  g.implied_L = alpha1 / 1.1;  // inverse of kis = 1.1 L
  g.required_kp = StaProportionalGain(g.implied_L);
  g.ratio = alpha2 / std::sqrt(alpha1);
  g.excess = g.ratio / kLevantRatio;
  return g;
}

bool ValidGainPair(double alpha1, double alpha2, std::string* error) {
  if (std::isfinite(alpha1) && std::isfinite(alpha2) && alpha1 > 0 && alpha2 > 0) return true;
  if (error) *error = "GainPair::alpha1 and GainPair::alpha2 must be finite numbers > 0";
  return false;
}

}  // namespace obsverify
