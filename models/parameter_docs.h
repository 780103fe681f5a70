// The docs' parameter tables (docs/parameters.md), generated from the rows so that the docs
// cannot drift from the code (tests/parameter_table_test.cc compares them).
#pragma once

#include <span>
#include <string>
#include <string_view>

#include "models/parameter_table.h"

namespace obsverify {

// A Markdown table, one line per row: name, key, flag, type, default, unit, schemes, axis,
// meaning. A '|' in a cell is escaped.
std::string ParameterTableMarkdown(std::span<const ParameterRow> rows);

// The type's word in the docs: "real", "integer", "bool", "choice", "pair".
std::string_view ParameterTypeName(ParameterType type);

// "a, b, c" from a row's comma list "a,b,c" (choices, schemes), for messages and help.
std::string ListedWords(std::string_view words);
// "--nu" from a row's flag "nu".
std::string DashedFlag(std::string_view flag);

}  // namespace obsverify
