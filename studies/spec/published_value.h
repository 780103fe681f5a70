// A number as the paper prints it. The printed text is kept because it carries the precision
// the authors claim: "0.00690" promises five decimals, "2285" a unit. That printed precision
// is the default tolerance rule (one unit in the last printed digit).
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "studies/printed_digits.h"

namespace obsverify {

struct PublishedValue {
  enum class Kind {
    kValue,  // "0.02985", "-1098.5", "2.9e-3"
    kBelow,  // "<0.0005": the paper claims an upper bound
    kAbove,  // ">1"
    kRange,  // "4..6": the paper claims an interval ("four to six samples")
  };
  std::string text;
  Kind kind = Kind::kValue;
  double value = 0;       // kValue; the bound for kBelow / kAbove
  double lo = 0, hi = 0;  // kRange
  // One unit in the last printed digit of `value` (1e-5 for "0.02985", 1 for "2285").
  double last_digit_unit = 0;
};

// Parses the forms above; returns nullopt and sets *error on anything else.
std::optional<PublishedValue> ParsePublished(std::string_view text, std::string* error);

// One unit in the last printed digit of a decimal literal ("0.0069" -> 1e-4, "1.2e3" -> 100).
std::optional<double> LastDigitUnit(std::string_view literal);

// The digits of a printed value (kValue) that `measured` reproduces (studies/printed_digits.h).
std::optional<DigitAgreement> AgreeingDigits(const PublishedValue& published, double measured);

}  // namespace obsverify
