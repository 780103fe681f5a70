#include "studies/roundoff.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace obsverify {

std::optional<KickTarget> ParseKickTarget(std::string_view name) {
  return FromName(kKickTargetNames, name);
}

std::string_view KickTargetName(KickTarget t) { return NameOf(kKickTargetNames, t, "none"); }

bool RoundoffOptions::IsValid(std::string* error) const {
  const auto fail = [error](std::string e) {
    if (error) *error = std::move(e);
    return false;
  };
  if (realisations.empty()) return fail("RoundoffOptions::realisations: must not be empty");
  if (!(std::isfinite(scale) && scale > 0))
    return fail(fmt::format("RoundoffOptions::scale = {}: must be > 0", scale));
  for (double m : magnitudes)
    if (!(std::isfinite(m) && m >= 0 && m <= 1e-3))
      return fail(fmt::format("RoundoffOptions::magnitudes: {} is not in [0, 1e-3]", m));
  for (KickTarget t : targets)
    if (t == KickTarget::kNone) return fail("RoundoffOptions::targets: 'none' is not a target");
  if (!targets.empty() && magnitudes.empty())
    return fail("RoundoffOptions::magnitudes: must not be empty when there are targets");
  if (departure_points < 0 || departure_points > 100000)
    return fail(fmt::format("RoundoffOptions::departure_points = {}: must be in [0, 100000]",
                            departure_points));
  for (double t : kick_times)
    if (!(std::isfinite(t) && t >= 0))
      return fail(fmt::format("RoundoffOptions::kick_times: {} is not a time >= 0", t));
  if ((departure_points > 0 || !kick_times.empty()) && !departure_shapes.IsValid(error))
    return false;
  return true;
}

std::vector<double> RoundoffOptions::DepartureTimes(double T) const {
  if (!kick_times.empty()) return kick_times;
  return UniformTimes(0, T, departure_points);
}

namespace {

double TargetValue(const LoopConfig& c, KickTarget t) {
  switch (t) {
    case KickTarget::kEo:
      return c.eo_0;
    case KickTarget::kX2:
      return c.x0[1];
    case KickTarget::kXh2:
      return c.xh2_0;
    case KickTarget::kNone:
      break;
  }
  return 0;
}

}  // namespace

std::string RoundoffMember::Label() const {
  std::string s(ArithmeticName(arithmetic));
  if (kick.active())
    return fmt::format("{} {} @ {:g} s", s, KickShape{kick.state, kick.size, kick.sign}.Label(),
                       kick.t);
  if (target == KickTarget::kNone) return s;
  return fmt::format("{} {}{:+g}", s, KickTargetName(target), delta);
}

LoopConfig RoundoffMember::Apply(const LoopConfig& base) const {
  LoopConfig c = base;
  switch (target) {
    case KickTarget::kEo:
      c.eo_0 += delta;
      break;
    case KickTarget::kX2:
      c.x0[1] += delta;
      break;
    case KickTarget::kXh2:
      c.xh2_0 += delta;
      break;
    case KickTarget::kNone:
      break;
  }
  c.kick = kick;
  return c;
}

SimulationOptions RoundoffMember::Apply(const SimulationOptions& base) const {
  SimulationOptions o = base;
  o.arithmetic = arithmetic;
  return o;
}

namespace {

// Whether realisation a runs for this configuration and solver; `why` receives the reason if not.
bool Runs(Arithmetic a, const LoopConfig& base, const SimulationOptions& base_options,
          std::string* why) {
  if (a == Arithmetic::kVector && !IsSta(base.scheme)) {
    *why = "--arith vector is defined for the STA schemes only";
    return false;
  }
  return ArithmeticIsValid(a, base_options.solver, why);
}

}  // namespace

