#include "reports/dashboard.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <functional>
#include <optional>

#include "reports/claim_links.h"
#include "reports/report_sections.h"

namespace obsverify::reports {
namespace {

using Claims = std::vector<const ClaimResult*>;

// A first sentence shorter than this is continued by the next.
constexpr std::size_t kShortSentence = 40;

// The bar's parts in order, with their colours.
struct PartSpec {
  Verdict verdict;
  const char* css_class;
};
constexpr PartSpec kParts[] = {{Verdict::kReproduced, "ok"},
                               {Verdict::kReproducedGeneric, "gen"},
                               {Verdict::kRealisation, "real"},
                               {Verdict::kDiffers, "bad"},
                               {Verdict::kNotCheckable, "na"}};

// How far a claim is off: |log(measured / published)|; -1 without a ratio (ranked last).
double Badness(const ClaimResult& r) {
  const std::optional<double>& q = r.judgement.ratio;
  return q && *q > 0 && std::isfinite(*q) ? std::abs(std::log(*q)) : -1.0;
}

// Worst first, in file order on ties (the results are one vector, so their addresses are).
void SortWorstFirst(Claims* c) {
  std::sort(c->begin(), c->end(), [](const ClaimResult* a, const ClaimResult* b) {
    const double x = Badness(*a), y = Badness(*b);
    return x != y ? x > y : std::less<const ClaimResult*>()(a, b);
  });
}

std::string Numbers(std::size_t n) {
  return fmt::format("{} published number{}", n, n == 1 ? "" : "s");
}

// What a claim says about itself: its reason, else its note, else the first part of the
// verifier's note.
std::string Why(const ClaimResult& r) {
  if (!r.claim->reason.empty()) return r.claim->reason;
  if (!r.claim->note.empty()) return r.claim->note;
  return r.note.substr(0, r.note.find(" | "));
}

std::string Encode(const std::string& s) {
  std::string out;
  for (char c : s) {
    const unsigned char u = static_cast<unsigned char>(c);
    if (std::isalnum(u) || c == '-' || c == '.' || c == '_' || c == '~')
      out += c;
    else
      out += fmt::format("%{:02X}", u);
  }
  return out;
}

// A filter of the claims table by its rows' data attributes; empty fields match anything.
struct Filter {
  std::string verdict, section, expected;
};

bool Matches(const ClaimResult& r, const Filter& f, bool paper) {
  return (f.verdict.empty() || f.verdict == VerdictName(r.judgement.verdict)) &&
         (f.section.empty() || f.section == ClaimSection(r.claim->where, paper)) &&
         (f.expected.empty() || f.expected == (r.unexpected() ? "unexpected" : "expected"));
}

// "all 7 (Table 6, unexpected)" -> "?section=Table%206&expected=unexpected#claims".
DashboardLink FilterLink(const std::vector<ClaimResult>& results, const Filter& f, bool paper) {
  const auto n = std::count_if(results.begin(), results.end(),
                               [&](const ClaimResult& r) { return Matches(r, f, paper); });
  std::string query, what;
  for (const auto& [key, value] :
       {std::pair{"verdict", &f.verdict}, {"section", &f.section}, {"expected", &f.expected}}) {
    if (value->empty()) continue;
    query += fmt::format("{}{}={}", query.empty() ? "?" : "&", key, Encode(*value));
    what += fmt::format("{}{}", what.empty() ? "" : ", ", *value);
  }
  return {fmt::format("all {} ({})", n, what), query + "#claims"};
}

// The claims' sections in file order: "Table 2, Table 3, Table 6 and 2 more".
std::string Sections(Claims claims, bool paper) {
  std::sort(claims.begin(), claims.end(), std::less<const ClaimResult*>());
  std::vector<std::string> names;
  for (const ClaimResult* r : claims) {
    std::string s = ClaimSection(r->claim->where, paper);
    if (std::find(names.begin(), names.end(), s) == names.end()) names.push_back(std::move(s));
  }
  // A project's sections may hold commas ("Cart, Table 1").
  const bool commas = std::any_of(names.begin(), names.end(),
                                  [](const std::string& n) { return n.find(',') != n.npos; });
  std::string out;
  for (std::size_t i = 0; i < names.size() && i < 3; ++i)
    out += (i == 0 ? "" : commas ? "; " : ", ") + names[i];
  if (names.size() > 3) out += fmt::format(" and {} more", names.size() - 3);
  return out;
}

// "t6.C_sign.itae: ITAE of ..., paper 0.0188, ours 0.3212. <why>"
std::string Detail(const ClaimResult& r) {
  const Claim& c = *r.claim;
  const std::string ours =
      r.judgement.measured ? fmt::format("ours {:.5g}", *r.judgement.measured) : "not measured";
  std::string text = fmt::format("{}: {}, paper {}, {}.", c.id, c.quantity, c.published.text, ours);
  std::string why = FirstSentence(Why(r));
  if (why.empty()) return text;
  why[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(why[0])));
  return text + " " + why;
}

// The first claim's id and why, for a finding whose claims share no one reason.
std::string FirstWhy(const Claims& claims) {
  for (const ClaimResult* r : claims)
    if (const std::string why = FirstSentence(Why(*r)); !why.empty())
      return r->claim->id + ": " + why;
  return "";
}

enum class Rule {
  kUnexpected,      // one section's unexpected verdicts
  kUnexpectedRest,  // the unexpected verdicts of the sections left out
  kShared,          // expected differences sharing one reason
  kSharedRest,      // the other expected differences
  kRealisation,
  kGeneric,
  kGroup,  // one explain group
  kNotCheckable,
  kReproduced,  // only when the rules give too few findings
};

struct Group {
  Rule rule;
  std::string key;  // the section (kUnexpected) or the shared reason
  Claims claims;
  bool kept = false;  // never left out: the first group of its rule
  const ExplainGroup* group = nullptr;
};

// Claims by a key, in order of first appearance.
std::vector<std::pair<std::string, Claims>> Bucket(const Claims& claims,
                                                   std::string (*key)(const ClaimResult&, bool),
                                                   bool paper) {
  std::vector<std::pair<std::string, Claims>> out;
  for (const ClaimResult* r : claims) {
    const std::string k = key(*r, paper);
    auto it = std::find_if(out.begin(), out.end(), [&](const auto& b) { return b.first == k; });
    if (it == out.end()) it = out.insert(out.end(), {k, {}});
    it->second.push_back(r);
  }
  return out;
}
std::string SectionKey(const ClaimResult& r, bool paper) {
  return ClaimSection(r.claim->where, paper);
}
std::string ReasonKey(const ClaimResult& r, bool) { return Why(r); }

Claims Select(const std::vector<ClaimResult>& results, bool (*pick)(const ClaimResult&)) {
  Claims out;
  for (const ClaimResult& r : results)
    if (pick(r)) out.push_back(&r);
  return out;
}

// Rule a: one group per section of unexpected verdicts, the worst section first.
void AddUnexpected(const std::vector<ClaimResult>& results, bool paper, std::vector<Group>* g) {
  auto buckets = Bucket(Select(results, [](const ClaimResult& r) { return r.unexpected(); }),
                        SectionKey, paper);
  for (auto& [section, claims] : buckets) SortWorstFirst(&claims);
  std::stable_sort(buckets.begin(), buckets.end(), [](const auto& a, const auto& b) {
    return Badness(*a.second.front()) > Badness(*b.second.front());
  });
  bool first = true;
  for (auto& [section, claims] : buckets) {
    g->push_back({Rule::kUnexpected, section, std::move(claims), first});
    first = false;
  }
  g->push_back({Rule::kUnexpectedRest, "", {}, true});
}

// Rule b: expected differences by shared reason, the largest group first; the rest together.
void AddShared(const std::vector<ClaimResult>& results, bool paper, std::vector<Group>* g) {
  auto buckets = Bucket(Select(results,
                               [](const ClaimResult& r) {
                                 return r.judgement.verdict == Verdict::kDiffers && !r.unexpected();
                               }),
                        ReasonKey, paper);
  std::stable_sort(buckets.begin(), buckets.end(),
                   [](const auto& a, const auto& b) { return a.second.size() > b.second.size(); });
  Claims rest;
  bool first = true;
  for (auto& [reason, claims] : buckets) {
    SortWorstFirst(&claims);
    if (claims.size() < kSharedReason) {
      rest.insert(rest.end(), claims.begin(), claims.end());
      continue;
    }
    g->push_back({Rule::kShared, reason, std::move(claims), first});
    first = false;
  }
  SortWorstFirst(&rest);
  g->push_back({Rule::kSharedRest, "", std::move(rest), true});
}

// Rules c and d: the round-off verdicts, the explain groups, the largest not-checkable group.
void AddRoundoffAndUnchecked(const std::vector<ClaimResult>& results, bool paper,
                             std::vector<Group>* g) {
  g->push_back(
      {Rule::kRealisation, "",
       Select(results,
              [](const ClaimResult& r) { return r.judgement.verdict == Verdict::kRealisation; }),
       true});
  g->push_back({Rule::kGeneric, "",
                Select(results,
                       [](const ClaimResult& r) {
                         return r.judgement.verdict == Verdict::kReproducedGeneric;
                       }),
                true});
  std::vector<const ExplainGroup*> groups;
  for (const ClaimResult& r : results)
    if (r.group && std::find(groups.begin(), groups.end(), r.group) == groups.end())
      groups.push_back(r.group);
  for (const ExplainGroup* eg : groups) {
    Group group{Rule::kGroup, eg->id, {}, false, eg};
    for (const ClaimResult& r : results)
      if (r.group == eg) group.claims.push_back(&r);
    g->push_back(std::move(group));
  }
  auto buckets = Bucket(
      Select(results,
             [](const ClaimResult& r) { return r.judgement.verdict == Verdict::kNotCheckable; }),
      ReasonKey, paper);
  const auto largest = std::max_element(buckets.begin(), buckets.end(), [](auto& a, auto& b) {
    return a.second.size() < b.second.size();  // the first of the largest
  });
  if (largest != buckets.end())
    g->push_back({Rule::kNotCheckable, largest->first, std::move(largest->second), true});
}

std::size_t Shown(const std::vector<Group>& g) {
  return std::count_if(g.begin(), g.end(), [](const Group& x) { return !x.claims.empty(); });
}

// Leaves out the smallest groups (the later on ties) until at most kMaxFindings show; a left-out
// section or shared reason joins its rule's rest, so the counts stay whole.
void Cap(std::vector<Group>* g) {
  while (Shown(*g) > kMaxFindings) {
    std::size_t pick = g->size();
    for (std::size_t i = 0; i < g->size(); ++i)
      if (!(*g)[i].kept && !(*g)[i].claims.empty() &&
          (pick == g->size() || (*g)[i].claims.size() <= (*g)[pick].claims.size()))
        pick = i;
    if (pick == g->size()) return;
    const Group out = (*g)[pick];
    g->erase(g->begin() + static_cast<std::ptrdiff_t>(pick));
    const Rule sink = out.rule == Rule::kUnexpected ? Rule::kUnexpectedRest
                      : out.rule == Rule::kShared   ? Rule::kSharedRest
                                                    : out.rule;
    for (Group& x : *g)
      if (x.rule == sink && sink != out.rule) {
        x.claims.insert(x.claims.end(), out.claims.begin(), out.claims.end());
        SortWorstFirst(&x.claims);
      }
  }
}

// The claims' links, worst first, and the filter that shows them all in the claims table.
std::vector<DashboardLink> Evidence(const std::vector<ClaimResult>& results, const Claims& claims,
                                    const std::optional<Filter>& filter, bool paper) {
  std::vector<DashboardLink> links;
  for (std::size_t i = 0; i < claims.size() && i < kFindingLinks; ++i)
    links.push_back({claims[i]->claim->id, "#claim-" + claims[i]->claim->id});
  if (filter) links.push_back(FilterLink(results, *filter, paper));
  return links;
}

// "5 published numbers differ although they should reproduce", or "... do not give the
// verdict we expected" when some were expected to be a round-off verdict or did not differ.
std::string NotAsExpected(const Claims& claims, const std::string& numbers) {
  const std::size_t n = claims.size();
  const bool differ = std::all_of(claims.begin(), claims.end(), [](const ClaimResult* r) {
    return r->judgement.verdict == Verdict::kDiffers && r->claim->expect == Expectation::kReproduce;
  });
  return differ ? fmt::format("{} {} although {} should reproduce", numbers,
                              n == 1 ? "differs" : "differ", n == 1 ? "it" : "they")
                : fmt::format("{} {} not give the verdict we expected", numbers,
                              n == 1 ? "does" : "do");
}

std::string UnexpectedTitle(const Group& g) {
  const std::size_t n = g.claims.size();
  std::string title = NotAsExpected(g.claims, Numbers(n));
  const ClaimResult& worst = *g.claims.front();
  if (Badness(worst) >= 0)
    title += fmt::format(" (worst x{:.3g}, {})", *worst.judgement.ratio, worst.claim->id);
  else if (n == 1)
    title += " (" + worst.claim->id + ")";
  return title;
}

std::string SharedRestTitle(const Group& g, bool after_shared) {
  const std::size_t n = g.claims.size();
  std::vector<std::string> reasons;
  for (const ClaimResult* r : g.claims)
    if (std::find(reasons.begin(), reasons.end(), Why(*r)) == reasons.end())
      reasons.push_back(Why(*r));
  const std::string how = reasons.size() == 1
                              ? (n == 1 ? "for a reason of its own" : "for one reason")
                          : reasons.size() == n ? "each for its own reason"
                                                : fmt::format("for {} reasons", reasons.size());
  return fmt::format("{} {}published number{} {}, as expected, {}", n, after_shared ? "other " : "",
                     n == 1 ? "" : "s", n == 1 ? "differs" : "differ", how);
}

std::string GroupTitle(const Group& g) {
  const ExplainGroup& eg = *g.group;
  const std::string what = !eg.error.empty() ? "not searched"
                           : eg.explanation.Explained()
                               ? "explained by one departure from the invariant"
                               : "no single departure explains them";
  return fmt::format("{} of group {}: {}", Numbers(g.claims.size()), eg.id, what);
}

Finding MakeFinding(const std::vector<ClaimResult>& results, const Group& g, bool paper,
                    bool after_shared) {
  const std::size_t n = g.claims.size();
  const std::string are = n == 1 ? "is" : "are";
  switch (g.rule) {
    case Rule::kUnexpected:
      return {g.key + ": " + UnexpectedTitle(g), Detail(*g.claims.front()),
              Evidence(results, g.claims, Filter{"", g.key, "unexpected"}, paper)};
    case Rule::kUnexpectedRest:
      return {
          NotAsExpected(g.claims, fmt::format("{} more published number{}", n, n == 1 ? "" : "s")) +
              " (" + Sections(g.claims, paper) + ")",
          Detail(*g.claims.front()),
          Evidence(results, g.claims, Filter{"", "", "unexpected"}, paper)};
    case Rule::kShared:
      return {fmt::format("{} differ, as expected, for one reason ({})", Numbers(n),
                          Sections(g.claims, paper)),
              FirstSentence(g.key),
              Evidence(results, g.claims, Filter{"differs", "", "expected"}, paper)};
    case Rule::kSharedRest:
      return {SharedRestTitle(g, after_shared), FirstWhy(g.claims),
              Evidence(results, g.claims, Filter{"differs", "", "expected"}, paper)};
    case Rule::kRealisation:
      return {fmt::format("{} {} one realisation of round-off, not the exact run's value",
                          Numbers(n), are),
              FirstWhy(g.claims),
              Evidence(results, g.claims, Filter{"realisation", "", ""}, paper)};
    case Rule::kGeneric:
      return {fmt::format("{} {} the value that survives round-off, not the exact run's",
                          Numbers(n), n == 1 ? "matches" : "match"),
              FirstWhy(g.claims),
              Evidence(results, g.claims, Filter{"reproduced-generic", "", ""}, paper)};
    case Rule::kGroup:
      return {GroupTitle(g), FirstSentence(GroupNote(*g.group)),
              Evidence(results, g.claims, std::nullopt, paper)};
    case Rule::kNotCheckable:
      return {fmt::format("{} cannot be checked here ({})", Numbers(n), Sections(g.claims, paper)),
              FirstSentence(g.key),
              Evidence(results, g.claims, Filter{"not-checkable", "", ""}, paper)};
    case Rule::kReproduced:
      break;
  }
  return {fmt::format("{} of {} published numbers reproduce ({})", n, results.size(),
                      Sections(g.claims, paper)),
          "Each within one unit of its last printed digit, or the tolerance its claim names.",
          Evidence(results, g.claims, Filter{"reproduced", "", ""}, paper)};
}

}  // namespace

