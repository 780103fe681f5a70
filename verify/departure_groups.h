// Claims explained by one departure (studies/departure.h, docs/model.md §4): the claims that
// name the same `explain_group` are published figures of runs that share the nominal prefix;
// the group's explanation is the set of departure times at which one kick reproduces every one
// of them to its printed digits.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "studies/departure.h"
#include "studies/spec/study.h"
#include "verify/claim.h"

namespace obsverify {

struct ExplainGroup {
  std::string id;
  std::vector<std::string> claims;  // the ids, in file order
  Explanation explanation;
  std::string error;  // why the group could not be searched (the claims then get no window)
};

// The search options of verify: the defaults of ExplainOptions (docs/model.md §4).
ExplainOptions VerifyExplainOptions(int threads);

// Every group of `claims`, in order of first appearance. A group's claims must each be a
// reference "study/run.metric" to an ise, itae or isc of a run that starts on the invariant,
// with a printed value; otherwise the group's `error` says which claim and why.
std::vector<ExplainGroup> ExplainGroups(const std::vector<Claim>& claims,
                                        const std::vector<Study>& studies,
                                        const ExplainOptions& options);

// The group a claim belongs to, or nullptr.
const ExplainGroup* FindGroup(const std::vector<ExplainGroup>& groups, const std::string& claim);

// The note of a claim in a group: "departure (group panelA_1ms, 8 figures): explained by one
// departure at t_d in [3.394, 3.397] s (xh2+1e-15)".
std::string GroupNote(const ExplainGroup& g);

}  // namespace obsverify
