// Study files as a front end of the parameter table (models/parameter_table.h): a row's key is
// the file's key, its type the value's TOML type, and its validation an error at the key's line.
#pragma once

#include <string_view>

#include "solvers/systems/model_registry.h"
#include "studies/spec/toml_reader.h"

namespace obsverify {

// Applies every row key present in `t` to `config`, by the row's type (a number, an integer, a
// boolean, a string among the row's choices, an array of two numbers); errors name the file,
// line and key (TomlReader::Fail at the key's node). Keys of `t` that are no row are left to
// the caller (TomlReader::AllowOnly).
void ApplyParameterKeys(const TomlReader& r, const toml::table& t, std::string_view ctx,
                        ModelConfig* config);

// Whether `key` is the study-file key of one of `model`'s rows.
bool IsParameterKey(const Model& model, std::string_view key);

}  // namespace obsverify
