// The sup and total-variation metrics of docs/model.md §2 (M31b) from a run's samples: the
// recording of every grid point, sample or accepted step (solvers/integrators/trajectory.h, every =
// 0) is fed through Add(), and Result() gives them over the window [t_from, T]. One definition
// serves the scalar runs (PathMetricsAccumulator) and the W lanes of the lane kernel
// (PathMetricsLanes<W>, solvers/loop/lane_euler_sta.cc), so that both take the same facts in the
// same operations.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>

#include "solvers/integrators/trajectory.h"
#include "solvers/realisations/invariant_departure.h"
#include "solvers/simulation_result.h"

namespace obsverify {

// The path facts of W runs on one time grid, each lane's values in its own slot: the windows
// depend on t only and are taken once for all lanes. The loops over lanes hold no libm call.
template <int W>
class PathMetricsLanes {
 public:
  // has_eo: the state is (x1, x2, xh1, xh2, ...) with eo = xh1 - x1 (the STA observers).
  // The variation is taken over [t_from, T], the sups over [sup_from, T].
  PathMetricsLanes(double t_from, double sup_from, double T, bool has_eo)
      : t_from_(t_from), sup_from_(sup_from), T_(T), has_eo_(has_eo) {
    for (int l = 0; l < W; ++l) {
      eo_zero_[l] = 1;
      eo_sup_[l] = e2_sup_[l] = tv_[l] = u_prev_[l] = 0;
    }
  }

  // The sample at t of every lane: its state (x1, x2, and with has_eo xh1, xh2; else xh1 and xh2
  // are not read) and its outputs v (the velocity estimate) and u.
  void Add(double t, const double* x1, const double* x2, const double* xh1, const double* xh2,
           const double* v, const double* u) {
    if (has_eo_) {
      for (int l = 0; l < W; ++l) eo_zero_[l] &= static_cast<int>(xh1[l] == x1[l]);
      for (int l = 0; l < W; ++l) departure_[l].Add(t, x1[l], x2[l], xh1[l], xh2[l]);
    }
    if (InWindow(t, sup_from_)) {
      if (has_eo_)
        for (int l = 0; l < W; ++l) eo_sup_[l] = std::max(eo_sup_[l], std::abs(xh1[l] - x1[l]));
      for (int l = 0; l < W; ++l) e2_sup_[l] = std::max(e2_sup_[l], std::abs(v[l] - x2[l]));
      ++sup_count_;
    }
    if (!InWindow(t, t_from_)) return;
    if (count_ > 0)
      for (int l = 0; l < W; ++l) tv_[l] += std::abs(u[l] - u_prev_[l]);
    for (int l = 0; l < W; ++l) u_prev_[l] = u[l];
    ++count_;
  }

  PathMetrics Result(int l) const {
    PathMetrics m;
    if (has_eo_) departure_[l].Fill(&m);  // over the whole run, window or not
    if (count_ == 0) return m;
    if (has_eo_ && sup_count_ > 0) m.eo_sup = eo_sup_[l];
    m.on_invariant = has_eo_ && eo_zero_[l] != 0;
    if (sup_count_ > 0) m.e2_sup = e2_sup_[l];
    m.u_tv = tv_[l] / (T_ - t_from_);
    return m;
  }

 private:
  // Samples at a window start belong to it; the start is on every solver's time set up to the
  // rounding of k h.
  static bool InWindow(double t, double from) {
    return !(t < from) || from - t <= 1e-12 * std::max(1.0, from);
  }

  double t_from_, sup_from_, T_;
  bool has_eo_;
  alignas(64) int eo_zero_[W];
  // std::max(NaN-free start, |.|) would drop a NaN sample; a run with a non-finite state ends
  // as diverged before its metrics are read.
  alignas(64) double eo_sup_[W], e2_sup_[W], tv_[W], u_prev_[W];
  std::array<InvariantDeparture, W> departure_;
  long count_ = 0, sup_count_ = 0;
};

// The path facts of one run, from its trajectory samples.
class PathMetricsAccumulator {
 public:
  PathMetricsAccumulator(double t_from, double sup_from, double T, bool has_eo)
      : lane_(t_from, sup_from, T, has_eo), has_eo_(has_eo) {}

  void Add(const TrajectorySample& s) {
    const double* x = s.x.data();
    lane_.Add(s.t, &x[0], &x[1], has_eo_ ? &x[2] : nullptr, has_eo_ ? &x[3] : nullptr, &s.out.v,
              &s.out.u);
  }

  PathMetrics Result() const { return lane_.Result(0); }

 private:
  PathMetricsLanes<1> lane_;
  bool has_eo_;
};

}  // namespace obsverify
