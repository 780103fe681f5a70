// The report's navigation data: the section a claim is filed under, the links between the claims
// table and the study sections, the "claim" column of the study tables, and the verdict
// dashboard with its findings generated from the claims.
#include "reports/dashboard.h"

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <deque>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "reports/claim_links.h"
#include "reports/report_document.h"
#include "reports/report_sections.h"
#include "verify/verifier.h"

namespace obsverify::reports {
namespace {

namespace fs = std::filesystem;

// --- the section a claim is filed under -------------------------------------------------

TEST(ClaimSection, ThePapersClaimsAreFiledUnderTheirFirstTableSectionOrFigure) {
  const std::pair<const char*, const char*> cases[] = {
      {"Table 6 Panel C (internal)", "Table 6"},
      {"Section 9.2", "Section 9"},
      {"Section 3, eq. (isenom)", "Section 3"},
      {"Table 6 vs Tables 2, 3 (internal)", "Table 6"},
      {"Figure 2 caption / Section 9.4", "Figure 2"},
      {"Conclusions", "Conclusions"},
      {"Tables 3 and 5 over a grid of gains", "Table 3"},
      {"obsverify: discretisation study", "obsverify: discretisation study"},
      {"Relay model (ours)", "Relay model"},
      {"Subtable 4", "Subtable 4"},  // "Table" inside a word is no table
  };
  for (const auto& [where, section] : cases) EXPECT_EQ(ClaimSection(where, true), section) << where;
}

TEST(ClaimSection, AProjectsClaimsAreFiledUnderTheirWhereUpToAParenthesis) {
  EXPECT_EQ(ClaimSection("Cart, Table 1", false), "Cart, Table 1");
  EXPECT_EQ(ClaimSection("Table 6 Panel C (internal)", false), "Table 6 Panel C");
  EXPECT_EQ(ClaimSection("Figure 2", false), "Figure 2");
}

TEST(WhereSections, ListsEveryLocationAStudyNames) {
  EXPECT_EQ(WhereSections("Tables 7 and 8", true),
            (std::vector<std::string>{"Table 7", "Table 8"}));
  EXPECT_EQ(WhereSections("Table 6 vs Tables 1, 2, 3", true),
            (std::vector<std::string>{"Table 6", "Table 1", "Table 2", "Table 3"}));
  EXPECT_EQ(WhereSections("Section 7 over a grid of (h, L)", true),
            (std::vector<std::string>{"Section 7"}));
  EXPECT_EQ(WhereSections("Tables 7 and 8", false), (std::vector<std::string>{"Tables 7 and 8"}));
}

// --- the links between the claims and the study sections --------------------------------

Claim MakeClaim(const std::string& id, const std::string& where, Measure::Kind kind,
                const std::string& text) {
  Claim c;
  c.id = id;
  c.where = where;
  c.quantity = "q of " + id;
  std::string error;
  c.published = *ParsePublished("1.0", &error);
  c.measure.kind = kind;
  c.measure.text = text;
  return c;
}

const std::vector<StudyAnchor> kSections = {{"poles", "Section 3", "poles"},
                                            {"table3", "Table 3", "table3"},
                                            {"departure", "Tables 3 and 6", "departure"},
                                            {"rig", "Tables 7 and 8", "rig-2"}};

TEST(ClaimBackLink, FollowsTheFirstStudyTheMeasureReads) {
  using K = Measure::Kind;
  EXPECT_EQ(
      ClaimBackLink(MakeClaim("a", "Table 1", K::kReference, "table3/bl.ise"), kSections, true),
      "#table3");
  EXPECT_EQ(ClaimBackLink(MakeClaim("b", "Table 1", K::kExpression,
                                    "{table3/x.ise} / [departure/y.isc] + [poles/z]"),
                          kSections, true),
            "#departure");
  // Published values only: the study of the first {..} reference to a study.
  EXPECT_EQ(ClaimBackLink(MakeClaim("c", "Table 1", K::kExpression, "{t7.ii} / {poles/p1}"),
                          kSections, true),
            "#poles");
  // A study without a section of its own: the claim's section decides.
  EXPECT_EQ(ClaimBackLink(MakeClaim("d", "Section 3.1", K::kReference, "maps/x"), kSections, true),
            "#poles");
}

TEST(ClaimBackLink, WithoutAStudyFallsBackToTheStudyOfTheClaimsSection) {
  using K = Measure::Kind;
  // The study whose where starts with the section wins over one that only names it.
  EXPECT_EQ(
      ClaimBackLink(MakeClaim("e", "Table 3 / Table 5", K::kFormula, "poles.p1"), kSections, true),
      "#table3");
  EXPECT_EQ(
      ClaimBackLink(MakeClaim("f", "Table 6 Panel B", K::kFormula, "poles.zeta"), kSections, true),
      "#departure");
  // The anchor the document gave the heading, not the study id.
  EXPECT_EQ(ClaimBackLink(MakeClaim("g", "Table 8", K::kNone, ""), kSections, true), "#rig-2");
  EXPECT_EQ(ClaimBackLink(MakeClaim("h", "Figure 1 caption", K::kNone, ""), kSections, true), "");
  EXPECT_EQ(ClaimBackLink(MakeClaim("i", "Section 6", K::kExpression, "{t7.ii} / {t7.sta}"),
                          kSections, true),
            "");
}

TEST(ClaimCell, JoinsTheIdsOfTheClaimsOnAReferenceAndLinksTheFirst) {
  using K = Measure::Kind;
  const std::vector<Claim> claims = {MakeClaim("x1", "T", K::kReference, "s/run.ise"),
                                     MakeClaim("x2", "T", K::kExpression, "[s/run.ise]"),
                                     MakeClaim("x3", "T", K::kReference, "s/run.ise"),
                                     MakeClaim("x4", "T", K::kReference, "s/derived")};
  const ClaimsByReference index = IndexClaims(claims);
  const ClaimCell run = ClaimCellOf(index, "s/run.ise");
  EXPECT_EQ(run.text, "x1, x3");
  EXPECT_EQ(run.href, "#claim-x1");
  EXPECT_EQ(ClaimCellOf(index, "s/derived").href, "#claim-x4");
  EXPECT_EQ(ClaimCellOf(index, "s/run.isc").text, "");
  EXPECT_EQ(ClaimCellOf(index, "s/run.isc").href, "");
}

// --- the dashboard ----------------------------------------------------------------------

TEST(FirstSentence, StopsAtTheFirstSentenceOrNoteAndCutsAtAWord) {
  EXPECT_EQ(FirstSentence("One 1.5 thing that is surely long enough to stand. Two."),
            "One 1.5 thing that is surely long enough to stand.");
  // A short first sentence takes the next one along.
  EXPECT_EQ(FirstSentence("Uses ours. The observer is not published. More."),
            "Uses ours. The observer is not published.");
  EXPECT_EQ(FirstSentence("first part | second. part"), "first part");
  const std::string long_text(50, 'a');
  EXPECT_EQ(FirstSentence(long_text + " " + long_text, 60), long_text + "...");
  EXPECT_LE(FirstSentence(std::string(500, 'b'), 200).size(), 200u);
}

// Synthetic claims and results: the claims live in a deque so the results' pointers stay.
struct Results {
  std::deque<Claim> claims;
  std::deque<ExplainGroup> groups;
  std::vector<ClaimResult> results;

