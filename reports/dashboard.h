// The verdict dashboard at the top of the report: the claims' verdicts as one bar whose parts
// link to the filtered claims table, and the headline findings, generated from the claims'
// verdicts, reasons and notes (the rules are listed in docs/report.md, "The dashboard").
// Nothing here knows the paper: a project's claims file gets findings by the same rules.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "reports/report_document.h"
#include "verify/verifier.h"

namespace obsverify::reports {

// At most this many findings; past it the smallest groups are merged or left out.
inline constexpr std::size_t kMaxFindings = 10;
// Fewer findings than this from the rules add one on the reproduced claims.
inline constexpr std::size_t kMinFindings = 5;
// Claims sharing one reason make a finding of their own from this many on.
inline constexpr std::size_t kSharedReason = 3;
// Evidence links per finding, worst first, besides the link to the filtered claims table.
inline constexpr std::size_t kFindingLinks = 6;
// A finding's text is a first sentence, cut to about this many characters.
inline constexpr std::size_t kFindingChars = 200;

// The first sentence of `text` (up to ". " or the end, or the first " | " of a joined note),
// cut at a word to at most `max_chars` characters with "..." when longer.
std::string FirstSentence(const std::string& text, std::size_t max_chars = kFindingChars);

// The bar and the findings for `results`; `paper` selects how claims are filed into sections
// (ClaimSection). Every evidence link is "#claim-<id>" of one of `results` or a filter of the
// claims table ("?verdict=differs&expected=unexpected#claims").
ReportDashboard MakeDashboard(const std::vector<ClaimResult>& results, bool paper);
ReportDashboard MakeDashboard(const Verification& v);

}  // namespace obsverify::reports
