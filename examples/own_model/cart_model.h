// The cart of cart_loop.h as a registered model "cart_cpp" (docs/cli.md, "Your own C++
// models"): its parameters as rows, named like those of the model file cart.toml, so that the
// two routes take the same keys and flags and report the same metrics.
#pragma once

#include "solvers/systems/model_registry.h"

namespace own_model {

// The model; OBSVERIFY_REGISTER_MODEL(CartModel) in cart_model.cc puts it on the command line.
const obsverify::Model& CartModel();

}  // namespace own_model