std::vector<RoundoffMember> RoundoffMembers(const LoopConfig& base,
                                            const SimulationOptions& base_options,
                                            const RoundoffOptions& o,
                                            std::vector<std::string>* skipped) {
  constexpr double kEps = std::numeric_limits<double>::epsilon();
  std::vector<RoundoffMember> kicks;
  for (KickTarget t : o.targets) {
    const double ulp = kEps * std::max(std::abs(TargetValue(base, t)), o.scale);
    for (double m : o.magnitudes) {
      const double sign = kicks.size() % 2 == 0 ? 1.0 : -1.0;
      kicks.push_back({Arithmetic::kPlain, t, sign * (m == 0 ? ulp : m)});
    }
  }
  std::vector<RoundoffMember> out;
  for (Arithmetic a : o.realisations) {
    std::string why;
    if (!Runs(a, base, base_options, &why)) {
      if (skipped) skipped->push_back(why);
      continue;
    }
    if (a != Arithmetic::kPlain) {
      out.push_back({a, KickTarget::kNone, 0});
    } else if (!kicks.empty()) {
      out.push_back({a, kicks.front().target, -kicks.front().delta});
    }
    for (RoundoffMember k : kicks) {
      k.arithmetic = a;
      out.push_back(k);
    }
    if (a == Arithmetic::kPlain && StartsOnInvariant(base))
      for (double t : o.DepartureTimes(base_options.T))
        for (const KickShape& shape : o.departure_shapes.All())
          out.push_back({a, KickTarget::kNone, 0, shape.At(t)});
  }
  return out;
}

double RoundoffMemberCount(const LoopConfig& base, const SimulationOptions& base_options,
                           const RoundoffOptions& o) {
  const double kicks =
      static_cast<double>(o.targets.size()) * static_cast<double>(o.magnitudes.size());
  double n = 0;
  for (Arithmetic a : o.realisations) {
    std::string why;
    if (!Runs(a, base, base_options, &why)) continue;
    n += kicks + (a != Arithmetic::kPlain || kicks > 0 ? 1 : 0);
    if (a == Arithmetic::kPlain && StartsOnInvariant(base))
      n += static_cast<double>(o.kick_times.empty() ? o.departure_points : o.kick_times.size()) *
           static_cast<double>(o.departure_shapes.All().size());
  }
  return n;
}

std::string_view RoundoffClassName(RoundoffClass c) {
  return NameOf(kRoundoffClassNames, c, "none");
}

std::string_view RoundoffClassMeaning(RoundoffClass c) {
  switch (c) {
    case RoundoffClass::kRobust:
      return "the exact run lies inside a tight ensemble: a property of the configuration";
    case RoundoffClass::kSingular:
      return "the exact run sits on a non-generic invariant; the generic value is the "
             "ensemble's";
    case RoundoffClass::kMultimodal:
      return "perturbed realisations fall into several modes: the figure depends on the "
             "arithmetic";
    case RoundoffClass::kChaotic:
      return "a wide unimodal spread: the figure is known only to within that spread";
    case RoundoffClass::kNone:
      break;
  }
  return "no ensemble";
}

double FigureAnalysis::Nearest(const Mode& m, double v) const {
  double best = m.median;
  for (double x : values)
    if (m.lo <= x && x <= m.hi && std::abs(x - v) < std::abs(best - v)) best = x;
  return best;
}

std::optional<double> FigureAnalysis::Generic() const {
  if (majority_mode < 0) return std::nullopt;
  return modes[majority_mode].median;
}

std::string FigureAnalysis::Describe(int digits) const {
  std::string s = fmt::format("{} ({} members", RoundoffClassName(cls), members);
  if (failed > 0) s += fmt::format(", {} failed", failed);
  if (on_invariant > 0) s += fmt::format(", {} on the invariant", on_invariant);
  s += "): ";
  for (std::size_t i = 0; i < modes.size(); ++i) {
    const Mode& m = modes[i];
    if (i > 0) s += "; ";
    s += m.lo == m.hi ? fmt::format("{:.{}g}", m.lo, digits)
                      : fmt::format("{:.{}g}..{:.{}g}", m.lo, digits, m.hi, digits);
    s += fmt::format(" ({} of {}, {:.0f}%)", m.count, members - failed - on_invariant,
                     100 * m.fraction);
  }
  s += fmt::format("; exact {:.{}g}", exact, digits);
  s += exact_mode >= 0 ? " inside" : " outside every mode";
  return s;
}

namespace {

double Median(std::span<const double> sorted) {
  const std::size_t n = sorted.size();
  return n % 2 == 1 ? sorted[n / 2] : 0.5 * (sorted[n / 2 - 1] + sorted[n / 2]);
}

}  // namespace

