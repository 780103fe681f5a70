#include "verify/verdict.h"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>

#include "studies/spec/user_text.h"

namespace obsverify {

std::optional<Tolerance::Category> ParseToleranceCategory(std::string_view name) {
  return FromName(kToleranceCategoryNames, name);
}

std::string_view ToleranceCategoryName(Tolerance::Category c) {
  return NameOf(kToleranceCategoryNames, c, "none");
}

std::string Tolerance::Describe() const {
  switch (kind) {
    case Kind::kRelative:
      return fmt::format("{:g}% ({})", 100 * value, ToleranceCategoryName(category));
    case Kind::kAbsolute:
      return fmt::format("+-{:g} ({})", value, ToleranceCategoryName(category));
    case Kind::kDefault:
      break;
  }
  return "last digit";
}

std::optional<Tolerance> ParseTolerance(std::string_view text, std::string* error) {
  Tolerance t;
  std::string_view s = text;
  const bool percent = !s.empty() && s.back() == '%';
  if (percent) {
    s.remove_suffix(1);
    t.kind = Tolerance::Kind::kRelative;
  } else {
    t.kind = Tolerance::Kind::kAbsolute;
  }
  double v = 0;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || ec != std::errc() || ptr != s.data() + s.size() || !std::isfinite(v) ||
      !(v > 0)) {
    if (error) *error = "tolerance '" + EchoText(text) + "' is not '<p>%' or a number > 0";
    return std::nullopt;
  }
  t.value = percent ? v / 100.0 : v;
  return t;
}

double AllowedDeviation(const PublishedValue& p, const Tolerance& t) {
  switch (t.kind) {
    case Tolerance::Kind::kRelative:
      return t.value * std::abs(p.value);
    case Tolerance::Kind::kAbsolute:
      return t.value;
    case Tolerance::Kind::kDefault:
      break;
  }
  return p.last_digit_unit;
}

std::string_view VerdictName(Verdict v) { return NameOf(kVerdictNames, v); }

std::optional<Verdict> ParseVerdict(std::string_view name) { return FromName(kVerdictNames, name); }

Judgement Judge(const PublishedValue& p, const Tolerance& t, std::optional<double> measured) {
  Judgement j;
  j.measured = measured;
  if (!measured || !std::isfinite(*measured)) {
    j.measured.reset();
    j.verdict = Verdict::kNotCheckable;
    return j;
  }
  const double m = *measured;
  bool ok = false;
  switch (p.kind) {
    case PublishedValue::Kind::kValue:
      j.allowed = AllowedDeviation(p, t);
      j.deviation = m - p.value;
      if (p.value != 0) j.ratio = m / p.value;
      j.digits = AgreeingDigits(p, m);
      ok = std::abs(m - p.value) <= j.allowed * (1 + kRepresentationSlack);
      break;
    case PublishedValue::Kind::kBelow:
      ok = m < p.value;
      break;
    case PublishedValue::Kind::kAbove:
      ok = m > p.value;
      break;
    case PublishedValue::Kind::kRange:
      ok = p.lo <= m && m <= p.hi;
      break;
  }
  j.verdict = ok ? Verdict::kReproduced : Verdict::kDiffers;
  j.exact = j.measured;
  return j;
}

Judgement JudgeWithEnsemble(const PublishedValue& p, const Tolerance& t,
                            std::optional<double> exact, const FigureAnalysis& a) {
  Judgement j = Judge(p, t, exact);
  j.roundoff = a;
  if (j.verdict == Verdict::kNotCheckable || a.modes.empty()) return j;
  const int generic = a.members - a.failed - a.on_invariant;
  const auto rejudge = [&](double v, Verdict verdict, const Mode& mode) {
    Judgement k = Judge(p, t, v);
    k.exact = exact;
    k.roundoff = a;
    k.verdict = verdict;
    k.mode_fraction = mode.fraction;
    k.mode_members = mode.count;
    k.generic_members = generic;
    return k;
  };
  // A singular exact run is not a property of the method: the value that survives
  // perturbation is judged first. If only the invariant's value matches, the paper's run sat
  // on the invariant too: reproduced, and the notes say singular.
  const Mode& majority = a.modes[a.majority_mode];
  if (a.exact_mode < 0 && Judge(p, t, majority.median).verdict == Verdict::kReproduced)
    return rejudge(majority.median, Verdict::kReproducedGeneric, majority);
  // Both the exact run and the majority mode are within the tolerance, the exact run in a
  // minority mode: the printed digits (the first tier) decide which one the paper printed.
  if (j.verdict == Verdict::kReproduced && a.exact_mode != a.majority_mode) {
    const Judgement g = Judge(p, t, majority.median);
    if (g.verdict == Verdict::kReproduced && g.digits && j.digits &&
        g.digits->agreeing > j.digits->agreeing)
      return rejudge(majority.median, Verdict::kReproducedGeneric, majority);
  }
  if (j.verdict == Verdict::kReproduced) return j;
  const bool spread = a.cls == RoundoffClass::kMultimodal || a.cls == RoundoffClass::kChaotic;
  if (!spread || p.kind != PublishedValue::Kind::kValue) return j;
  // The mode that holds the published value (to the tolerance): one realisation of it.
  const double slack = AllowedDeviation(p, t) * (1 + kRepresentationSlack);
  for (const Mode& m : a.modes) {
    if (!m.Contains(p.value, slack)) continue;
    return rejudge(a.Nearest(m, p.value), Verdict::kRealisation, m);
  }
  return j;
}

}  // namespace obsverify
