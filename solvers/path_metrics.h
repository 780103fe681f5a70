// The sup and total-variation metrics of docs/model.md §2 (M31b) from a run's samples: the
// recording of every grid point, sample or accepted step (solvers/trajectory.h, every = 0)
// is fed through Add(), and Result() gives them over the window [t_from, T].
#pragma once

#include <algorithm>
#include <cmath>

#include "solvers/invariant_departure.h"
#include "solvers/simulation_result.h"
#include "solvers/trajectory.h"

namespace obsverify {

class PathMetricsAccumulator {
 public:
  // has_eo: the state is (x1, x2, xh1, ...) with eo = xh1 - x1 (the STA observers).
  // The variation is taken over [t_from, T], the sups over [sup_from, T].
  PathMetricsAccumulator(double t_from, double sup_from, double T, bool has_eo)
      : t_from_(t_from), sup_from_(sup_from), T_(T), has_eo_(has_eo) {}

  void Add(const TrajectorySample& s) {
    if (has_eo_) {
      eo_zero_ = eo_zero_ && s.x[2] == s.x[0];
      departure_.Add(s.t, s.x[0], s.x[1], s.x[2], s.x[3]);
    }
    if (InWindow(s.t, sup_from_)) {
      if (has_eo_) eo_sup_ = std::max(eo_sup_, std::abs(s.x[2] - s.x[0]));
      e2_sup_ = std::max(e2_sup_, std::abs(s.out.v - s.x[1]));
      ++sup_count_;
    }
    if (!InWindow(s.t, t_from_)) return;
    if (count_ > 0) tv_ += std::abs(s.out.u - u_prev_);
    u_prev_ = s.out.u;
    ++count_;
  }

  PathMetrics Result() const {
    PathMetrics m;
    if (has_eo_) departure_.Fill(&m);  // over the whole run, window or not
    if (count_ == 0) return m;
    if (has_eo_ && sup_count_ > 0) m.eo_sup = eo_sup_;
    m.on_invariant = has_eo_ && eo_zero_;
    if (sup_count_ > 0) m.e2_sup = e2_sup_;
    m.u_tv = tv_ / (T_ - t_from_);
    return m;
  }

 private:
  // Samples at a window start belong to it; the start is on every solver's time set up to the
  // rounding of k h.
  static bool InWindow(double t, double from) {
    return !(t < from) || from - t <= 1e-12 * std::max(1.0, from);
  }

 public:
 private:
  double t_from_, sup_from_, T_;
  bool has_eo_;
  bool eo_zero_ = true;
  InvariantDeparture departure_;
  // std::max(NaN-free start, |.|) would drop a NaN sample; a run with a non-finite state ends
  // as diverged before its metrics are read.
  double eo_sup_ = 0, e2_sup_ = 0, tv_ = 0, u_prev_ = 0;
  long count_ = 0, sup_count_ = 0;
};

}  // namespace obsverify
