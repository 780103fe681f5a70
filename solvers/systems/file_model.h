// A model file (models/model_file.h) as a Model of the registry (solvers/systems/model_registry.h):
// its parameters become rows (each declared parameter, the initial value <state>_0 of every
// state, and `arithmetic`, the evaluator's realisation), its states, outputs and metrics are
// the Model's, and a run goes through SimulateSystem on every solver (docs/model_files.md,
// "Running a model file"):
//   - the Jacobian (rosenbrock4, CVODE's Newton) by forward-mode differentiation of the same
//     expressions;
//   - CVODE locates every switch site reachable from the equations as a root and restarts
//     with the new side held; with a declared sliding surface it follows Filippov sliding on it;
//   - `arithmetic = "fma"` runs the fused realisation, so a round-off ensemble has
//     realisations beside its plain members.
#pragma once

#include <memory>
#include <string>

#include "models/model_file.h"
#include "solvers/systems/model_registry.h"

namespace obsverify {

// The Model of a loaded file, owning the file (every string_view of the Model points into it).
// Not registered: tests and the benchmark use it directly.
std::shared_ptr<const Model> MakeFileModel(std::shared_ptr<const ModelFile> file);

// Loads `path` (once per canonical path in a process), registers its Model under the file's
// [model] name and returns it. nullptr with a one-line error: the load's own (file:line:
// expression), or the name taken by another model.
const Model* LoadFileModel(const std::string& path, std::string* error);

}  // namespace obsverify
