// RunFileModel for files of 3 state(s): one size per translation unit
// (solvers/systems/file_model_runs.h).
#include "solvers/systems/file_model_run.h"

namespace obsverify {
template ModelRunResult RunFileModel<3>(const FileRunInput&, const SimulationOptions&,
                                        const ModelRecording*);
}  // namespace obsverify
