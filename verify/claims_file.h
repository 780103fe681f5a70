// Loading data/claims.toml (format: docs/study_format.md, "Claims"). Strict like the study
// files: one line "path:line: problem" on any error.
#pragma once

#include <string>
#include <vector>

#include "verify/claim.h"

namespace obsverify {

std::vector<Claim> LoadClaims(const std::string& path);

}  // namespace obsverify
