// Shared command-line plumbing: the usage-error type (exit 2), strict list parsing, output.
#pragma once

#include <array>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace obsverify::cli {

// Bad input: main() prints "obsverify: error: <what>" as one line on stderr and exits 2.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

inline constexpr int kExitUsage = 2;

// Parses exactly N comma-separated finite numbers ("a,b"); throws UsageError naming the
// option otherwise.
template <std::size_t N>
std::array<double, N> ParseList(std::string_view option, const std::string& text);
// Parses one or more comma-separated finite numbers (a ladder such as --dts).
std::vector<double> ParseNumbers(std::string_view option, const std::string& text);
double ParseNumber(std::string_view option, std::string_view text);

// One JSON object on stdout, full double precision (non-finite numbers become null).
void PrintJson(const nlohmann::json& j);

}  // namespace obsverify::cli
