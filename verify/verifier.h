// Measures every claim: loads the studies and the claims, runs the studies (in parallel), and
// judges each claim against what was measured. Verdicts are computed here, from our runs;
// nothing in the data files states a verdict.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "studies/runner/study_runner.h"
#include "studies/spec/study.h"
#include "verify/claim.h"
#include "verify/claims_file.h"
#include "verify/departure_groups.h"
#include "verify/verdict.h"

namespace obsverify {

struct ClaimResult {
  const Claim* claim = nullptr;
  Judgement judgement;
  const ExplainGroup* group = nullptr;  // the claim's explanation group, if it has one
  // The departure-design members (kicked during the run) that reproduce every printed digit:
  // their departure times, and how many such members the ensemble has.
  std::vector<double> departure_hits;
  std::vector<double> departure_values;  // the claim's value in each of them
  int departure_members = 0;
  std::string note;  // reason, measurement problem, round-off ensemble, ...
  // True when the claim was expected to reproduce and did not (what --strict fails on).
  bool unexpected() const;
};

struct VerificationSummary {
  int total = 0, reproduced = 0, reproduced_generic = 0, realisation = 0, differs = 0,
      not_checkable = 0, unexpected = 0;
};

class Verification {
 public:
  // data_dir holds studies/*.toml and claims.toml. Throws DataFileError on a malformed file.
  // With `claims_file`, that file's claims instead, over the studies it names
  // (ClaimStudyFiles) or else data_dir's.
  static std::unique_ptr<Verification> Run(const std::string& data_dir,
                                           const RunnerOptions& options,
                                           const std::string& claims_file = "");

  const std::vector<Study>& studies() const { return studies_; }
  const StudySet& study_set() const { return set_; }
  const std::vector<Claim>& claims() const { return claims_; }
  // The claims file read, and its title and description (LoadClaimsHeader).
  const std::string& claims_path() const { return claims_path_; }
  const ClaimsHeader& header() const { return header_; }
  const std::vector<ClaimResult>& results() const { return results_; }
  const std::vector<ExplainGroup>& groups() const { return groups_; }
  VerificationSummary Summary() const;

 private:
  Verification() = default;
  std::vector<Study> studies_;
  StudySet set_;
  std::vector<Claim> claims_;
  std::string claims_path_;
  ClaimsHeader header_;
  std::vector<ExplainGroup> groups_;
  std::vector<ClaimResult> results_;
};

// The notes of a figure judged over its round-off ensemble (exposed for tests): the ensemble's
// modes, the mode that decided a reproduced-generic or realisation verdict as "k of n members"
// ("one member" when it holds a single run), and how many printed digits agree.
std::vector<std::string> RoundoffNotes(const Judgement& j, const PublishedValue& published);

// Judges one claim against a set of study results (exposed for tests).
// With `group`, a claim whose exact run and ensemble differ but whose group is explained by a
// departure is a realisation of that departure.
ClaimResult JudgeClaim(const Claim& claim, const StudySet& set, const std::vector<Claim>& all,
                       const ExplainGroup* group = nullptr);

}  // namespace obsverify
