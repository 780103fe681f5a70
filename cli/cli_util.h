// Shared command-line plumbing: the error types (usage exit 2, I/O exit 1), validation messages
// in flag words, strict list parsing, output.
#pragma once

#include <CLI/CLI.hpp>
#include <array>
#include <functional>
#include <nlohmann/json.hpp>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "models/field_message.h"

namespace obsverify::cli {

// Bad input: main() prints "obsverify: error: <what>" as one line on stderr and exits 2.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A file the command was asked to write could not be written: main() prints
// "obsverify: I/O error: <what>" and exits 1 (docs/cli.md §6.2). Unreadable input files are bad
// input (UsageError).
class IoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

inline constexpr int kExitUsage = 2;
inline constexpr int kExitFailure = 1;

// A configuration struct's field (models/field_message.h) and the option that sets it.
using FieldFlag = FieldName;
// The validation message in the words of the command line: every field of `flags` named in it
// becomes its flag ("SimulationOptions::T = -1: must be > 0" -> "--T = -1: must be > 0").
std::string InFlagWords(std::string message, std::span<const FieldFlag> flags);
// Throws UsageError(InFlagWords(error, flags)) unless valid.
void CheckValid(bool valid, const std::string& error, std::span<const FieldFlag> flags);

// The one number syntax of the command line (docs/cli.md §6.1): a finite decimal number as
// std::from_chars reads it, an optional leading '+', nothing else (no spaces, no hex, no inf or
// nan, no empty value). Throws UsageError naming the option otherwise.
double ParseNumber(std::string_view option, std::string_view text);
// The same check without the throw: the empty string if `text` is a finite number, else why not.
std::string NumberSyntaxError(std::string_view text);
// An integer option: an optional sign and decimal digits only (no 1e3, no 1.0, no 0x10); the
// range is the option type's (CLI11 refuses what does not fit). Empty if `text` is one.
std::string IntegerSyntaxError(std::string_view text, bool allow_sign);

// Applies the number syntax to every numeric option of `app` and its subcommands (by CLI11's
// type name FLOAT, INT, UINT), and to every option refuses a value that starts with "--": a
// value left out must not swallow the next flag ("--thh-0 --json"). Call after every option is
// registered.
void MakeStrict(CLI::App* app);

// Notes ("--nu is used by --scheme sta-bl only") belong to the call that makes them: the
// functions that build a run append to the caller's Notes, and a command prints them only once
// its action has returned, so that an error is exactly one line on stderr. Nothing is shared
// between calls (the Python module runs several at once, docs/extending.md §3).
using Notes = std::vector<std::string>;
// "obsverify: note: <what>" on stderr, one line each; on rank 0 alone under mpirun.
void PrintNotes(const Notes& notes);
// An action whose `body` leaves notes: they are printed when it returns and dropped when it
// throws. A body that prints its own one-line error and returns clears them first.
std::function<int()> WithNotes(std::function<int(Notes*)> body);

// Parses exactly N comma-separated finite numbers ("a,b"); throws UsageError naming the
// option otherwise.
template <std::size_t N>
std::array<double, N> ParseList(std::string_view option, const std::string& text);
// Parses one or more comma-separated finite numbers (a ladder such as --dts).
std::vector<double> ParseNumbers(std::string_view option, const std::string& text);

// " [x]": a default for a help text, printed from the struct that holds it.
std::string HelpDefault(double x);
std::string HelpDefault(const std::array<double, 2>& x);

// One JSON object on stdout, full double precision (non-finite numbers become null).
void PrintJson(const nlohmann::json& j);
// Flushes std::cout and stdio's stdout: the empty string when everything printed reached the
// output, else why not ("No space left on device"). main() turns a failure into an I/O error.
std::string FlushStandardOutput();

}  // namespace obsverify::cli
