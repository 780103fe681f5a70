#include "studies/spec/measure.h"

#include <fmt/format.h>

#include "studies/spec/user_text.h"

namespace obsverify {

std::string Measure::Describe() const {
  switch (kind) {
    case Kind::kReference:
      return "[" + text + "]";
    case Kind::kFormula: {
      std::string s = text + "(";
      bool first = true;
      for (const auto& [k, v] : args) {
        s += fmt::format("{}{}={:g}", first ? "" : ", ", k, v);
        first = false;
      }
      return s + ")";
    }
    case Kind::kExpression:
      return text;
    case Kind::kNone:
      break;
  }
  return "";
}

std::optional<StudyReference> ParseStudyReference(std::string_view text) {
  const auto slash = text.find('/');
  if (slash == std::string_view::npos) return std::nullopt;
  StudyReference r;
  r.study = text.substr(0, slash);
  r.row = text.substr(slash + 1);
  const auto dot = r.row.find('.');
  r.run = r.row.substr(0, dot);
  if (dot != std::string_view::npos) r.metric = r.row.substr(dot + 1);
  return r;
}

bool CheckMeasure(const Measure& m, std::string* error) {
  switch (m.kind) {
    case Measure::Kind::kReference:
      if (!ParseStudyReference(m.text)) {
        if (error)
          *error = "reference '" + EchoText(m.text) + "' is not 'study/row' or 'study/run.metric'";
        return false;
      }
      return true;
    case Measure::Kind::kFormula:
      return CheckFormula(m.text, m.args, error);
    case Measure::Kind::kExpression:
      return CheckExpression(m.text, nullptr, error);
    case Measure::Kind::kNone:
      break;
  }
  return true;
}

std::optional<double> EvaluateMeasure(const Measure& m, const ReferenceResolver& resolve,
                                      std::string* error) {
  switch (m.kind) {
    case Measure::Kind::kReference:
      return resolve({ExpressionReference::Kind::kMeasured, m.text}, error);
    case Measure::Kind::kFormula:
      return EvaluateFormula(m.text, m.args, error);
    case Measure::Kind::kExpression:
      return EvaluateExpression(m.text, resolve, error);
    case Measure::Kind::kNone:
      break;
  }
  if (error) *error = "nothing to measure";
  return std::nullopt;
}

}  // namespace obsverify
