#include "reports/claims_json.h"

#include "reports/study_json.h"

namespace obsverify::reports {

namespace {

// The claim's departure facts: the design members that reproduce it, and its group's windows.
nlohmann::json DepartureJson(const ClaimResult& r) {
  if (r.departure_members == 0 && r.group == nullptr) return nullptr;
  nlohmann::json j = {{"design_members", r.departure_members}, {"design_hits", r.departure_hits}};
  if (r.group == nullptr) return j;
  const ExplainGroup& g = *r.group;
  nlohmann::json windows = nlohmann::json::array();
  for (const ShapeExplanation& s : g.explanation.shapes)
    for (const Window& w : s.windows)
      windows.push_back({{"shape", s.shape.Label()}, {"lo", w.lo}, {"hi", w.hi}});
  j["group"] = {{"id", g.id},
                {"explained", g.error.empty() && g.explanation.Explained()},
                {"description", g.error.empty() ? g.explanation.Describe() : g.error},
                {"windows", windows},
                {"members", g.explanation.members}};
  return j;
}

}  // namespace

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
          {"departure", DepartureJson(r)},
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

}  // namespace obsverify::reports
