// What a model-file run does with every sample (as RelayTap does for the relay): the invariant
// (on_invariant, departed_at) where the file declares one, and the caller's recording, which
// gets the first sample at or after each multiple of its `every` with the file's outputs
// re-evaluated there in the mode the sample was evaluated in (solvers/systems/file_system.h).
#pragma once

#include <limits>
#include <vector>

#include "solvers/integrators/trajectory.h"
#include "solvers/systems/file_system.h"
#include "solvers/systems/model_registry.h"

namespace obsverify {

class FileModelTap {
 public:
  FileModelTap(const FileSystemCore* system, const ModelRecording* recording);

  void operator()(const BasicTrajectorySample<FileOutputs>& s);
  BasicRecording<FileOutputs> AsRecording();
  void Fill(ModelRunResult* r) const;

 private:
  const FileSystemCore* system_;
  const ModelRecording* user_;
  double every_;
  double next_ = 0;
  bool invariant_;
  double reached_at_ = std::numeric_limits<double>::quiet_NaN();
  double departed_at_ = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> outputs_;
};

}  // namespace obsverify
