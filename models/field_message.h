// Validation messages of the configuration structs name the field they are about
// ("SimulationOptions::T = -1: must be > 0"), not a command-line flag: the same structs are
// filled from the command line, study files and tests, and each front end puts the field into
// its own words (cli/ maps it to the flag, studies/spec/ to the file's key).
#pragma once

#include <array>
#include <cmath>
#include <span>
#include <string>
#include <string_view>
#include <utility>

namespace obsverify {

// "<field> = <value>: <problem>"; the value printed to round-trip ("nan", "-1", "0.001").
std::string FieldMessage(std::string_view field, double value, std::string_view problem);
// "<field> = (a, b): <problem>" for a pair.
std::string FieldMessage(std::string_view field, const std::array<double, 2>& value,
                         std::string_view problem);
// "<field> = '<value>': <problem>" for a name.
std::string FieldMessage(std::string_view field, std::string_view value, std::string_view problem);
// "<field>: <problem>" when the value says nothing (a missing one, a relation of two fields).
std::string FieldMessage(std::string_view field, std::string_view problem);

// The end of a failed check in an IsValid(std::string* error): the message goes to *error when
// the caller asked for it, and the check is false (`return FailValidation(error, ...);`).
inline bool FailValidation(std::string* error, std::string message) {
  if (error != nullptr) *error = std::move(message);
  return false;
}
// The first check of every numeric field: not NaN and not infinite.
inline bool IsFinite(double x) { return std::isfinite(x); }

// A field and the name a front end gives it (a flag, a file's key).
struct FieldName {
  std::string_view field, name;
};
// Every field of `names` named in `message` (whole names only) becomes its name.
std::string RenameFields(std::string message, std::span<const FieldName> names);

// The shortest decimal text that reads back as x ("nan", "inf" for non-finite values).
std::string ShortestNumber(double x);

}  // namespace obsverify
