#include "cli/rig_common.h"

#include <cmath>

#include "cli/cli_util.h"
#include "solvers/metric_names.h"

namespace obsverify::cli {

nlohmann::json Number(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(); }
nlohmann::json Optional(const std::optional<double>& x) {
  return x ? Number(*x) : nlohmann::json();
}

RigLog ReadLogOrThrow(const std::string& path) {
  try {
    return ReadRigLog(path);
  } catch (const RigLogError& e) {
    throw UsageError(e.what());
  }
}

// The log's ISE, ITAE, ISC, or nulls when it has no reference.
void PutLogMetrics(const std::optional<Metrics>& m, nlohmann::json* j) {
  for (int i = 0; i < kMetricCount; ++i)
    (*j)[kMetricNames[i]] = m ? Number(MetricValue(*m, i)) : nlohmann::json();
}

}  // namespace obsverify::cli
