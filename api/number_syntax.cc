#include "api/number_syntax.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>

#include "api/errors.h"

namespace obsverify::api {
namespace {

// 'text', built by appending (GCC 12 misreads the operator+ chain here as an overlapping copy).
std::string Quoted(std::string_view text) {
  std::string out;
  out.append("'").append(text).append("'");
  return out;
}

}  // namespace

bool ReadNumber(std::string_view text, double* value) {
  const char* first = text.data();
  const char* last = text.data() + text.size();
  if (!text.empty() && *first == '+') {
    ++first;
    if (first != last && *first == '-') return false;  // "+-1"
  }
  // from_chars refuses " 1", "" and "0x10" (it reads the 0 and stops short), "1e999" (range).
  const auto [ptr, ec] = std::from_chars(first, last, *value);
  return ec == std::errc() && ptr == last && std::isfinite(*value);
}

// An integer's value in canonical decimal, or nothing: an optional sign and digits only,
// within the 64-bit range (CLI11 then refuses what does not fit a narrower option).
std::optional<std::string> ReadInteger(std::string_view text, bool allow_sign) {
  const char* first = text.data();
  const char* last = text.data() + text.size();
  if (first != last && *first == '+') ++first;
  if (first == last || (*first == '-' && !allow_sign)) return std::nullopt;
  if (*first == '-' && text[0] == '+') return std::nullopt;  // "+-1"
  for (const char* p = *first == '-' ? first + 1 : first; p != last; ++p)
    if (*p < '0' || *p > '9') return std::nullopt;
  if (allow_sign) {
    std::int64_t v = 0;
    const auto [ptr, ec] = std::from_chars(first, last, v);
    if (ec != std::errc() || ptr != last) return std::nullopt;
    return std::to_string(v);
  }
  std::uint64_t v = 0;
  const auto [ptr, ec] = std::from_chars(first, last, v);
  if (ec != std::errc() || ptr != last) return std::nullopt;
  return std::to_string(v);
}

std::string NumberSyntaxError(std::string_view text) {
  double value = 0;
  if (ReadNumber(text, &value)) return {};
  return Quoted(text).append(" is not a finite number");
}

std::string IntegerSyntaxError(std::string_view text, bool allow_sign) {
  if (ReadInteger(text, allow_sign).has_value()) return {};
  return Quoted(text).append(allow_sign ? " is not an integer" : " is not a non-negative integer");
}

double ParseNumber(std::string_view option, std::string_view text) {
  double value = 0;
  if (!ReadNumber(text, &value))
    throw UsageError(std::string(option) + ": " + NumberSyntaxError(text));
  return value;
}

std::vector<double> ParseNumbers(std::string_view option, const std::string& text) {
  std::vector<double> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = text.find(',', start);
    const std::size_t end = comma == std::string::npos ? text.size() : comma;
    out.push_back(ParseNumber(option, std::string_view(text).substr(start, end - start)));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

template <std::size_t N>
std::array<double, N> ParseList(std::string_view option, const std::string& text) {
  const std::vector<double> values = ParseNumbers(option, text);
  if (values.size() != N) {
    throw UsageError(std::string(option) + " expects " + std::to_string(N) +
                     " comma-separated numbers, got " + std::to_string(values.size()) + ": '" +
                     text + "'");
  }
  std::array<double, N> out{};
  std::copy(values.begin(), values.end(), out.begin());
  return out;
}

template std::array<double, 2> ParseList<2>(std::string_view, const std::string&);

}  // namespace obsverify::api