  ClaimResult& Add(const std::string& id, const std::string& where, Expectation expect,
                   Verdict verdict, double ratio = 0, const std::string& reason = "") {
    Claim& c = claims.emplace_back(MakeClaim(id, where, Measure::Kind::kReference, "s/" + id));
    c.expect = expect;
    c.reason = reason;
    ClaimResult& r = results.emplace_back();
    r.claim = &c;
    r.judgement.verdict = verdict;
    r.judgement.measured = ratio > 0 ? std::optional<double>(ratio) : std::nullopt;
    if (ratio > 0) r.judgement.ratio = ratio;
    r.note = reason;
    return r;
  }
  // n claims expected to differ for `reason`.
  void Differ(const std::string& prefix, int n, const std::string& reason,
              const std::string& where = "Table 2") {
    for (int i = 0; i < n; ++i)
      Add(fmt::format("{}{}", prefix, i), where, Expectation::kDiffer, Verdict::kDiffers, 2,
          reason);
  }
};

std::vector<std::string> Titles(const ReportDashboard& d) {
  std::vector<std::string> out;
  for (const Finding& f : d.findings) out.push_back(f.title);
  return out;
}

// Every evidence link is a claim row that exists or a filter of the claims table.
void ExpectLinksResolve(const ReportDashboard& d, const std::vector<ClaimResult>& results) {
  std::set<std::string> rows;
  for (const ClaimResult& r : results) rows.insert("#claim-" + r.claim->id);
  for (const DashboardPart& p : d.parts) EXPECT_EQ(p.href.rfind("?verdict=", 0), 0u) << p.href;
  for (const Finding& f : d.findings) {
    EXPECT_FALSE(f.links.empty()) << f.title;
    EXPECT_FALSE(f.text.empty()) << f.title;
    EXPECT_LE(f.text.size(), 2 * kFindingChars) << f.title;
    for (const DashboardLink& l : f.links) {
      if (l.href.starts_with("?"))
        EXPECT_TRUE(l.href.ends_with("#claims")) << l.href;
      else
        EXPECT_TRUE(rows.contains(l.href)) << f.title << ": " << l.href;
    }
  }
}

TEST(Dashboard, ThePartsFollowTheVerdictOrderAndOmitZeroCounts) {
  Results s;
  s.Add("nc", "Table 7", Expectation::kNotCheckable, Verdict::kNotCheckable, 0, "no logs");
  s.Add("ok1", "Table 1", Expectation::kReproduce, Verdict::kReproduced, 1);
  s.Add("ok2", "Table 1", Expectation::kReproduce, Verdict::kReproduced, 1);
  s.Add("bad", "Table 1", Expectation::kDiffer, Verdict::kDiffers, 3, "ours");
  const ReportDashboard d = MakeDashboard(s.results, true);
  ASSERT_EQ(d.parts.size(), 3u);
  EXPECT_EQ(d.parts[0].label, "reproduced");
  EXPECT_EQ(d.parts[0].count, 2);
  EXPECT_EQ(d.parts[0].css_class, "ok");
  EXPECT_EQ(d.parts[0].href, "?verdict=reproduced#claims");
  EXPECT_EQ(d.parts[1].label, "differs");
  EXPECT_EQ(d.parts[1].css_class, "bad");
  EXPECT_EQ(d.parts[2].label, "not-checkable");
  EXPECT_EQ(d.parts[2].css_class, "na");
  EXPECT_EQ(d.parts[2].href, "?verdict=not-checkable#claims");
  ExpectLinksResolve(d, s.results);
}

TEST(Dashboard, UnexpectedVerdictsMakeOneFindingPerSectionWorstFirst) {
  Results s;
  s.Add("t3.a", "Table 3", Expectation::kReproduce, Verdict::kDiffers, 1.1);
  s.Add("t6.a", "Table 6 Panel A", Expectation::kReproduce, Verdict::kDiffers, 1.5);
  s.Add("t6.c", "Table 6 Panel C (internal)", Expectation::kReproduce, Verdict::kDiffers, 17.1);
  s.Add("t6.ok", "Table 6 Panel C", Expectation::kReproduce, Verdict::kReproduced, 1);
  s.Add("s2", "Section 2.3", Expectation::kReproduce, Verdict::kDiffers);
  const ReportDashboard d = MakeDashboard(s.results, true);
  ASSERT_GE(d.findings.size(), 3u);
  EXPECT_EQ(d.findings[0].title,
            "Table 6: 2 published numbers differ although they should reproduce (worst x17.1, "
            "t6.c)");
  EXPECT_EQ(d.findings[0].text, "t6.c: q of t6.c, paper 1.0, ours 17.1.");
  ASSERT_EQ(d.findings[0].links.size(), 3u);
  EXPECT_EQ(d.findings[0].links[0].href, "#claim-t6.c");
  EXPECT_EQ(d.findings[0].links[1].href, "#claim-t6.a");
  EXPECT_EQ(d.findings[0].links[2].text, "all 2 (Table 6, unexpected)");
  EXPECT_EQ(d.findings[0].links[2].href, "?section=Table%206&expected=unexpected#claims");
  EXPECT_EQ(d.findings[1].title,
            "Table 3: 1 published number differs although it should reproduce (worst x1.1, t3.a)");
  EXPECT_EQ(d.findings[2].title,
            "Section 2: 1 published number differs although it should reproduce (s2)");
  ExpectLinksResolve(d, s.results);
}

TEST(Dashboard, ExpectedDifferencesSharingAReasonAreOneFindingTheRestAnother) {
  Results s;
  s.Differ("small", 3, "Another reason, long enough to stand. With detail.", "Section 4");
  s.Differ("big", 8, "Our observer is not theirs, as said before. More text.");
  s.Add("own1", "Table 1", Expectation::kDiffer, Verdict::kDiffers, 1.01, "A misprint.");
  s.Add("own2", "Table 1", Expectation::kDiffer, Verdict::kDiffers, 1.5, "Quoted twice.");
  s.Add("pair1", "Table 1", Expectation::kDiffer, Verdict::kDiffers, 1.2, "Pair.");
  s.Add("pair2", "Table 1", Expectation::kDiffer, Verdict::kDiffers, 1.3, "Pair.");
  const ReportDashboard d = MakeDashboard(s.results, true);
  const std::vector<std::string> titles = Titles(d);
  ASSERT_GE(titles.size(), 3u);
  EXPECT_EQ(titles[0], "8 published numbers differ, as expected, for one reason (Table 2)");
  EXPECT_EQ(d.findings[0].text, "Our observer is not theirs, as said before.");
  EXPECT_EQ(d.findings[0].links.size(), kFindingLinks + 1);
  EXPECT_EQ(d.findings[0].links.back().text, "all 15 (differs, expected)");
  EXPECT_EQ(d.findings[0].links.back().href, "?verdict=differs&expected=expected#claims");
  EXPECT_EQ(titles[1], "3 published numbers differ, as expected, for one reason (Section 4)");
  EXPECT_EQ(titles[2], "4 other published numbers differ, as expected, for 3 reasons");
  EXPECT_EQ(d.findings[2].text, "own2: Quoted twice.");  // the worst first
  ExpectLinksResolve(d, s.results);
}

TEST(Dashboard, RoundoffVerdictsAndEachExplainGroupAreFindings) {
  Results s;
  s.Add("r1", "Table 1", Expectation::kRealisation, Verdict::kRealisation, 1,
        "The printed value is one mode of the ensemble. Of two.");
  s.Add("r2", "Table 1", Expectation::kRealisation, Verdict::kRealisation, 1);
  s.Add("g1", "Table 3", Expectation::kReproduceGeneric, Verdict::kReproducedGeneric, 1,
        "The exact run sits on the invariant.");
  ExplainGroup& eg = s.groups.emplace_back();
  eg.id = "panel_1ms";
  eg.claims = {"r2", "g1"};
  eg.error = "runs differ in h";
  s.results[1].group = &eg;
  s.results[2].group = &eg;
  const ReportDashboard d = MakeDashboard(s.results, true);
  const std::vector<std::string> titles = Titles(d);
  ASSERT_GE(titles.size(), 3u);
  EXPECT_EQ(titles[0],
            "2 published numbers are one realisation of round-off, not the exact run's value");
  EXPECT_EQ(d.findings[0].text, "r1: The printed value is one mode of the ensemble.");
  EXPECT_EQ(d.findings[0].links.back().href, "?verdict=realisation#claims");
  EXPECT_EQ(titles[1],
            "1 published number matches the value that survives round-off, not the exact run's");
  EXPECT_EQ(d.findings[1].links.back().href, "?verdict=reproduced-generic#claims");
  EXPECT_EQ(titles[2], "2 published numbers of group panel_1ms: not searched");
  EXPECT_EQ(d.findings[2].text, "departure (group panel_1ms): not searched: runs differ in h");
  ASSERT_EQ(d.findings[2].links.size(), 2u);
  EXPECT_EQ(d.findings[2].links[0].href, "#claim-r2");
  ExpectLinksResolve(d, s.results);
}

TEST(Dashboard, TheLargestGroupOfUncheckableClaimsIsAFinding) {
  Results s;
  for (int i = 0; i < 2; ++i)
    s.Add(fmt::format("id{}", i), "Section 9.2", Expectation::kNotCheckable, Verdict::kNotCheckable,
          0, "Identification from logs.");
  for (int i = 0; i < 4; ++i)
    s.Add(fmt::format("hw{}", i), i < 2 ? "Table 7" : "Figure 1 caption",
          Expectation::kNotCheckable, Verdict::kNotCheckable, 0,
          "A hardware measurement on their own rig, not ours. Needs logs.");
  const ReportDashboard d = MakeDashboard(s.results, true);
  ASSERT_FALSE(d.findings.empty());
  EXPECT_EQ(d.findings[0].title, "4 published numbers cannot be checked here (Table 7, Figure 1)");
  EXPECT_EQ(d.findings[0].text, "A hardware measurement on their own rig, not ours.");
  EXPECT_EQ(d.findings[0].links.back().text, "all 6 (not-checkable)");
  ExpectLinksResolve(d, s.results);
}

// Twelve sections of unexpected verdicts and the other rules: more than ten findings, so the
// sections with the fewest claims (the later on ties) join one finding and every claim is still
// counted.
TEST(Dashboard, AtMostTenFindingsTheSmallestSectionsMerged) {
  Results s;
  for (int t = 1; t <= 12; ++t)
    s.Add(fmt::format("u{}", t), fmt::format("Table {}", t), Expectation::kReproduce,
          Verdict::kDiffers, 1 + t);
  s.Differ("a", 9, "Reason A.");
  s.Differ("b", 4, "Reason B.");
  s.Differ("c", 3, "Reason C.");
  s.Add("r", "Table 1", Expectation::kRealisation, Verdict::kRealisation, 1, "Mode.");
  s.Add("g", "Table 1", Expectation::kReproduceGeneric, Verdict::kReproducedGeneric, 1, "Gen.");
  s.Add("n", "Table 8", Expectation::kNotCheckable, Verdict::kNotCheckable, 0, "Logs.");
  const ReportDashboard d = MakeDashboard(s.results, true);
  const std::vector<std::string> titles = Titles(d);
  ASSERT_EQ(titles.size(), kMaxFindings) << ::testing::PrintToString(titles);
  EXPECT_EQ(titles[0].rfind("Table 12: 1 published number differs", 0), 0u) << titles[0];
  EXPECT_EQ(titles[1].rfind("Table 11: ", 0), 0u) << titles[1];
  EXPECT_EQ(titles[2].rfind("Table 10: ", 0), 0u) << titles[2];
  EXPECT_EQ(titles[3],
            "9 more published numbers differ although they should reproduce (Table 1, Table 2, "
            "Table 3 and 6 more)");
  EXPECT_EQ(d.findings[3].links.back().text, "all 12 (unexpected)");
  EXPECT_EQ(titles[4], "9 published numbers differ, as expected, for one reason (Table 2)");
  EXPECT_EQ(titles[5], "4 published numbers differ, as expected, for one reason (Table 2)");
  EXPECT_EQ(titles[6], "3 published numbers differ, as expected, for one reason (Table 2)");
  EXPECT_EQ(titles[7],
            "1 published number is one realisation of round-off, not the exact run's value");
  EXPECT_EQ(titles[9], "1 published number cannot be checked here (Table 8)");
  ExpectLinksResolve(d, s.results);
}

// Fewer sections: the smallest shared reasons join the other differences, and an explain group,
// smaller still, is left out.
TEST(Dashboard, AtMostTenFindingsTheSmallestReasonsMerged) {
  Results s;
  for (int t = 10; t < 15; ++t)
    for (int k = 0; k < 5; ++k)
      s.Add(fmt::format("u{}.{}", t, k), fmt::format("Table {}", t), Expectation::kReproduce,
            Verdict::kDiffers, t);
  s.Differ("a", 9, "Reason A.");
  s.Differ("b", 4, "Reason B.");
  s.Differ("c", 3, "Reason C.");
  s.Add("r", "Table 1", Expectation::kRealisation, Verdict::kRealisation, 1, "Mode.");
  s.Add("g", "Table 1", Expectation::kReproduceGeneric, Verdict::kReproducedGeneric, 1, "Gen.");
  s.Add("n", "Table 8", Expectation::kNotCheckable, Verdict::kNotCheckable, 0, "Logs.");
  ExplainGroup& eg = s.groups.emplace_back();
  eg.id = "small";
  eg.error = "not searched here";
  s.results[s.results.size() - 2].group = &eg;
  s.results[s.results.size() - 3].group = &eg;
  const ReportDashboard d = MakeDashboard(s.results, true);
  const std::vector<std::string> titles = Titles(d);
  ASSERT_EQ(titles.size(), kMaxFindings) << ::testing::PrintToString(titles);
  EXPECT_EQ(titles[4].rfind("Table 10: 5 published numbers differ", 0), 0u) << titles[4];
  EXPECT_EQ(titles[5], "9 published numbers differ, as expected, for one reason (Table 2)");
  EXPECT_EQ(titles[6], "7 other published numbers differ, as expected, for 2 reasons");
  EXPECT_EQ(d.findings[6].text, "b0: Reason B.");
  for (const std::string& t : titles) EXPECT_EQ(t.find("group small"), std::string::npos) << t;
  ExpectLinksResolve(d, s.results);
}

TEST(Dashboard, AProjectWithFewFindingsAlsoHearsWhatReproduced) {
  Results s;
  s.Add("cart.a", "Cart, Table 1", Expectation::kReproduce, Verdict::kReproduced, 1);
  s.Add("cart.b", "Cart, Figure 2", Expectation::kReproduce, Verdict::kReproduced, 1);
  s.Add("cart.c", "Cart, Table 1", Expectation::kDiffer, Verdict::kDiffers, 1.001,
        "Misprinted on purpose: six units off.");
  const ReportDashboard d = MakeDashboard(s.results, false);
  ASSERT_EQ(d.findings.size(), 2u);
  EXPECT_EQ(Titles(d), (std::vector<std::string>{
                           "1 published number differs, as expected, for a reason of its own",
                           "2 of 3 published numbers reproduce (Cart, Table 1; Cart, Figure 2)"}));
  EXPECT_EQ(d.findings[0].text, "cart.c: Misprinted on purpose: six units off.");
  EXPECT_EQ(d.findings[1].links.back().href, "?verdict=reproduced#claims");
  ExpectLinksResolve(d, s.results);
}

TEST(Dashboard, NoClaimsNoPartsNoFindings) {
  const ReportDashboard d = MakeDashboard(std::vector<ClaimResult>{}, true);
  EXPECT_TRUE(d.parts.empty());
  EXPECT_TRUE(d.findings.empty());
}

// --- the document: ids, the claim column, the claims table, the dashboard -----------------

fs::path TempDir() {
  const auto* info = testing::UnitTest::GetInstance()->current_test_info();
  const fs::path dir =
      fs::temp_directory_path() /
      ("obsverify_dashboard_test_" + std::string(info->name()) + "_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir / "studies");
  return dir;
}

// Two small studies, one named like the Summary heading's anchor and with a spectrum, and claims
// on a run's metric (twice), a derived row, a formula, an expression, a spectrum band and
// another claim's published value.
constexpr const char* kMiniStudy = R"([study]
id = "mini"
where = "Table 3"
title = "A small study"
[defaults]
scheme = "sta-bl"
T = 0.1
dt = 1e-3
roundoff = false
[[run]]
id = "a"
published = { ise = "1.0" }
[[run]]
id = "b"
[[derived]]
id = "twice"
label = "twice the ISE of a"
expr = "2 * [mini/a.ise]"
[[derived]]
id = "plain"
label = "the ISE of b"
ref = "mini/b.ise"
)";
constexpr const char* kSummaryStudy = R"([study]
id = "summary"
where = "Section 5"
title = "Another"
[defaults]
scheme = "ii"
T = 1
dt = 1e-3
roundoff = false
[[run]]
id = "c"
[[trace]]
id = "trace_c"
run = "c"
[[spectrum]]
id = "spec"
traces = ["trace_c"]
from = 0.5
bands = [{ name = "low", lo_hz = 0, hi_hz = 5 }]
section = "Figure 9 spectrum"
claims = { trace_c = { low = "c.none" } }
)";
constexpr const char* kMiniClaims = R"toml([[claim]]
id = "c.run"
where = "Table 3 Panel A"
quantity = "ISE of a"
published = "1.0"
ref = "mini/a.ise"
[[claim]]
id = "c.run2"
where = "Table 3"
quantity = "ISE of a, again"
published = "1.0"
ref = "mini/a.ise"
[[claim]]
id = "c.derived"
where = "Table 3"
quantity = "twice the ISE"
published = "5"
ref = "mini/twice"
expect = "differ"
reason = "Ours is not theirs."
[[claim]]
id = "c.formula"
where = "Table 3 (internal)"
quantity = "zeta"
published = "13.7"
formula = "poles.zeta"
args = { kp = 1600, kv = 1100 }
[[claim]]
id = "c.other"
where = "Section 5.1"
quantity = "twice the ISE of c"
published = "7"
expr = "2 * [summary/c.ise]"
expect = "differ"
reason = "Ours is not theirs."
[[claim]]
id = "c.none"
where = "Figure 9"
quantity = "a logged figure"
published = "3"
expect = "not-checkable"
reason = "No logs."
[[claim]]
id = "c.ratio"
where = "Figure 8 (internal)"
quantity = "half the ISE of a as printed"
published = "0.5"
expr = "{c.run} / 2"
)toml";

