// Plain result structs (Ceres style): a result starts as "not run" with a reason.
#pragma once

#include <limits>
#include <string>
#include <string_view>

namespace obsverify {

enum class SimulationStatus { kNotRun, kOk, kDiverged, kFailed };

inline std::string_view StatusName(SimulationStatus s) {
  switch (s) {
    case SimulationStatus::kOk:
      return "ok";
    case SimulationStatus::kDiverged:
      return "diverged";
    case SimulationStatus::kFailed:
      return "failed";
    case SimulationStatus::kNotRun:
      break;
  }
  return "not-run";
}

// ISE = int e1^2 dt, ITAE = int t |e1| dt, ISC = int u^2 dt over [t_from, T] (docs/model.md §2).
struct Metrics {
  double ise = 0;
  double itae = 0;
  double isc = 0;
};

// Compare Drake's IntegratorBase statistics and CVodePrintAllStats.
struct SolverStatistics {
  long steps = 0;
  long rhs_evals = 0;
  long rejected_steps = 0;
  long roots = 0;
  long sliding_intervals = 0;
  long jac_evals = 0;
};

struct SimulationResult {
  SimulationStatus status = SimulationStatus::kNotRun;
  std::string message = "not run";
  double t_end = 0;  // where the run stopped
  double diverged_at = std::numeric_limits<double>::quiet_NaN();
  Metrics metrics;
  SolverStatistics stats;
  bool ok() const { return status == SimulationStatus::kOk; }
};

}  // namespace obsverify
