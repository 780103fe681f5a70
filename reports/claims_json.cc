#include "reports/claims_json.h"

#include "reports/study_json.h"

namespace obsverify::cli {

nlohmann::json ClaimJson(const ClaimResult& r) {
  const Claim& c = *r.claim;
  const Judgement& j = r.judgement;
  auto opt = [](const std::optional<double>& x) { return x ? NumberOrNull(*x) : nlohmann::json(); };
  return {{"id", c.id},
          {"where", c.where},
          {"quantity", c.quantity},
          {"published", c.published.text},
          {"measured", opt(j.measured)},
          {"exact", opt(j.exact)},
          {"verdict", std::string(VerdictName(j.verdict))},
          {"ratio", opt(j.ratio)},
          {"tolerance", c.tolerance.Describe()},
          {"allowed", j.measured && c.published.kind == PublishedValue::Kind::kValue
                          ? NumberOrNull(j.allowed)
                          : nlohmann::json()},
          {"measure", c.measure.Describe()},
          {"expect", std::string(ExpectationName(c.expect))},
          {"internal", c.internal},
          {"unexpected", r.unexpected()},
          {"significant_digits", j.digits ? nlohmann::json{{"printed", j.digits->printed},
                                                           {"agreeing", j.digits->agreeing}}
                                          : nlohmann::json()},
          {"roundoff", j.roundoff ? FigureAnalysisJson(*j.roundoff) : nlohmann::json()},
          {"note", r.note}};
}

nlohmann::json ClaimsJson(const Verification& v) {
  nlohmann::json claims = nlohmann::json::array();
  for (const ClaimResult& r : v.results()) claims.push_back(ClaimJson(r));
  const VerificationSummary s = v.Summary();
  return {{"claims", claims},
          {"summary",
           {{"total", s.total},
            {"reproduced", s.reproduced},
            {"reproduced_generic", s.reproduced_generic},
            {"realisation", s.realisation},
            {"differs", s.differs},
            {"not_checkable", s.not_checkable},
            {"unexpected", s.unexpected}}}};
}

}  // namespace obsverify::cli
