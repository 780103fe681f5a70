// The one number syntax of the front ends (docs/cli.md §1): a finite decimal number as
// std::from_chars reads it, an optional leading '+', nothing else (no spaces, no hex, no inf or
// nan, no empty value); lists are comma-separated.
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace obsverify::api {

// Whether `text` is such a number; *value receives it.
bool ReadNumber(std::string_view text, double* value);
// An integer in canonical decimal, or nothing: an optional sign and digits only, within the
// 64-bit range.
std::optional<std::string> ReadInteger(std::string_view text, bool allow_sign);

// Throws UsageError naming the option unless `text` is a number.
double ParseNumber(std::string_view option, std::string_view text);
// The same check without the throw: the empty string if `text` is a finite number, else why not.
std::string NumberSyntaxError(std::string_view text);
// An integer: an optional sign and decimal digits only (no 1e3, no 1.0, no 0x10). Empty if
// `text` is one.
std::string IntegerSyntaxError(std::string_view text, bool allow_sign);

// Parses exactly N comma-separated finite numbers ("a,b"); throws UsageError naming the
// option otherwise.
template <std::size_t N>
std::array<double, N> ParseList(std::string_view option, const std::string& text);
// Parses one or more comma-separated finite numbers (a ladder such as --dts).
std::vector<double> ParseNumbers(std::string_view option, const std::string& text);

}  // namespace obsverify::api
