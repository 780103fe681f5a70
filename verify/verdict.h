// The tolerance rule and the verdict of one published number against one measured number.
//
// Default tolerance: the larger of 1% of the published value and one unit in its last
// printed digit, so "0.00690" allows 6.9e-5 and "2285" allows 22.85. A claim may set another
// tolerance only with a written reason (verify/claim.h).
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "studies/roundoff.h"
#include "studies/spec/published_value.h"

namespace obsverify {

struct Tolerance {
  enum class Kind { kDefault, kRelative, kAbsolute };
  Kind kind = Kind::kDefault;
  double value = 0;  // kRelative: fraction (0.02 = 2%); kAbsolute: in the quantity's unit
  std::string reason;
  std::string Describe() const;
};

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
std::string_view VerdictName(Verdict v);  // "reproduced", "reproduced-generic", ...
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
  double mode_fraction = 0;                // kRealisation: the fraction of the matching mode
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
