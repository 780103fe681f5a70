#include "studies/spec/study.h"

#include <algorithm>
#include <array>

#include "solvers/metric_names.h"

namespace obsverify {

const StudyRun* Study::FindRun(std::string_view run_id) const {
  for (const StudyRun& r : runs)
    if (r.id == run_id) return &r;
  return nullptr;
}

const DerivedRow* Study::FindDerived(std::string_view row_id) const {
  for (const DerivedRow& d : derived)
    if (d.id == row_id) return &d;
  return nullptr;
}

const TraceSpec* Study::FindTrace(std::string_view trace_id) const {
  for (const TraceSpec& t : traces)
    if (t.id == trace_id) return &t;
  return nullptr;
}

bool IsRunMetric(std::string_view name, bool has_ensemble) {
  if (MetricIndex(name) || name == "saturated_samples" || name == "steps" || name == "eo_sup" ||
      name == "e2_sup" || name == "u_tv")
    return true;
  if (!has_ensemble) return false;
  static constexpr std::array<std::string_view, 6> kStat{"median", "min",    "max",
                                                         "mean",   "stddev", "spread"};
  const auto dot = name.find('.');
  if (dot == std::string_view::npos || !MetricIndex(name.substr(0, dot))) return false;
  return std::find(kStat.begin(), kStat.end(), name.substr(dot + 1)) != kStat.end();
}

WorkPrecisionOptions WorkPrecisionSpec::Options() const {
  WorkPrecisionOptions o;
  o.config = config;
  o.T = T;
  o.solvers = solvers;
  if (!dts.empty()) o.dts = dts;
  if (!rtols.empty()) o.rtols = rtols;
  o.repeats = repeats;
  return o;
}

}  // namespace obsverify