struct MiniReport {
  fs::path dir;
  std::unique_ptr<Verification> v;
  ReportContext ctx;
};

void BuildMiniReport(MiniReport* m) {
  m->dir = TempDir();
  std::ofstream(m->dir / "studies" / "mini.toml") << kMiniStudy;
  std::ofstream(m->dir / "studies" / "summary.toml") << kSummaryStudy;
  std::ofstream(m->dir / "claims.toml") << kMiniClaims;
  RunnerOptions o;
  o.threads = 1;
  o.figures = true;
  m->v = Verification::Run(m->dir.string(), o);
  m->ctx.verification = m->v.get();
  m->ctx.studies = ReportOrder(m->v->study_set());
  m->ctx.plots_dir = m->dir;
  IntroSection(m->ctx);
  StudySections(m->ctx);
  SpectrumSections(m->ctx);
  ClaimsSection(m->ctx);
}

const ReportBlock* FindBlock(const ReportDocument& doc, ReportBlock::Kind kind,
                             const std::string& text) {
  for (const ReportBlock& b : doc.blocks())
    if (b.kind == kind &&
        (b.kind == ReportBlock::Kind::kTable ? b.table.caption : b.text).starts_with(text))
      return &b;
  return nullptr;
}

std::string LinkOf(const ReportRowMeta& m, int column) {
  for (const auto& [c, href] : m.links)
    if (c == column) return href;
  return "";
}

