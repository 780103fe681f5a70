// Reading the entries of a study file on a registered model other than the pendulum
// (studies/spec/model_study.h, docs/study_format.md "Studies on any model"). An entry is on a
// model when it says `model = "<name>"`, or its file's [defaults] does; "pendulum" (the
// default) leaves it to the pendulum's readers in study_file.cc.
#pragma once

#include <set>
#include <string>
#include <string_view>

#include "studies/spec/study.h"
#include "studies/spec/toml_reader.h"

namespace obsverify {

// The file's [defaults] when they name a model other than the pendulum.
struct ModelDefaults {
  const Model* model = nullptr;  // null: the pendulum's [defaults] (or none)
  const toml::table* table = nullptr;
};
ModelDefaults ReadModelDefaults(const TomlReader& r, const toml::table& root);

// The model an entry is on: its own `model` key, else the defaults'; null for the pendulum.
// An unknown name fails at its line, listing the registered models.
const Model* EntryModel(const TomlReader& r, const toml::table& t, const ModelDefaults& d,
                        std::string_view ctx);

// The entries, each validated as the simulator will see it; a bad one fails with
// "path:line: <entry> '<id>': ..." at the line of the key it is about.
void ReadModelRun(const TomlReader& r, const toml::table& t, const ModelDefaults& d,
                  const Model& model, std::set<std::string>* ids, Study* s);
void ReadModelLadder(const TomlReader& r, const toml::table& t, const ModelDefaults& d,
                     const Model& model, std::set<std::string>* ids, Study* s);
void ReadModelMap(const TomlReader& r, const toml::table& t, const ModelDefaults& d,
                  const Model& model, std::set<std::string>* ids, Study* s);

}  // namespace obsverify