std::string FirstSentence(const std::string& text, std::size_t max_chars) {
  std::string s = text.substr(0, text.find(" | "));
  std::replace(s.begin(), s.end(), '\n', ' ');
  // A sentence too short to say much ("Uses our figure.") takes the next one along.
  std::size_t end = s.find(". ");
  while (end != std::string::npos && end + 1 < kShortSentence) end = s.find(". ", end + 2);
  if (end != std::string::npos) s.resize(end + 1);
  if (s.size() <= max_chars) return s;
  std::size_t cut = s.rfind(' ', max_chars - 3);
  if (cut == std::string::npos || cut == 0) cut = max_chars - 3;
  return s.substr(0, cut) + "...";
}

}  // namespace obsverify::reports

namespace obsverify::reports {

ReportDashboard MakeDashboard(const std::vector<ClaimResult>& results, bool paper) {
  ReportDashboard d;
  for (const PartSpec& p : kParts) {
    const int n = static_cast<int>(std::count_if(
        results.begin(), results.end(), [&](auto& r) { return r.judgement.verdict == p.verdict; }));
    const std::string name(VerdictName(p.verdict));
    if (n > 0) d.parts.push_back({name, n, p.css_class, "?verdict=" + name + "#claims"});
  }
  std::vector<Group> groups;
  AddUnexpected(results, paper, &groups);
  AddShared(results, paper, &groups);
  AddRoundoffAndUnchecked(results, paper, &groups);
  Cap(&groups);
  if (Shown(groups) < kMinFindings) {
    Group reproduced{Rule::kReproduced, "", {}, true};
    reproduced.claims = Select(
        results, [](const ClaimResult& r) { return r.judgement.verdict == Verdict::kReproduced; });
    groups.push_back(std::move(reproduced));
  }
  const bool shared = std::any_of(groups.begin(), groups.end(), [](const Group& g) {
    return g.rule == Rule::kShared && !g.claims.empty();
  });
  for (const Group& g : groups)
    if (!g.claims.empty()) d.findings.push_back(MakeFinding(results, g, paper, shared));
  return d;
}

ReportDashboard MakeDashboard(const Verification& v) {
  return MakeDashboard(v.results(), IsPaperReport(v));
}

}  // namespace obsverify::reports
