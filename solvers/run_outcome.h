// Small helpers shared by the simulators: how a run ends (ok, diverged, failed), each with its
// time and a one-line reason, and the recording schedule of the adaptive solvers.
#pragma once

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <span>
#include <string>

#include "solvers/simulation_result.h"
#include "solvers/trajectory.h"

namespace obsverify {
namespace internal {

inline SimulationResult EndOk(double t, const Metrics& m, const SolverStatistics& s,
                              std::string message = "ok") {
  SimulationResult r;
  r.status = SimulationStatus::kOk;
  r.message = std::move(message);
  r.t_end = t;
  r.metrics = m;
  r.stats = s;
  return r;
}

inline SimulationResult EndFailed(double t, std::string message, const SolverStatistics& s) {
  SimulationResult r;
  r.status = SimulationStatus::kFailed;
  r.message = std::move(message);
  r.t_end = t;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  r.metrics = {nan, nan, nan};
  r.stats = s;
  return r;
}

inline SimulationResult EndDiverged(double t, double bound, const SolverStatistics& s) {
  SimulationResult r = EndFailed(t, "", s);
  r.status = SimulationStatus::kDiverged;
  r.diverged_at = t;
  r.message = fmt::format("state left the bound |x| <= {:g} (or became non-finite)", bound);
  return r;
}

inline std::string StepLimitMessage(long limit, double t) {
  return fmt::format("step limit of {} steps reached at t = {:.9g} s without finishing", limit, t);
}

template <class Range>
bool Bounded(const Range& x, int n, double bound) {
  for (int i = 0; i < n; ++i) {
    if (!(std::abs(x[i]) <= bound)) return false;
  }
  return true;
}

// Sample times of a recording for a solver that picks its own steps: every accepted step when
// every == 0, else t = k * every (the solver stops or interpolates there).
class RecordSchedule {
 public:
  explicit RecordSchedule(const Recording* rec)
      : rec_(rec != nullptr && rec->sink ? rec : nullptr),
        every_(rec_ != nullptr ? rec_->every : 0) {}
  bool active() const { return rec_ != nullptr; }
  bool every_step() const { return active() && !(every_ > 0); }
  // The next sample time strictly after the samples already written (infinity if none).
  double next() const {
    if (!active() || every_step()) return std::numeric_limits<double>::infinity();
    return static_cast<double>(k_) * every_;
  }
  void Emit(double t, const LoopOutputs& out, std::span<const double> x) {
    rec_->sink({t, out, x});
    if (!every_step()) ++k_;
  }

 private:
  const Recording* rec_;
  double every_;
  long k_ = 0;
};

// The same instant up to rounding of the time accumulation.
inline bool SameTime(double a, double b) {
  return std::abs(a - b) <= 1e-12 * std::max(1.0, std::abs(b));
}

}  // namespace internal
}  // namespace obsverify
