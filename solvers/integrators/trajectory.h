// Optional trajectory recording. Absent by default: a run that only wants its integrals stores
// nothing, and the simulator instantiates a loop without the recording branch. A sample holds
// the system's outputs (LoopOutputs for the closed loop) and its full state.
#pragma once

#include <functional>
#include <span>

#include "models/loop_outputs.h"

namespace obsverify {

template <class Outputs>
struct BasicTrajectorySample {
  double t;
  Outputs out;
  std::span<const double> x;  // full state (for the closed loop: plant, then observer)
};

template <class Outputs>
struct BasicRecording {
  double every = 0;  // seconds between samples; 0 = every step
  std::function<void(const BasicTrajectorySample<Outputs>&)> sink;
};

using TrajectorySample = BasicTrajectorySample<LoopOutputs>;
using Recording = BasicRecording<LoopOutputs>;

}  // namespace obsverify
