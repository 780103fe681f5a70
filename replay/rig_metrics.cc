#include "replay/rig_metrics.h"

#include <cmath>

#include "replay/smoothed_derivative.h"

namespace obsverify {

std::optional<std::vector<ReferenceSample>> LogReference(const RigLog& log) {
  const std::size_t n = log.size();
  std::vector<ReferenceSample> r(n);
  if (log.meta.reference) {
    const Reference ref(*log.meta.reference);
    for (std::size_t k = 0; k < n; ++k) r[k] = ref.At(log.t[k]);
    if (log.has_ref())
      for (std::size_t k = 0; k < n; ++k) r[k].xd = log.ref[k];
    return r;
  }
  if (!log.has_ref()) return std::nullopt;
  const double dt = log.meta.sample_period;
  const std::vector<double> d1 = SmoothedDerivative(log.ref, dt, {}, 1);
  const std::vector<double> d2 = SmoothedDerivative(log.ref, dt, {}, 2);
  for (std::size_t k = 0; k < n; ++k) r[k] = {log.ref[k], d1[k], d2[k]};
  return r;
}

std::optional<Metrics> LogTrackingMetrics(const RigLog& log, double t_from) {
  const auto r = LogReference(log);
  if (!r) return std::nullopt;
  const std::vector<double> q = log.PositionRad();
  Metrics m;
  for (std::size_t k = 0; k + 1 < log.size(); ++k) {
    if (log.t[k] < t_from) continue;
    const double h = log.t[k + 1] - log.t[k];
    const double e0 = q[k] - (*r)[k].xd, e1 = q[k + 1] - (*r)[k + 1].xd;
    m.ise += 0.5 * h * (e0 * e0 + e1 * e1);
    m.itae += 0.5 * h * (log.t[k] * std::abs(e0) + log.t[k + 1] * std::abs(e1));
    m.isc += 0.5 * h * (log.duty[k] * log.duty[k] + log.duty[k + 1] * log.duty[k + 1]);
  }
  return m;
}

}  // namespace obsverify
