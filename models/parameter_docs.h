// The docs' parameter tables (docs/parameters.md), generated from the rows so that the docs
// cannot drift from the code (tests/parameter_table_test.cc compares them).
#pragma once

#include <span>
#include <string>

#include "models/parameter_table.h"

namespace obsverify {

// A Markdown table, one line per row: name, key, flag, type, default, unit, schemes, axis,
// meaning. A '|' in a cell is escaped.
std::string ParameterTableMarkdown(std::span<const ParameterRow> rows);

// The type's word in the docs: "real", "integer", "bool", "choice", "pair".
std::string_view ParameterTypeName(ParameterType type);

}  // namespace obsverify
