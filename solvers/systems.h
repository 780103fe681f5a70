// solvers/systems/: the model registry (docs/extending.md) and every model as a system of the
// solvers (solvers/integrators.h).
//
//   Model, ModelConfig, the registry, OBSVERIFY_REGISTER_MODEL   systems/model_registry.h
//   a ModelConfig over a model's own struct and rows             systems/table_model_config.h
//   the built-in models: "pendulum" (the paper's loop), "relay"  systems/pendulum_model.h,
//                                                                relay_model.h
//   a model file as a model                                      systems/file_model.h,
//                                                                file_system.h,
//                                                                file_model_runs.h
#pragma once

#include "solvers/systems/model_registry.h"
#include "solvers/systems/table_model_config.h"
