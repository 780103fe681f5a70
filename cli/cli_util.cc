#include "cli/cli_util.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <iostream>

#include "models/field_message.h"

namespace obsverify::cli {

double ParseNumber(std::string_view option, std::string_view text) {
  double value = 0;
  const char* first = text.data();
  const char* last = text.data() + text.size();
  if (!text.empty() && *first == '+') ++first;
  const auto [ptr, ec] = std::from_chars(first, last, value);
  if (text.empty() || ec != std::errc() || ptr != last || !std::isfinite(value)) {
    throw UsageError(std::string(option) + ": '" + std::string(text) + "' is not a finite number");
  }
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

std::string InFlagWords(std::string message, std::span<const FieldFlag> flags) {
  return RenameFields(std::move(message), flags);
}

void CheckValid(bool valid, const std::string& error, std::span<const FieldFlag> flags) {
  if (!valid) throw UsageError(InFlagWords(error, flags));
}

std::string HelpDefault(double x) { return " [" + ShortestNumber(x) + "]"; }
std::string HelpDefault(const std::array<double, 2>& x) {
  return " [" + ShortestNumber(x[0]) + "," + ShortestNumber(x[1]) + "]";
}

void PrintJson(const nlohmann::json& j) { std::cout << j.dump(2) << '\n'; }

}  // namespace obsverify::cli
