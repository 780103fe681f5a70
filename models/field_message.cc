#include "models/field_message.h"

#include <cctype>
#include <charconv>
#include <cmath>

namespace obsverify {
namespace {

bool IsNameChar(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }

}  // namespace

std::string RenameFields(std::string message, std::span<const FieldName> names) {
  for (const FieldName& f : names) {
    std::size_t at = 0;
    while ((at = message.find(f.field, at)) != std::string::npos) {
      const std::size_t end = at + f.field.size();
      // Whole names only: "LoopConfig::gains.kp" is not inside "LoopConfig::gains.kp2".
      if ((at > 0 && (IsNameChar(message[at - 1]) || message[at - 1] == ':')) ||
          (end < message.size() && IsNameChar(message[end]))) {
        at = end;
        continue;
      }
      message.replace(at, f.field.size(), f.name);
      at += f.name.size();
    }
  }
  return message;
}

std::string ShortestNumber(double x) {
  if (std::isnan(x)) return "nan";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  char buffer[32];
  const auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, x);
  if (ec != std::errc()) return "?";
  std::string s(buffer, end);
  // "5e+06" -> "5e6", "1e-08" -> "1e-8": the exponent as a person writes it.
  if (const auto e = s.find('e'); e != std::string::npos) {
    std::string exponent = s.substr(e + 1);
    const bool negative = exponent[0] == '-';
    if (exponent[0] == '+' || negative) exponent.erase(0, 1);
    while (exponent.size() > 1 && exponent[0] == '0') exponent.erase(0, 1);
    s = s.substr(0, e + 1) + (negative ? "-" : "") + exponent;
  }
  return s;
}

std::string FieldMessage(std::string_view field, double value, std::string_view problem) {
  return std::string(field) + " = " + ShortestNumber(value) + ": " + std::string(problem);
}

std::string FieldMessage(std::string_view field, const std::array<double, 2>& value,
                         std::string_view problem) {
  return std::string(field) + " = (" + ShortestNumber(value[0]) + ", " + ShortestNumber(value[1]) +
         "): " + std::string(problem);
}

std::string FieldMessage(std::string_view field, std::string_view value, std::string_view problem) {
  return std::string(field) + " = '" + std::string(value) + "': " + std::string(problem);
}

std::string FieldMessage(std::string_view field, std::string_view problem) {
  return std::string(field) + ": " + std::string(problem);
}

}  // namespace obsverify
