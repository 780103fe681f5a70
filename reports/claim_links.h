// The links between the claims table and the study sections: the paper location a claim is
// filed under (the claims table's `section` filter), the section that computes a claim (the
// link back from its row), and the claims measured by a study's row (the "claim" column of the
// study tables).
#pragma once

#include <map>
#include <string>
#include <vector>

#include "verify/claim.h"

namespace obsverify::reports {

// The location a claim is filed under. For the paper's claims the first "Table N",
// "Section N", "Figure N" or "Conclusions" of `where`, with N's integer part ("Table 6 Panel C
// (internal)" -> "Table 6", "Section 9.2" -> "Section 9"); for a project's claims, or a
// `where` naming none of them, `where` up to its first " (".
std::string ClaimSection(const std::string& where, bool paper);

// Every location a study's `where` names, in order: "Tables 7 and 8" -> {"Table 7",
// "Table 8"}; for a project, or a `where` naming none, {`where` up to its first " ("}.
std::vector<std::string> WhereSections(const std::string& where, bool paper);

// A study with a section in the report: its id, its `where` and its heading's anchor.
struct StudyAnchor {
  std::string study, where, anchor;
};

// The study a claim's measure reads first: that of a reference, or of an expression's first
// measured [..] reference, or else of its first published {..} reference to a study. Empty
// for a formula, no measure, or an expression over claims only.
std::string FirstStudyOf(const Measure& m);

// The claim whose published value an expression reads first ("t7.ii.ise" of
// "{t7.ii.ise} / {t7.sta.ise}"); empty when it reads none.
std::string FirstClaimOf(const Measure& m);

// The link ("#table6") to the section that computes `claim`: the section of the study its measure
// reads first (FirstStudyOf), else of the first study whose first location (WhereSections) is the
// claim's section, else of the first whose `where` names it; empty when none does.
std::string ClaimBackLink(const Claim& claim, const std::vector<StudyAnchor>& sections, bool paper);

// The claims measured by exactly one study result, in file order: the reference text
// ("table6/A_bl.ise", "poles/ise_nom") -> the claims' ids.
using ClaimsByReference = std::map<std::string, std::vector<std::string>>;
ClaimsByReference IndexClaims(const std::vector<Claim>& claims);

// The "claim" cell of a study table's row for `reference`: the ids comma-separated (empty when
// no claim reads it), and the link to the first one's row ("#claim-t6.A_bl.ise"; empty: none).
struct ClaimCell {
  std::string text, href;
};
ClaimCell ClaimCellOf(const ClaimsByReference& index, const std::string& reference);

}  // namespace obsverify::reports