TEST(ReportNavigation, StudySectionsAreAnchoredByTheStudyId) {
  MiniReport m;
  BuildMiniReport(&m);
  const ReportDocument& doc = m.ctx.doc;
  const ReportBlock* mini = FindBlock(doc, ReportBlock::Kind::kHeading, "Table 3: A small study");
  ASSERT_NE(mini, nullptr);
  EXPECT_EQ(mini->id, "mini");
  // The Summary heading came first; the study's anchor is made unique.
  const ReportBlock* summary = FindBlock(doc, ReportBlock::Kind::kHeading, "Summary");
  ASSERT_NE(summary, nullptr);
  EXPECT_EQ(summary->id, "summary");
  const ReportBlock* other = FindBlock(doc, ReportBlock::Kind::kHeading, "Section 5: Another");
  ASSERT_NE(other, nullptr);
  EXPECT_EQ(other->id, "summary-2");
  const ReportBlock* claims = FindBlock(doc, ReportBlock::Kind::kHeading, "All claims");
  ASSERT_NE(claims, nullptr);
  EXPECT_EQ(claims->id, "claims");
  fs::remove_all(m.dir);
}

TEST(ReportNavigation, TheDashboardSitsUnderTheSummaryBeforeItsParagraph) {
  MiniReport m;
  BuildMiniReport(&m);
  const std::vector<ReportBlock>& blocks = m.ctx.doc.blocks();
  const auto summary = std::find_if(blocks.begin(), blocks.end(), [](const ReportBlock& b) {
    return b.kind == ReportBlock::Kind::kHeading && b.text == "Summary";
  });
  ASSERT_NE(summary, blocks.end());
  ASSERT_LT(summary + 2, blocks.end());
  ASSERT_EQ(summary[1].kind, ReportBlock::Kind::kDashboard);
  EXPECT_EQ(summary[2].kind, ReportBlock::Kind::kParagraph);
  EXPECT_EQ(summary[2].text.rfind("7 claims: ", 0), 0u) << summary[2].text;
  const ReportDashboard& d = summary[1].dashboard;
  int total = 0;
  for (const DashboardPart& p : d.parts) total += p.count;
  EXPECT_EQ(total, 7);
  EXPECT_FALSE(d.findings.empty());
  ExpectLinksResolve(d, m.v->results());
  fs::remove_all(m.dir);
}

