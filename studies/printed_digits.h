// How many significant digits of a printed number a computed value reproduces, both rounded
// the same way ("2082" against 2081.5: 4 of 4). The rule behind the verdicts' first tier and
// the departure search (docs/model.md §4).
#pragma once

#include <optional>

namespace obsverify {

struct DigitAgreement {
  int printed = 0;  // significant digits the paper prints
  int agreeing = 0;
  bool all() const { return agreeing == printed; }
};

// printed != 0 with one unit in its last printed digit `unit` (1e-5 for "0.02985"); nullopt
// when unit <= 0, printed == 0, measured is not finite, or more than 17 digits are printed.
std::optional<DigitAgreement> AgreeingDigits(double printed, double unit, double measured);

}  // namespace obsverify
