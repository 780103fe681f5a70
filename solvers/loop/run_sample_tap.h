// What Simulate() (solvers/loop/simulate.cc) does with every sample of a run: the sup and variation
// metrics (solvers/integrators/path_metrics.h) read all of them, and the caller's recording, if
// any, gets the first sample at or after each multiple of its `every`. A concrete type rather than
// a std::function, so that the Euler loop calls it inline (the indirect call per step cost ~15% of
// an Euler run); solvers that take only a Recording get it wrapped (AsRecording()).
#pragma once

#include "solvers/integrators/path_metrics.h"
#include "solvers/integrators/trajectory.h"

namespace obsverify {

class RunSampleTap {
 public:
  RunSampleTap(PathMetricsAccumulator* path, const Recording* recording)
      : path_(path),
        user_(recording != nullptr && recording->sink ? recording : nullptr),
        every_(user_ != nullptr ? user_->every : 0),
        tol_(1e-9 * every_) {}

  void operator()(const TrajectorySample& s) {
    path_->Add(s);
    if (user_ == nullptr) return;
    if (!(every_ > 0)) {
      user_->sink(s);
    } else if (s.t >= next_ - tol_) {
      user_->sink(s);
      while (next_ <= s.t + tol_) next_ += every_;
    }
  }

  // A recording of every sample (every = 0) that calls this tap.
  Recording AsRecording() {
    Recording all;
    all.every = 0;
    all.sink = [this](const TrajectorySample& s) { (*this)(s); };
    return all;
  }

 private:
  PathMetricsAccumulator* path_;
  const Recording* user_;
  double every_, tol_;
  double next_ = 0;
};

}  // namespace obsverify