TEST(ReportNavigation, StudyTablesNameTheClaimsOnTheirRows) {
  MiniReport m;
  BuildMiniReport(&m);
  const ReportBlock* runs = FindBlock(m.ctx.doc, ReportBlock::Kind::kTable, "Runs (mini.toml)");
  ASSERT_NE(runs, nullptr);
  const ReportTable& t = runs->table;
  ASSERT_GE(t.header.size(), 4u);
  EXPECT_EQ(t.header[2], "claim");
  EXPECT_EQ(t.header[t.verdict_column], "verdict");
  EXPECT_EQ(Csv(t).rfind("run,metric,claim,paper,", 0), 0u) << Csv(t);
  ASSERT_EQ(t.meta.size(), t.rows.size());
  int linked = 0;
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    const bool a_ise = t.rows[i][0] == "a" && t.rows[i][1] == "ise";
    EXPECT_EQ(t.rows[i][2], a_ise ? "c.run, c.run2" : "") << t.rows[i][0] << t.rows[i][1];
    EXPECT_EQ(LinkOf(t.meta[i], 2), a_ise ? "#claim-c.run" : "");
    linked += a_ise;
  }
  EXPECT_EQ(linked, 1);
  const ReportBlock* derived = FindBlock(m.ctx.doc, ReportBlock::Kind::kTable, "Derived");
  ASSERT_NE(derived, nullptr);
  const ReportTable& dt = derived->table;
  EXPECT_EQ(dt.header[1], "claim");
  EXPECT_EQ(dt.header[dt.verdict_column], "verdict");
  ASSERT_EQ(dt.rows.size(), 2u);
  ASSERT_EQ(dt.meta.size(), 2u);
  EXPECT_EQ(dt.rows[0][1], "c.derived");
  EXPECT_EQ(LinkOf(dt.meta[0], 1), "#claim-c.derived");
  EXPECT_EQ(dt.rows[1][1], "");
  EXPECT_EQ(LinkOf(dt.meta[1], 1), "");
  fs::remove_all(m.dir);
}

