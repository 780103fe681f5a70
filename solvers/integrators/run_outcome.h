// Shared by the simulators: the result of a run on any system, how a run ends (ok, diverged,
// failed), each with its time and a one-line reason, and the recording schedule of the
// adaptive solvers.
#pragma once

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <span>
#include <string>

#include "solvers/integrators/trajectory.h"
#include "solvers/simulation_result.h"

namespace obsverify {

// What a solver returns for any system and integrand (solvers/integrators/integrand.h): how the run
// ended and q(T), the integrals of the caller's integrand over the window (NaN unless the run
// finished). SimulationResult is this for the paper's metrics (ToSimulationResult).
template <int kSize>
struct IntegrationResult {
  SimulationStatus status = SimulationStatus::kNotRun;
  std::string message = "not run";
  double t_end = 0;  // where the run stopped
  double diverged_at = std::numeric_limits<double>::quiet_NaN();
  std::array<double, kSize> integrals{};
  SolverStatistics stats;
  bool ok() const { return status == SimulationStatus::kOk; }
};

inline SimulationResult ToSimulationResult(const IntegrationResult<3>& r) {
  SimulationResult s;
  s.status = r.status;
  s.message = r.message;
  s.t_end = r.t_end;
  s.diverged_at = r.diverged_at;
  s.metrics = {r.integrals[0], r.integrals[1], r.integrals[2]};
  s.stats = r.stats;
  return s;
}

namespace internal {

template <int kSize>
IntegrationResult<kSize> EndOk(double t, const std::array<double, kSize>& q,
                               const SolverStatistics& s, std::string message = "ok") {
  IntegrationResult<kSize> r;
  r.status = SimulationStatus::kOk;
  r.message = std::move(message);
  r.t_end = t;
  r.integrals = q;
  r.stats = s;
  return r;
}

template <int kSize>
IntegrationResult<kSize> EndFailed(double t, std::string message, const SolverStatistics& s) {
  IntegrationResult<kSize> r;
  r.status = SimulationStatus::kFailed;
  r.message = std::move(message);
  r.t_end = t;
  r.integrals.fill(std::numeric_limits<double>::quiet_NaN());
  r.stats = s;
  return r;
}

template <int kSize>
IntegrationResult<kSize> EndDiverged(double t, double bound, const SolverStatistics& s) {
  IntegrationResult<kSize> r = EndFailed<kSize>(t, "", s);
  r.status = SimulationStatus::kDiverged;
  r.diverged_at = t;
  r.message = fmt::format("state left the bound |x| <= {:g} (or became non-finite)", bound);
  return r;
}

// The limit counts step attempts, accepted and rejected alike (SimulationOptions::max_steps):
// the message says so, so that it agrees with the statistics' accepted `steps`.
inline std::string StepLimitMessage(long limit, double t) {
  return fmt::format("step limit of {} step attempts reached at t = {:.9g} s without finishing",
                     limit, t);
}
inline std::string StepLimitMessage(long limit, double t, long accepted, long rejected) {
  return fmt::format(
      "step limit of {} step attempts ({} accepted, {} rejected) reached at t = {:.9g} s "
      "without finishing",
      limit, accepted, rejected, t);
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
template <class Outputs>
class RecordSchedule {
 public:
  explicit RecordSchedule(const BasicRecording<Outputs>* rec)
      : rec_(rec != nullptr && rec->sink ? rec : nullptr),
        every_(rec_ != nullptr ? rec_->every : 0) {}
  bool active() const { return rec_ != nullptr; }
  bool every_step() const { return active() && !(every_ > 0); }
  // The next sample time strictly after the samples already written (infinity if none).
  double next() const {
    if (!active() || every_step()) return std::numeric_limits<double>::infinity();
    return static_cast<double>(k_) * every_;
  }
  void Emit(double t, const Outputs& out, std::span<const double> x) {
    rec_->sink({t, out, x});
    if (!every_step()) ++k_;
  }

 private:
  const BasicRecording<Outputs>* rec_;
  double every_;
  long k_ = 0;
};

// The same instant up to rounding of the time accumulation.
inline bool SameTime(double a, double b) {
  return std::abs(a - b) <= 1e-12 * std::max(1.0, std::abs(b));
}

}  // namespace internal
}  // namespace obsverify
