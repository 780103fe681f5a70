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

// Observer accuracy and chattering over the window [t_from, T] (docs/model.md §2, (M31b)):
// sup |xh1 - x1|, sup |v - x2| and the total variation of u per second, taken over the samples
// a solver produces (the grid points of a fixed-step run, the samples of `sampled`, the
// accepted steps of an adaptive one). NaN where undefined (eo of the I&I observer) or when the
// run did not finish.
struct PathMetrics {
  double eo_sup = std::numeric_limits<double>::quiet_NaN();
  double e2_sup = std::numeric_limits<double>::quiet_NaN();
  double u_tv = std::numeric_limits<double>::quiet_NaN();
  // STA: eo = xh1 - x1 was exactly 0 at every sample of the whole run (not only the window):
  // the run stayed on the exact invariant of docs/model.md §1.4.
  bool on_invariant = false;
};

struct SimulationResult {
  SimulationStatus status = SimulationStatus::kNotRun;
  std::string message = "not run";
  // How the scheme was realised when the solver could not take it literally (sta-implicit
  // under a continuous-time solver is the sign STA); empty otherwise.
  std::string note;
  double t_end = 0;  // where the run stopped
  double diverged_at = std::numeric_limits<double>::quiet_NaN();
  Metrics metrics;
  PathMetrics path;
  SolverStatistics stats;
  bool ok() const { return status == SimulationStatus::kOk; }
};

}  // namespace obsverify
