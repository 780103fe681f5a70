// The tolerance rule and the verdict of one published number against one measured number.
//
// Default tolerance: one unit in the last printed digit, so "0.00690" allows 1e-5 and "2285"
// allows 1: the digits the paper prints are the precision it claims. A claim may set a relative
// or absolute tolerance only when its number is by nature less precise than its digits (a
// seed average, a value read off a plot, a hardware measurement, or a "roughly" in the text),
// with that kind and a written reason (verify/claim.h, docs/study_format.md "Claims").
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "models/enum_names.h"
#include "studies/roundoff.h"
#include "studies/spec/published_value.h"

namespace obsverify {

struct Tolerance {
  enum class Kind { kDefault, kRelative, kAbsolute };
  // Why a number may be judged more loosely than its digits (the claim's `tolerance_kind`).
  enum class Category { kNone, kSeedAverage, kReadOffPlot, kHardware, kWording };
  Kind kind = Kind::kDefault;
  Category category = Category::kNone;  // kNone exactly when kind is kDefault
  double value = 0;  // kRelative: fraction (0.02 = 2%); kAbsolute: in the quantity's unit
  std::string reason;
  std::string Describe() const;  // "last digit", "5% (wording)"
};

// kNone is left out: it names no claim's tolerance_kind and reads back as "none".
inline constexpr EnumNames<Tolerance::Category, 4> kToleranceCategoryNames{{
    {Tolerance::Category::kSeedAverage, "seed-average"},
    {Tolerance::Category::kReadOffPlot, "read-off-plot"},
    {Tolerance::Category::kHardware, "hardware"},
    {Tolerance::Category::kWording, "wording"},
}};
static_assert(NamesAreUnique(kToleranceCategoryNames));
// A name of kToleranceCategoryNames; nullopt for anything else.
std::optional<Tolerance::Category> ParseToleranceCategory(std::string_view name);
std::string_view ToleranceCategoryName(Tolerance::Category c);

// Published values are decimal literals and our values doubles: a deviation of exactly one unit
// ("0.02986" against 0.02985) may come out a few ulps above the unit. The comparison allows this
// much of the allowed deviation on top, far below any printed digit.
inline constexpr double kRepresentationSlack = 1e-9;

// Parses "2%", "0.5%" (relative) or a plain number (absolute); nullopt on anything else.
std::optional<Tolerance> ParseTolerance(std::string_view text, std::string* error);

// The allowed |measured - published| for a kValue published number.
double AllowedDeviation(const PublishedValue& published, const Tolerance& tolerance);

// The verdict vocabulary (docs/model.md §4).
enum class Verdict {
  kReproduced,         // the exact run matches
  kReproducedGeneric,  // the exact run is singular; the value that survives perturbation matches
  kRealisation,        // the published value is one mode of a multimodal ensemble, or lies in a
                       // chaotic spread, but not the exact run's value
  kDiffers,
  kNotCheckable,
};
inline constexpr EnumNames<Verdict, 5> kVerdictNames{{
    {Verdict::kReproduced, "reproduced"},
    {Verdict::kReproducedGeneric, "reproduced-generic"},
    {Verdict::kRealisation, "realisation"},
    {Verdict::kDiffers, "differs"},
    {Verdict::kNotCheckable, "not-checkable"},
}};
static_assert(NamesAreUnique(kVerdictNames));
std::string_view VerdictName(Verdict v);
std::optional<Verdict> ParseVerdict(std::string_view name);

struct Judgement {
  Verdict verdict = Verdict::kNotCheckable;
  std::optional<double> measured;        // the value judged (the exact run, or the generic value or
                                         // the mode for reproduced-generic / realisation)
  std::optional<double> exact;           // the exact run's value
  std::optional<double> ratio;           // measured / published (kValue, published != 0)
  std::optional<double> deviation;       // measured - published (kValue)
  double allowed = 0;                    // tolerance applied (kValue)
  std::optional<DigitAgreement> digits;  // kValue
  std::optional<FigureAnalysis> roundoff;  // the figure over its round-off ensemble
  // kReproducedGeneric / kRealisation: the matching mode's share of the ensemble, as a count of
  // the generic members (mode_members of generic_members) and as a fraction.
  double mode_fraction = 0;
  int mode_members = 0, generic_members = 0;
};

// Not checkable when nothing was measured; otherwise reproduced when within the tolerance
// (kValue), below / above the bound (kBelow / kAbove) or inside the range (kRange).
Judgement Judge(const PublishedValue& published, const Tolerance& tolerance,
                std::optional<double> measured);

// The same, against the exact run and its round-off ensemble (`analysis` of the figure over
// the members): reproduced when the exact run matches; reproduced-generic when the exact run
// lies outside every mode and the majority mode matches; realisation when the published value
// lies in another mode or inside a chaotic spread; differs otherwise.
Judgement JudgeWithEnsemble(const PublishedValue& published, const Tolerance& tolerance,
                            std::optional<double> exact, const FigureAnalysis& analysis);

}  // namespace obsverify
