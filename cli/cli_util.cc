#include "cli/cli_util.h"

#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <optional>
#include <vector>

#include "models/field_message.h"
#include "studies/job_exchange.h"

namespace obsverify::cli {

namespace {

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

// An integer option's value in canonical decimal, or nothing: an optional sign and digits only,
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

}  // namespace

std::string NumberSyntaxError(std::string_view text) {
  double value = 0;
  if (ReadNumber(text, &value)) return {};
  return "'" + std::string(text) + "' is not a finite number";
}

std::string IntegerSyntaxError(std::string_view text, bool allow_sign) {
  return ReadInteger(text, allow_sign).has_value()
             ? std::string()
             : "'" + std::string(text) + "' is not " +
                   (allow_sign ? "an integer" : "a non-negative integer");
}

double ParseNumber(std::string_view option, std::string_view text) {
  double value = 0;
  if (!ReadNumber(text, &value))
    throw UsageError(std::string(option) + ": " + NumberSyntaxError(text));
  return value;
}

void MakeStrict(CLI::App* app) {
  for (CLI::Option* opt : app->get_options()) {
    if (opt->get_type_size() == 0) continue;  // a flag takes no value
    const std::string type = opt->get_type_name();
    const bool is_float = type == "FLOAT", is_int = type == "INT", is_uint = type == "UINT";
    // The value is checked, then handed to CLI11 rewritten exactly: a double as its hexadecimal
    // form (CLI11 reads it through strtold, which would round a decimal twice), an integer in
    // canonical decimal (CLI11's strtoll base 0 would read "010" as octal 8).
    opt->check(CLI::Validator(
        [is_float, is_int, is_uint](std::string& value) -> std::string {
          if (value.size() >= 2 && value[0] == '-' && value[1] == '-')
            return "missing value (got the option '" + value + "')";
          if (is_float) {
            double x = 0;
            if (!ReadNumber(value, &x)) return NumberSyntaxError(value);
            value = fmt::format("{:a}", x);
          } else if (is_int || is_uint) {
            const std::optional<std::string> canonical = ReadInteger(value, is_int);
            if (!canonical) return IntegerSyntaxError(value, is_int);
            value = *canonical;
          }
          return {};
        },
        "", "strict syntax"));
  }
  for (CLI::App* sub : app->get_subcommands([](CLI::App*) { return true; })) MakeStrict(sub);
}

void PrintNotes(const Notes& notes) {
  if (!WritesOutput() || notes.empty()) return;
  // Notes follow a command whose output arrived: a failed stdout is one I/O error line alone.
  if (const std::string why = FlushStandardOutput(); !why.empty())
    throw IoError("cannot write standard output: " + why);
  for (const std::string& n : notes) std::cerr << "obsverify: note: " << n << '\n';
}

std::function<int()> WithNotes(std::function<int(Notes*)> body) {
  return [body = std::move(body)] {
    Notes notes;
    const int code = body(&notes);
    PrintNotes(notes);
    return code;
  };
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

std::string FlushStandardOutput() {
  // stdio first, for its errno: std::cout writes through stdout (synchronised with stdio), and
  // its own flush would lose the reason with the buffer.
  errno = 0;
  const bool flushed = std::fflush(stdout) == 0;
  const int error = errno;
  std::cout.flush();
  if (flushed && std::ferror(stdout) == 0 && !std::cout.fail()) return "";
  if (!flushed && error != 0) return std::strerror(error);
  // The failed write was an earlier one, whose buffer stdio has dropped with its errno.
  return "an earlier write failed";
}

}  // namespace obsverify::cli
