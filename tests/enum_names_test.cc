// The enum name tables: every entry reads back to itself through the public Name/Parse pair,
// and a word outside the table is refused.
#include "models/enum_names.h"

#include <gtest/gtest.h>

#include <string>

#include "models/expression_program.h"
#include "models/loop_config.h"
#include "models/model_enum_names.h"
#include "models/parameter_docs.h"
#include "solvers/simulation_options.h"
#include "studies/map.h"
#include "studies/roundoff.h"
#include "verify/claim.h"
#include "verify/verdict.h"

namespace obsverify {
namespace {

enum class Colour { kRed, kGreen, kBlue, kNone };
constexpr EnumNames<Colour, 3> kColourNames{{
    {Colour::kRed, "red"},
    {Colour::kGreen, "green"},
    {Colour::kBlue, "blue"},
}};

TEST(EnumNames, HelperRoundTripsEveryEntryAndRefusesOthers) {
  for (const auto& [value, name] : kColourNames) {
    EXPECT_EQ(NameOf(kColourNames, value), name);
    EXPECT_EQ(FromName(kColourNames, name), value);
  }
  EXPECT_EQ(NameOf(kColourNames, Colour::kNone, "none"), "none");
  EXPECT_EQ(NameOf(kColourNames, Colour::kNone), "");
  EXPECT_FALSE(FromName(kColourNames, "none"));
  EXPECT_FALSE(FromName(kColourNames, "Red"));
  EXPECT_FALSE(FromName(kColourNames, ""));
  EXPECT_FALSE(FromName(kColourNames, "red "));
  EXPECT_EQ(AlternativesText(kColourNames), "'red', 'green' or 'blue'");
  constexpr EnumNames<Colour, 1> kOne{{{Colour::kRed, "red"}}};
  EXPECT_EQ(AlternativesText(kOne), "'red'");
  constexpr EnumNames<Colour, 2> kTwice{{{Colour::kRed, "red"}, {Colour::kGreen, "red"}}};
  static_assert(NamesAreUnique(kColourNames));
  static_assert(!NamesAreUnique(kTwice));
  static_assert(FromName(kColourNames, "blue") == Colour::kBlue);
}

// Each public pair, over every entry of its table.
template <typename Table, typename NameFn, typename ParseFn>
void ExpectRoundTrip(const Table& table, NameFn name_of, ParseFn parse) {
  for (const auto& [value, name] : table) {
    EXPECT_EQ(name_of(value), name);
    EXPECT_EQ(parse(name), value) << name;
  }
  EXPECT_FALSE(parse("no-such-name"));
  EXPECT_FALSE(parse(""));
}

TEST(EnumNames, PublicPairsRoundTrip) {
  ExpectRoundTrip(kVerdictNames, VerdictName, ParseVerdict);
  ExpectRoundTrip(kToleranceCategoryNames, ToleranceCategoryName, ParseToleranceCategory);
  ExpectRoundTrip(kKickTargetNames, KickTargetName, ParseKickTarget);
  ExpectRoundTrip(kMapPointsNames, MapPointsName, ParseMapPoints);
  ExpectRoundTrip(kMapValueNames, MapValueName, ParseMapValue);
  const auto expectation = [](std::string_view s) { return FromName(kExpectationNames, s); };
  ExpectRoundTrip(kExpectationNames, ExpectationName, expectation);
  const auto realisation = [](std::string_view s) -> std::optional<ExpressionRealisation> {
    ExpressionRealisation r{};
    if (!ParseRealisation(s, &r)) return std::nullopt;
    return r;
  };
  ExpectRoundTrip(kRealisationNames, RealisationName, realisation);
  EXPECT_FALSE(ParseRealisation("plain", nullptr));
  const auto parameter_type = [](std::string_view s) { return FromName(kParameterTypeNames, s); };
  ExpectRoundTrip(kParameterTypeNames, ParameterTypeName, parameter_type);
  const auto roundoff_class = [](std::string_view s) { return FromName(kRoundoffClassNames, s); };
  ExpectRoundTrip(kRoundoffClassNames, RoundoffClassName, roundoff_class);
}

// The values a table leaves out keep the display name they had, and are not accepted.
TEST(EnumNames, LeftOutValuesKeepTheirDisplayName) {
  EXPECT_EQ(ToleranceCategoryName(Tolerance::Category::kNone), "none");
  EXPECT_FALSE(ParseToleranceCategory("none"));
  EXPECT_EQ(KickTargetName(KickTarget::kNone), "none");
  EXPECT_FALSE(ParseKickTarget("none"));
  EXPECT_EQ(RoundoffClassName(RoundoffClass::kNone), "none");
}

// The alternatives in error messages, spelled as before.
TEST(EnumNames, AlternativesKeepTheirWording) {
  EXPECT_EQ(AlternativesText(kToleranceCategoryNames),
            "'seed-average', 'read-off-plot', 'hardware' or 'wording'");
  EXPECT_EQ(AlternativesText(kExpectationNames),
            "'reproduce', 'reproduce-generic', 'realisation', 'differ' or 'not-checkable'");
  EXPECT_EQ(AlternativesText(kKickTargetNames), "'eo', 'x2' or 'xh2'");
  EXPECT_EQ(AlternativesText(kMapValueNames), "'metric', 'ratio' or 'class'");
  EXPECT_EQ(AlternativesText(kMapPointsNames), "'exact', 'ensemble' or 'both'");
}

// The pairs whose tables stay inside their source file, over every enumerator.
TEST(EnumNames, SchemeAndJacobianSourceRoundTrip) {
  for (Scheme s : {Scheme::kIi, Scheme::kStaSign, Scheme::kStaBoundaryLayer, Scheme::kStaImplicit})
    EXPECT_EQ(ParseScheme(SchemeName(s)), s) << SchemeName(s);
  EXPECT_EQ(SchemeName(Scheme::kStaBoundaryLayer), "sta-bl");
  EXPECT_FALSE(ParseScheme("sta"));
  EXPECT_FALSE(ParseScheme(""));
  for (JacobianSource j : {JacobianSource::kAnalytic, JacobianSource::kDifferenceQuotient})
    EXPECT_EQ(ParseJacobianSource(JacobianSourceName(j)), j) << JacobianSourceName(j);
  EXPECT_EQ(JacobianSourceName(JacobianSource::kDifferenceQuotient), "dq");
  EXPECT_FALSE(ParseJacobianSource("numeric"));
}

}  // namespace
}  // namespace obsverify
