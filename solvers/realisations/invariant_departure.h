// Departure from the invariant eo = xh1 - x1 = 0 (docs/model.md §4, "Departure from the
// invariant") from the samples of an STA run, taken in time order: when the run left the exact
// start xh(0) = x(0), when eo left 0, and how long eo was off 0. The same code serves the scalar
// accumulator (solvers/integrators/path_metrics.h), each lane of the lane kernel and the fused
// realisation, so that the three agree bit for bit; it has no product, so FMA contraction cannot
// change it.
#pragma once

#include <cmath>
#include <limits>

#include "solvers/simulation_result.h"

namespace obsverify {

class InvariantDeparture {
 public:
  void Add(double t, double x1, double x2, double xh1, double xh2) {
    const bool eo_off = xh1 != x1;
    if (count_++ == 0) {
      started_ = !eo_off && xh2 == x2;
      eo_started_ = !eo_off;
    }
    if (started_ && std::isnan(departed_at_) && (eo_off || xh2 != x2)) departed_at_ = t;
    if (eo_started_ && std::isnan(eo_departed_at_) && eo_off) eo_departed_at_ = t;
    // The left-endpoint sum over the intervals with eo != 0, taken a stretch at a time: a
    // stretch of samples with eo != 0 from t_a, ended by eo = 0 at t_b, adds t_b - t_a.
    if (eo_off && !eo_off_) off_since_ = t;
    if (!eo_off && eo_off_) off_ += t - off_since_;
    eo_off_ = eo_off;
    t_last_ = t;
  }

  // Sets the departure fields of *m; leaves them unset when no sample came.
  void Fill(PathMetrics* m) const {
    if (count_ == 0) return;
    m->started_on_invariant = started_;
    m->departed_at = departed_at_;
    m->eo_departed_at = eo_departed_at_;
    if (!eo_started_) return;  // time_off_invariant stays NaN: eo never sat on 0
    m->time_off_invariant = eo_off_ ? off_ + (t_last_ - off_since_) : off_;
  }

 private:
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  long count_ = 0;
  bool started_ = false, eo_started_ = false, eo_off_ = false;
  double departed_at_ = kNaN, eo_departed_at_ = kNaN;
  double off_since_ = 0, off_ = 0, t_last_ = 0;
};

}  // namespace obsverify
