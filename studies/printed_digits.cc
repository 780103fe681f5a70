#include "studies/printed_digits.h"

#include <cmath>

namespace obsverify {

std::optional<DigitAgreement> AgreeingDigits(double printed, double unit, double m) {
  if (!(unit > 0) || printed == 0 || !std::isfinite(m)) return std::nullopt;
  DigitAgreement d;
  d.printed = static_cast<int>(
      std::lround(std::floor(std::log10(std::abs(printed))) - std::log10(unit)) + 1);
  if (d.printed < 1 || d.printed > 17) return std::nullopt;
  // Round both to one unit of the j-th digit from the right, j = 0, 1, ...: the first j at
  // which they agree leaves printed - j agreeing digits.
  for (int j = 0; j < d.printed; ++j) {
    const double u = unit * std::pow(10.0, j);
    if (std::abs(m / u) > 1e15) break;
    if (std::llround(m / u) == std::llround(printed / u)) {
      d.agreeing = d.printed - j;
      return d;
    }
  }
  d.agreeing = 0;
  return d;
}

}  // namespace obsverify
