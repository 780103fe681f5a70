// Optional trajectory recording. Absent by default: a run that only wants metrics stores
// nothing, and the simulator instantiates a loop without the recording branch.
#pragma once

#include <functional>
#include <span>

#include "models/closed_loop.h"

namespace obsverify {

struct TrajectorySample {
  double t;
  LoopOutputs out;
  std::span<const double> x;  // full closed-loop state (plant, then observer)
};

struct Recording {
  double every = 0;  // seconds between samples; 0 = every step
  std::function<void(const TrajectorySample&)> sink;
};

}  // namespace obsverify
