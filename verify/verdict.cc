#include "verify/verdict.h"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>

namespace obsverify {

std::string Tolerance::Describe() const {
  switch (kind) {
    case Kind::kRelative:
      return fmt::format("{:g}%", 100 * value);
    case Kind::kAbsolute:
      return fmt::format("+-{:g}", value);
    case Kind::kDefault:
      break;
  }
  return "max(1%, last digit)";
}

std::optional<Tolerance> ParseTolerance(std::string_view text, std::string* error) {
  Tolerance t;
  std::string_view s = text;
  const bool percent = !s.empty() && s.back() == '%';
  if (percent) {
    s.remove_suffix(1);
    t.kind = Tolerance::Kind::kRelative;
  } else {
    t.kind = Tolerance::Kind::kAbsolute;
  }
  double v = 0;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || ec != std::errc() || ptr != s.data() + s.size() || !std::isfinite(v) ||
      !(v > 0)) {
    if (error) *error = "tolerance '" + std::string(text) + "' is not '<p>%' or a number > 0";
    return std::nullopt;
  }
  t.value = percent ? v / 100.0 : v;
  return t;
}

double AllowedDeviation(const PublishedValue& p, const Tolerance& t) {
  switch (t.kind) {
    case Tolerance::Kind::kRelative:
      return t.value * std::abs(p.value);
    case Tolerance::Kind::kAbsolute:
      return t.value;
    case Tolerance::Kind::kDefault:
      break;
  }
  return std::max(0.01 * std::abs(p.value), p.last_digit_unit);
}

std::string_view VerdictName(Verdict v) {
  switch (v) {
    case Verdict::kReproduced:
      return "reproduced";
    case Verdict::kDiffers:
      return "differs";
    case Verdict::kNotCheckable:
      break;
  }
  return "not-checkable";
}

Judgement Judge(const PublishedValue& p, const Tolerance& t, std::optional<double> measured) {
  Judgement j;
  j.measured = measured;
  if (!measured || !std::isfinite(*measured)) {
    j.measured.reset();
    j.verdict = Verdict::kNotCheckable;
    return j;
  }
  const double m = *measured;
  bool ok = false;
  switch (p.kind) {
    case PublishedValue::Kind::kValue:
      j.allowed = AllowedDeviation(p, t);
      j.deviation = m - p.value;
      if (p.value != 0) j.ratio = m / p.value;
      ok = std::abs(m - p.value) <= j.allowed;
      break;
    case PublishedValue::Kind::kBelow:
      ok = m < p.value;
      break;
    case PublishedValue::Kind::kAbove:
      ok = m > p.value;
      break;
    case PublishedValue::Kind::kRange:
      ok = p.lo <= m && m <= p.hi;
      break;
  }
  j.verdict = ok ? Verdict::kReproduced : Verdict::kDiffers;
  return j;
}

}  // namespace obsverify
