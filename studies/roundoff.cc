#include "studies/roundoff.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace obsverify {

double RoundoffPerturbation(const LoopConfig& base, const RoundoffOptions& o, int member) {
  const int k = member / 2 + 1;
  const double sign = member % 2 == 0 ? 1.0 : -1.0;
  const double s = std::max(std::abs(base.xh2_0), o.scale);
  return sign * k * std::numeric_limits<double>::epsilon() * s;
}

std::vector<LoopConfig> RoundoffMembers(const LoopConfig& base, const RoundoffOptions& o) {
  std::vector<LoopConfig> out;
  out.reserve(o.members);
  for (int i = 0; i < o.members; ++i) {
    LoopConfig c = base;
    c.xh2_0 = base.xh2_0 + RoundoffPerturbation(base, o, i);
    out.push_back(c);
  }
  return out;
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
  s.median = n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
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
                                  std::span<const SimulationResult> members) {
  EnsembleSummary e;
  e.members = static_cast<int>(members.size());
  std::vector<double> ise, itae, isc;
  for (const SimulationResult& m : members) {
    if (!m.ok()) {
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
  constexpr double kAgree = 1e-6;
  for (const Spread* s : {&e.ise, &e.itae, &e.isc}) {
    const bool base_far = std::abs(s->base - s->median) > kAgree * std::abs(s->median);
    e.sensitive |= (!s->base_inside && base_far) || s->spread > kAgree;
  }
  e.sensitive |= e.failed > 0;
  return e;
}

}  // namespace obsverify
