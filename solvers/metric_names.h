// The names of the run metrics (docs/model.md §2) and the field each one names: the one table
// that study files, claims, JSON and the printed tables read, so a metric is spelled once.
#pragma once

#include <array>
#include <optional>
#include <string_view>

#include "solvers/simulation_result.h"

namespace obsverify {

inline constexpr int kMetricCount = 3;
inline constexpr std::array<const char*, kMetricCount> kMetricNames{"ise", "itae", "isc"};

// The index of `name` in kMetricNames; nullopt for any other name.
inline std::optional<int> MetricIndex(std::string_view name) {
  for (int i = 0; i < kMetricCount; ++i)
    if (name == kMetricNames[i]) return i;
  return std::nullopt;
}

// Metric i of any struct with the members ise, itae, isc (Metrics, an ensemble's spreads).
template <class S>
auto& MetricField(S& s, int i) {
  return i == 0 ? s.ise : i == 1 ? s.itae : s.isc;
}
inline double MetricValue(const Metrics& m, int i) { return MetricField(m, i); }

// The field `name` names, or nullptr when it is not a metric.
template <class S>
auto* FindMetric(S& s, std::string_view name) {
  const std::optional<int> i = MetricIndex(name);
  return i ? &MetricField(s, *i) : nullptr;
}

}  // namespace obsverify
