// One row per parameter of a model or of the solver options (docs/parameters.md): the single
// list that every front end reads. The command line's flags and help, the study files' keys,
// the map and sweep axes, the result JSON, the Python keyword arguments and the docs' tables
// are all generated from the rows, so that adding a parameter takes one struct field and one
// row (compare Drake's systems/analysis/simulator_config.h).
#pragma once

#include <array>
#include <limits>
#include <span>
#include <string>
#include <string_view>

namespace obsverify {

enum class ParameterType {
  kReal,     // a finite double
  kInteger,  // a whole number, stored as a double by the accessors
  kBool,     // 0 or 1 through the accessors
  kChoice,   // one word of `choices`
  kPair,     // two finite doubles, written "a,b" on the command line and [a, b] in TOML
};

// The descriptive part of a row, the same for every model.
struct ParameterRow {
  std::string_view name{};  // identifier in JSON, CSV and Python: "nu", "xh2_0", "t_from"
  std::string_view key{};   // study-file key: usually the name ("from" for t_from)
  std::string_view flag{};  // command-line flag without the dashes: "nu", "xh2-0", "from"
  ParameterType type = ParameterType::kReal;
  std::string_view default_text{};  // as the docs print it: "5", "0.03,1", "the plant's (th1, th2)"
  std::string_view unit{};          // "s", "1/s", "" for a pure number
  std::string_view help{};          // one sentence, no trailing period
  // The schemes the row has an effect on, comma-separated ("sta-bl"); empty: every scheme. A
  // value given for another scheme is accepted and noted as having no effect.
  std::string_view schemes{};
  std::string_view choices{};  // kChoice: the accepted words, comma-separated
  bool axis = false;           // may be a map or sweep axis (kReal only)
  bool required = false;       // has no default: a front end refuses a run without it
  // Validation of a kReal or kInteger value, and of each entry of a kPair: finite, and within
  // [min, max]; with positive, also > 0.
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool positive = false;
};

// A kReal row whose name, study-file key and flag are one word, usable as a map axis: the
// common case of a model's own parameter.
inline ParameterRow RealRow(std::string_view name, std::string_view default_text,
                            std::string_view unit, std::string_view help) {
  ParameterRow row;
  row.name = row.key = row.flag = name;
  row.type = ParameterType::kReal;
  row.default_text = default_text;
  row.unit = unit;
  row.help = help;
  row.axis = true;
  return row;
}

// A row with its accessors on the configuration struct it describes (capture-less lambdas).
// Exactly the accessors of the row's type are set: get/set for kReal, kInteger and kBool,
// get_text/set_text for kChoice (set_text returns false for a word outside `choices`),
// get_pair/set_pair for kPair.
template <class Config>
struct Parameter {
  ParameterRow row;
  double (*get)(const Config&) = nullptr;
  void (*set)(Config&, double) = nullptr;
  std::string (*get_text)(const Config&) = nullptr;
  bool (*set_text)(Config&, std::string_view) = nullptr;
  std::array<double, 2> (*get_pair)(const Config&) = nullptr;
  void (*set_pair)(Config&, std::array<double, 2>) = nullptr;
};

// The row named `name` (or with that key or flag), or null.
template <class Config>
const Parameter<Config>* FindParameter(std::span<const Parameter<Config>> table,
                                       std::string_view name) {
  for (const Parameter<Config>& p : table)
    if (p.row.name == name || p.row.key == name || p.row.flag == name) return &p;
  return nullptr;
}

// Whether `row` applies to `scheme` (its comma-separated list names it, or is empty).
inline bool AppliesTo(const ParameterRow& row, std::string_view scheme) {
  if (row.schemes.empty()) return true;
  std::string_view rest = row.schemes;
  while (!rest.empty()) {
    const auto comma = rest.find(',');
    if (rest.substr(0, comma) == scheme) return true;
    if (comma == std::string_view::npos) break;
    rest.remove_prefix(comma + 1);
  }
  return false;
}

}  // namespace obsverify
