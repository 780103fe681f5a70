#include "cli/rig_common.h"

#include "cli/cli_util.h"
#include "solvers/metric_names.h"

namespace obsverify::cli {

nlohmann::json Optional(const std::optional<double>& x) {
  return x ? NumberOrNull(*x) : nlohmann::json();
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
    (*j)[kMetricNames[i]] = m ? NumberOrNull(MetricValue(*m, i)) : nlohmann::json();
}

}  // namespace obsverify::cli
