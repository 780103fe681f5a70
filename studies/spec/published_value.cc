#include "studies/spec/published_value.h"

#include <cctype>
#include <charconv>
#include <cmath>

#include "studies/spec/user_text.h"

namespace obsverify {
namespace {

std::string_view Trim(std::string_view s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
  return s;
}

std::optional<double> ParseDouble(std::string_view s) {
  s = Trim(s);
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  double v = 0;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || ec != std::errc() || ptr != s.data() + s.size() || !std::isfinite(v))
    return std::nullopt;
  return v;
}

}  // namespace

std::optional<double> LastDigitUnit(std::string_view literal) {
  literal = Trim(literal);
  if (!ParseDouble(literal)) return std::nullopt;
  std::string_view mantissa = literal;
  int exponent = 0;
  if (const auto e = literal.find_first_of("eE"); e != std::string_view::npos) {
    mantissa = literal.substr(0, e);
    const auto x = ParseDouble(literal.substr(e + 1));
    if (!x) return std::nullopt;
    exponent = static_cast<int>(*x);
  }
  int decimals = 0;
  if (const auto dot = mantissa.find('.'); dot != std::string_view::npos)
    decimals = static_cast<int>(mantissa.size() - dot - 1);
  return std::pow(10.0, exponent - decimals);
}

std::optional<PublishedValue> ParsePublished(std::string_view text, std::string* error) {
  auto fail = [&](const std::string& why) -> std::optional<PublishedValue> {
    if (error != nullptr) *error = why;
    return std::nullopt;
  };
  PublishedValue p;
  p.text = std::string(Trim(text));
  std::string_view s = p.text;
  if (s.empty()) return fail("published value is empty");
  if (s.front() == '<' || s.front() == '>') {
    p.kind = s.front() == '<' ? PublishedValue::Kind::kBelow : PublishedValue::Kind::kAbove;
    const auto v = ParseDouble(s.substr(1));
    if (!v) return fail("published bound '" + EchoText(p.text) + "' is not '<number' or '>number'");
    p.value = *v;
    p.last_digit_unit = LastDigitUnit(s.substr(1)).value_or(0);
    return p;
  }
  if (const auto dots = s.find(".."); dots != std::string_view::npos) {
    const auto lo = ParseDouble(s.substr(0, dots));
    const auto hi = ParseDouble(s.substr(dots + 2));
    if (!lo || !hi || *lo > *hi)
      return fail("published range '" + EchoText(p.text) + "' is not 'lo..hi' with lo <= hi");
    p.kind = PublishedValue::Kind::kRange;
    p.lo = *lo;
    p.hi = *hi;
    p.value = 0.5 * (*lo + *hi);
    return p;
  }
  const auto v = ParseDouble(s);
  if (!v)
    return fail("published value '" + EchoText(p.text) + "' is not a number, '<x', '>x' or 'a..b'");
  p.value = *v;
  p.last_digit_unit = *LastDigitUnit(s);
  return p;
}

std::optional<DigitAgreement> AgreeingDigits(const PublishedValue& p, double m) {
  if (p.kind != PublishedValue::Kind::kValue) return std::nullopt;
  return AgreeingDigits(p.value, p.last_digit_unit, m);
}

}  // namespace obsverify