TEST(ReportNavigation, ClaimRowsCarryTheirAnchorFiltersAndTheLinkBack) {
  MiniReport m;
  BuildMiniReport(&m);
  const ReportBlock* claims = FindBlock(m.ctx.doc, ReportBlock::Kind::kTable, "Every claim");
  ASSERT_NE(claims, nullptr);
  const ReportTable& t = claims->table;
  EXPECT_TRUE(t.filterable);
  ASSERT_EQ(t.rows.size(), 7u);
  ASSERT_EQ(t.meta.size(), 7u);
  const std::map<std::string, std::vector<std::string>> want = {
      // id -> verdict, section, expected, back link
      {"c.run", {"differs", "Table 3", "unexpected", "#mini"}},
      {"c.run2", {"differs", "Table 3", "unexpected", "#mini"}},
      {"c.derived", {"differs", "Table 3", "expected", "#mini"}},
      {"c.formula", {"reproduced", "Table 3", "expected", "#mini"}},
      {"c.other", {"differs", "Section 5", "expected", "#summary-2"}},
      // Named by the spectrum: its section; the claim's own section has no study.
      {"c.none", {"not-checkable", "Figure 9", "expected", "#figure-9-spectrum"}},
      // The published value of another claim: that claim's section.
      {"c.ratio", {"reproduced", "Figure 8", "expected", "#mini"}}};
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    const std::string& id = t.rows[i][0];
    ASSERT_TRUE(want.contains(id)) << id;
    const std::vector<std::string>& w = want.at(id);
    const ReportRowMeta& meta = t.meta[i];
    EXPECT_EQ(meta.id, "claim-" + id);
    using Data = std::vector<std::pair<std::string, std::string>>;
    EXPECT_EQ(meta.data, (Data{{"verdict", w[0]}, {"section", w[1]}, {"expected", w[2]}})) << id;
    EXPECT_EQ(LinkOf(meta, 1), w[3]) << id;
  }
  fs::remove_all(m.dir);
}

// Every in-page link of the document's tables and dashboard names an anchor of the document.
TEST(ReportNavigation, EveryLinkNamesAnAnchorOfTheDocument) {
  MiniReport m;
  BuildMiniReport(&m);
  std::set<std::string> anchors;
  std::vector<std::string> links;
  for (const ReportBlock& b : m.ctx.doc.blocks()) {
    if (!b.id.empty()) anchors.insert("#" + b.id);
    for (const ReportRowMeta& meta : b.table.meta) {
      if (!meta.id.empty()) anchors.insert("#" + meta.id);
      for (const auto& [column, href] : meta.links) links.push_back(href);
    }
    for (const Finding& f : b.dashboard.findings)
      for (const DashboardLink& l : f.links) links.push_back(l.href.substr(l.href.find('#')));
    for (const DashboardPart& p : b.dashboard.parts)
      links.push_back(p.href.substr(p.href.find('#')));
  }
  EXPECT_GE(links.size(), 10u);
  for (const std::string& l : links) EXPECT_TRUE(anchors.contains(l)) << l;
  fs::remove_all(m.dir);
}

}  // namespace
}  // namespace obsverify::reports
