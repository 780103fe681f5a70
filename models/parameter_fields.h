// Validation messages name a configuration struct's field ("LoopConfig::nu = -1: must be > 0",
// models/field_message.h); each front end names a row by its own word (the flag, the file's
// key). A table's fields listed once, by row name, give every front end its renaming.
#pragma once

#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "models/field_message.h"
#include "models/parameter_table.h"

namespace obsverify {

// A struct field and the name of the row that sets it.
struct FieldRow {
  std::string_view field;  // "LoopConfig::gains.kp"
  std::string_view row;    // "kp"
};

// The renaming of `fields` into the words of one front end: each field becomes `prefix` and
// the flag (by_flag) or the key of the row named in `rows`. Fields whose row is not in `rows`
// or has no flag (key) are left out.
class FieldWords {
 public:
  FieldWords(std::span<const FieldRow> fields, std::span<const ParameterRow> rows, bool by_flag,
             std::string_view prefix);
  std::span<const FieldName> names() const { return names_; }
  std::string Rename(std::string message) const { return RenameFields(std::move(message), names_); }

 private:
  std::vector<std::string> words_;
  std::vector<FieldName> names_;
};

}  // namespace obsverify