FigureAnalysis AnalyseFigure(double exact, std::span<const double> values,
                             std::span<const char> on_invariant) {
  FigureAnalysis a;
  a.exact = exact;
  a.members = static_cast<int>(values.size());
  std::vector<double> v;
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (!std::isfinite(values[i])) {
      ++a.failed;
    } else if (i < on_invariant.size() && on_invariant[i]) {
      ++a.on_invariant;
    } else {
      v.push_back(values[i]);
    }
  }
  if (v.empty()) return a;
  std::sort(v.begin(), v.end());
  std::vector<double> mags(v.size());
  std::transform(v.begin(), v.end(), mags.begin(), [](double x) { return std::abs(x); });
  std::sort(mags.begin(), mags.end());
  std::vector<double> gaps;
  for (std::size_t i = 1; i < v.size(); ++i) gaps.push_back(v[i] - v[i - 1]);
  std::sort(gaps.begin(), gaps.end());
  const double gap =
      std::max(kModeGap * Median(mags), gaps.empty() ? 0.0 : kGapFactor * Median(gaps));
  std::size_t start = 0;
  for (std::size_t i = 1; i <= v.size(); ++i) {
    if (i < v.size() && v[i] - v[i - 1] <= gap) continue;
    const std::span<const double> mode(v.data() + start, i - start);
    a.modes.push_back({mode.front(), mode.back(), Median(mode), static_cast<int>(mode.size()),
                       static_cast<double>(mode.size()) / static_cast<double>(v.size())});
    start = i;
  }
  a.values = v;
  for (int i = 0; i < static_cast<int>(a.modes.size()); ++i) {
    if (a.modes[i].Contains(exact, gap)) a.exact_mode = i;
    if (a.majority_mode < 0 || a.modes[i].count > a.modes[a.majority_mode].count)
      a.majority_mode = i;
  }
  if (a.modes.size() > 1) {
    a.cls = RoundoffClass::kMultimodal;
  } else if (a.exact_mode < 0) {
    a.cls = RoundoffClass::kSingular;
  } else {
    const Mode& m = a.modes.front();
    const double scale = std::max(std::abs(m.median), std::numeric_limits<double>::min());
    a.cls = (m.hi - m.lo) > kTightSpread * scale ? RoundoffClass::kChaotic : RoundoffClass::kRobust;
  }
  return a;
}

namespace {

Spread Summarise(double base, std::vector<double> v) {
  Spread s;
  s.base = base;
  if (v.empty()) {
    s.median = s.min = s.max = s.mean = s.stddev = s.spread =
        std::numeric_limits<double>::quiet_NaN();
    s.base_inside = false;
    return s;
  }
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  s.median = Median(v);
  s.min = v.front();
  s.max = v.back();
  double sum = 0;
  for (double x : v) sum += x;
  s.mean = sum / static_cast<double>(n);
  double ss = 0;
  for (double x : v) ss += (x - s.mean) * (x - s.mean);
  s.stddev = n > 1 ? std::sqrt(ss / static_cast<double>(n - 1)) : 0.0;
  s.spread = (s.max - s.min) / std::abs(s.median);
  s.base_inside = s.min <= base && base <= s.max;
  return s;
}

}  // namespace

EnsembleSummary SummariseEnsemble(const SimulationResult& base,
                                  std::span<const SimulationResult> members,
                                  std::span<const char> on_invariant) {
  EnsembleSummary e;
  e.members = static_cast<int>(members.size());
  constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> ise, itae, isc, all_ise, all_itae, all_isc;
  for (const SimulationResult& m : members) {
    const bool ok = m.ok();
    all_ise.push_back(ok ? m.metrics.ise : kNan);
    all_itae.push_back(ok ? m.metrics.itae : kNan);
    all_isc.push_back(ok ? m.metrics.isc : kNan);
    if (!ok) {
      ++e.failed;
      continue;
    }
    ise.push_back(m.metrics.ise);
    itae.push_back(m.metrics.itae);
    isc.push_back(m.metrics.isc);
  }
  e.ise = Summarise(base.metrics.ise, ise);
  e.itae = Summarise(base.metrics.itae, itae);
  e.isc = Summarise(base.metrics.isc, isc);
  e.ise_modes = AnalyseFigure(base.metrics.ise, all_ise, on_invariant);
  e.itae_modes = AnalyseFigure(base.metrics.itae, all_itae, on_invariant);
  e.isc_modes = AnalyseFigure(base.metrics.isc, all_isc, on_invariant);
  for (const FigureAnalysis* a : {&e.ise_modes, &e.itae_modes, &e.isc_modes})
    e.sensitive |= a->cls != RoundoffClass::kRobust;
  e.sensitive |= e.failed > 0;
  return e;
}

}  // namespace obsverify
