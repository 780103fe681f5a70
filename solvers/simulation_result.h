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
  // Departure from the invariant (docs/model.md §4), STA only, over every sample of the whole
  // run (not the window); NaN and false for the I&I observer, which has no eo.
  // The first sample has xh1 == x1 and xh2 == x2 exactly.
  bool started_on_invariant = false;
  // Time of the first sample with xh1 != x1 or xh2 != x2; NaN when the run did not start on
  // the invariant or never left it.
  double departed_at = std::numeric_limits<double>::quiet_NaN();
  // Time of the first sample with eo != 0; NaN when eo(0) != 0 or eo never left 0.
  double eo_departed_at = std::numeric_limits<double>::quiet_NaN();
  // Time spent with eo != 0: the sum of t_{i+1} - t_i over consecutive samples with
  // eo(t_i) != 0 (left endpoints). NaN when eo(0) != 0, 0 when eo stayed 0. A kick that is
  // absorbed (eo returns to exactly 0) makes it smaller than T - eo_departed_at.
  double time_off_invariant = std::numeric_limits<double>::quiet_NaN();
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
