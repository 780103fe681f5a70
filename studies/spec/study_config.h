// The configuration keys of study-file entries (docs/study_format.md, "Configuration keys"),
// shared by the entry readers: study_file.cc, and map_spec.cc for [[map]].
#pragma once

#include <functional>
#include <set>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "models/loop_config.h"
#include "solvers/simulation_options.h"
#include "studies/spec/study.h"
#include "studies/spec/toml_reader.h"

namespace obsverify {

// The keys a run (or [defaults]) may set.
std::span<const std::string_view> StudyConfigKeys();
// Applies the configuration keys present in `t` on top of (config, options, roundoff).
void ApplyStudyConfig(const TomlReader& r, const toml::table& t, std::string_view ctx,
                      LoopConfig* c, SimulationOptions* o, RoundoffSpec* ro);
// A validation message in the file's words ("SimulationOptions::dt" -> "dt"); `key` receives the
// key the message is about, or "" when it names no configuration field first.
std::string StudyConfigMessage(const std::string& error, std::string* key);
// The entry's id: present, letters, digits, '_' or '-', and unique over `ids`.
std::string ReadStudyEntryId(const TomlReader& r, const toml::table& t, std::string_view kind,
                             std::set<std::string>* ids);

// The [[map]] entries of a study file (studies/spec/map_spec.cc), on top of its [defaults];
// those for which `skip` holds (the maps of another model, studies/spec/model_entries.h) are
// left to their own reader.
void ReadMapSpecs(const TomlReader& r, const toml::table& root, const LoopConfig& config,
                  const SimulationOptions& options, const RoundoffSpec& roundoff,
                  std::set<std::string>* ids, std::vector<MapSpec>* out,
                  const std::function<bool(const toml::table&)>& skip = {});

}  // namespace obsverify
