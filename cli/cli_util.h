// Shared command-line plumbing: validation messages in flag words, CLI11's strict number syntax,
// notes and output. The error types and the number syntax are api/'s, named here too.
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

#include "api/errors.h"
#include "api/number_syntax.h"
#include "models/field_message.h"

namespace obsverify::cli {

// The error types, the notes and the number syntax are the front ends' shared ones (api/).
using api::IoError;
using api::kExitFailure;
using api::kExitUsage;
using api::Notes;
using api::UsageError;

using api::IntegerSyntaxError;
using api::NumberSyntaxError;
using api::ParseList;
using api::ParseNumber;
using api::ParseNumbers;
using api::ReadInteger;
using api::ReadNumber;

// A configuration struct's field (models/field_message.h) and the option that sets it.
using FieldFlag = FieldName;
// The validation message in the words of the command line: every field of `flags` named in it
// becomes its flag ("SimulationOptions::T = -1: must be > 0" -> "--T = -1: must be > 0").
std::string InFlagWords(std::string message, std::span<const FieldFlag> flags);
// Throws UsageError(InFlagWords(error, flags)) unless valid.
void CheckValid(bool valid, const std::string& error, std::span<const FieldFlag> flags);

// Applies the number syntax to every numeric option of `app` and its subcommands (by CLI11's
// type name FLOAT, INT, UINT), and to every option refuses a value that starts with "--": a
// value left out must not swallow the next flag ("--thh-0 --json"). Call after every option is
// registered.
void MakeStrict(CLI::App* app);

// "obsverify: note: <what>" on stderr, one line each; on rank 0 alone under mpirun.
void PrintNotes(const Notes& notes);
// An action whose `body` leaves notes: they are printed when it returns and dropped when it
// throws. A body that prints its own one-line error and returns clears them first.
std::function<int()> WithNotes(std::function<int(Notes*)> body);

// " [x]": a default for a help text, printed from the struct that holds it.
std::string HelpDefault(double x);
std::string HelpDefault(const std::array<double, 2>& x);

// One JSON object on stdout, full double precision (non-finite numbers become null).
void PrintJson(const nlohmann::json& j);
// Flushes std::cout and stdio's stdout: the empty string when everything printed reached the
// output, else why not ("No space left on device"). main() turns a failure into an I/O error.
std::string FlushStandardOutput();

}  // namespace obsverify::cli
