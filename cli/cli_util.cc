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
