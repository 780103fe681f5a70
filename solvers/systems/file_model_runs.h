// One run of a model file (solvers/systems/file_model.h) on the solver the options name, for a file
// of N states: RunFileModel<N> is instantiated once per N in 1..kMaxModelStates, each in its own
// translation unit (solvers/file_model_run_<N>.cc), since each instantiates every solver.
#pragma once

#include <span>

#include "models/model_file.h"
#include "models/timed_kick.h"
#include "solvers/simulation_options.h"
#include "solvers/systems/model_registry.h"

namespace obsverify {

// What a configured file model runs: the values of its rows.
struct FileRunInput {
  const ModelFile* file = nullptr;
  std::span<const double> parameters;  // parallel to ModelFile::parameters
  std::span<const double> initial;     // parallel to ModelFile::states
  ExpressionRealisation realisation = ExpressionRealisation::kPlain;
  TimedKick kick;
};

// Precondition: the options valid and the run fits them (FileModelConfig::FitsOptions), and
// file->states.size() == N.
template <int N>
ModelRunResult RunFileModel(const FileRunInput& input, const SimulationOptions& options,
                            const ModelRecording* recording);

// Dispatch on file->states.size().
ModelRunResult RunFileModelOfSize(const FileRunInput& input, const SimulationOptions& options,
                                  const ModelRecording* recording);

}  // namespace obsverify
