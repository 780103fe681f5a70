// How a number is measured: a reference to a study result ("table2/kv1100_ii.ise"), a named
// formula of the project's study code ("poles.zeta" with kp, kv), or an arithmetic expression
// over both (studies/spec/expression.h). Shared by a study's derived rows and by the claims.
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "studies/spec/expression.h"
#include "studies/spec/formulas.h"

namespace obsverify {

struct Measure {
  enum class Kind { kNone, kReference, kFormula, kExpression };
  Kind kind = Kind::kNone;
  std::string text;  // the reference, the formula name or the expression
  FormulaArgs args;  // kFormula only

  bool empty() const { return kind == Kind::kNone; }
  // Human-readable form for reports: "[table2/kv1100_ii.ise]", "poles.zeta(kp=1600, kv=1100)".
  std::string Describe() const;
};

// A reference "study/row" or "study/run.metric" in its parts: the study, the rest after the
// '/' (a derived row's id), and that rest split at its first '.' into the run and the metric
// (empty without a '.'; "isc.median" is one metric). The one parser of references.
struct StudyReference {
  std::string_view study, row, run, metric;
};
// nullopt when `text` has no '/'. The parts view `text`.
std::optional<StudyReference> ParseStudyReference(std::string_view text);

// Syntax and names only; references are resolved when evaluated.
bool CheckMeasure(const Measure& m, std::string* error);

std::optional<double> EvaluateMeasure(const Measure& m, const ReferenceResolver& resolve,
                                      std::string* error);

}  // namespace obsverify
