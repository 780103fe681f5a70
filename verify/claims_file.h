// Loading data/claims.toml (format: docs/study_format.md, "Claims"). Strict like the study
// files: one line "path:line: problem" on any error.
#pragma once

#include <string>
#include <vector>

#include "verify/claim.h"

namespace obsverify {

std::vector<Claim> LoadClaims(const std::string& path);

// A claims file's optional top-level `title` and `description`: a project of its own names
// itself there, and its report is titled and introduced by them instead of by the paper.
// Both empty when the file sets neither (data/claims.toml).
struct ClaimsHeader {
  std::string title;
  std::string description;
};

// Strict like LoadClaims: a non-string, an empty title, a control character or a description
// without a title is an error "path:line: problem".
ClaimsHeader LoadClaimsHeader(const std::string& path);

// The study files a claims file names with a top-level `studies = ["studies/relay.toml"]`,
// each relative to the claims file's folder; empty when it names none (its studies are then
// the data folder's studies/*.toml).
std::vector<std::string> ClaimStudyFiles(const std::string& path);

}  // namespace obsverify
