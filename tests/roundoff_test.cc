// The round-off classification and the verdicts built on it (studies/roundoff.h,
// verify/verdict.h), on hand-made ensembles whose modes are known by construction.
#include "studies/roundoff.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "verify/verdict.h"

namespace obsverify {
namespace {

PublishedValue P(const char* text) { return *ParsePublished(text, nullptr); }

TEST(AnalyseFigure, TightEnsembleAroundTheExactRunIsRobust) {
  const std::vector<double> v{1.0, 1.0 + 1e-9, 1.0 - 1e-9, 1.0 + 2e-9};
  const FigureAnalysis a = AnalyseFigure(1.0, v);
  EXPECT_EQ(a.cls, RoundoffClass::kRobust);
  ASSERT_EQ(a.modes.size(), 1u);
  EXPECT_EQ(a.modes[0].count, 4);
  EXPECT_EQ(a.exact_mode, 0);
}

TEST(AnalyseFigure, ExactRunAwayFromATightEnsembleIsSingular) {
  // The b.l. Panel A shape: exact 2139 on the invariant, members near 2081.
  const std::vector<double> v{2080.0, 2081.0, 2081.8, 2080.5};
  const FigureAnalysis a = AnalyseFigure(2139.0, v);
  EXPECT_EQ(a.cls, RoundoffClass::kSingular);
  EXPECT_EQ(a.exact_mode, -1);
  ASSERT_TRUE(a.Generic());
  EXPECT_DOUBLE_EQ(*a.Generic(), 0.5 * (2080.5 + 2081.0));
}

TEST(AnalyseFigure, TwoClustersAreTwoModesWithTheirFractions) {
  // 3 of 4 near 9535, one at 3650: a gap far above 1% of the median.
  const std::vector<double> v{9530.0, 3650.5, 9541.0, 9535.0};
  const FigureAnalysis a = AnalyseFigure(2139.0, v);
  EXPECT_EQ(a.cls, RoundoffClass::kMultimodal);
  ASSERT_EQ(a.modes.size(), 2u);
  EXPECT_EQ(a.modes[0].count, 1);
  EXPECT_DOUBLE_EQ(a.modes[0].fraction, 0.25);
  EXPECT_EQ(a.modes[1].count, 3);
  EXPECT_EQ(a.majority_mode, 1);
  EXPECT_EQ(a.exact_mode, -1);
}

TEST(AnalyseFigure, WideUnimodalSpreadIsChaoticAndFailedMembersAreCounted) {
  // 5964..6009 in steps of 5: every gap (5) is below 1% of 6000, the range (45) above 0.1%.
  std::vector<double> v;
  for (double x = 5964; x <= 6009; x += 5) v.push_back(x);
  v.push_back(std::numeric_limits<double>::quiet_NaN());
  const FigureAnalysis a = AnalyseFigure(5990.0, v);
  EXPECT_EQ(a.cls, RoundoffClass::kChaotic);
  EXPECT_EQ(a.failed, 1);
  EXPECT_EQ(a.modes.size(), 1u);
}

TEST(JudgeWithEnsemble, SingularExactRunWithMatchingGenericValueIsReproducedGeneric) {
  const FigureAnalysis a = AnalyseFigure(2139.0, std::vector<double>{2080.0, 2081.0, 2081.8});
  const Judgement j = JudgeWithEnsemble(P("2082"), {}, 2139.0, a);
  EXPECT_EQ(j.verdict, Verdict::kReproducedGeneric);
  EXPECT_DOUBLE_EQ(*j.measured, 2081.0);
  EXPECT_DOUBLE_EQ(*j.exact, 2139.0);
}

TEST(JudgeWithEnsemble, PublishedValueInAMinorityModeIsARealisation) {
  const FigureAnalysis a =
      AnalyseFigure(2139.0, std::vector<double>{9530.0, 3650.5, 9541.0, 9535.0});
  const Judgement j = JudgeWithEnsemble(P("3651"), {}, 2139.0, a);
  EXPECT_EQ(j.verdict, Verdict::kRealisation);
  EXPECT_DOUBLE_EQ(j.mode_fraction, 0.25);
  // Neither the exact run nor any mode holds 5000.
  EXPECT_EQ(JudgeWithEnsemble(P("5000"), {}, 2139.0, a).verdict, Verdict::kDiffers);
}

TEST(JudgeWithEnsemble, ExactMatchStaysReproducedWhateverTheEnsemble) {
  const FigureAnalysis a = AnalyseFigure(2139.0, std::vector<double>{2080.0, 2081.0});
  EXPECT_EQ(JudgeWithEnsemble(P("2140"), {}, 2139.0, a).verdict, Verdict::kReproduced);
}

TEST(AgreeingDigits, CountsTheSignificantDigitsOfThePrintedNumber) {
  // -1.4565 against a printed -1.455: within 1%, but the last digit is off.
  const auto d = AgreeingDigits(P("-1.455"), -1.4565);
  ASSERT_TRUE(d);
  EXPECT_EQ(d->printed, 4);
  EXPECT_EQ(d->agreeing, 3);
  EXPECT_EQ(AgreeingDigits(P("2082"), 2081.5)->agreeing, 4);
  EXPECT_EQ(AgreeingDigits(P("0.02988"), 0.029878)->agreeing, 4);
  EXPECT_EQ(AgreeingDigits(P("0.02988"), 0.0391)->agreeing, 0);
}

}  // namespace
}  // namespace obsverify
