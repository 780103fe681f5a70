// Loading study files (format: docs/study_format.md). Strict: a malformed file throws
// DataFileError with one line "path:line: problem", and nothing of it is used.
#pragma once

#include <string>
#include <vector>

#include "studies/spec/study.h"
#include "studies/spec/toml_reader.h"

namespace obsverify {

Study LoadStudy(const std::string& path);

// Every *.toml in `dir`, in file-name order; study ids must be unique across the files.
std::vector<Study> LoadStudies(const std::string& dir);

// The pieces of the study format that the claims file shares (verify/claims_file.cc):
// a measure given as one of ref / formula (+ args) / expr, and a published value string.
Measure ReadMeasureFromToml(const TomlReader& r, const toml::table& t, std::string_view ctx,
                            bool required);
PublishedValue ReadPublishedFromToml(const TomlReader& r, const toml::node& n,
                                     std::string_view ctx);

}  // namespace obsverify
