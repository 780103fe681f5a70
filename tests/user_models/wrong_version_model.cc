// A model compiled against another model interface version (tests/user_model_test.cc): its
// registration is refused, and the command line it is linked into exits 2 before any command.
#include "solvers/systems/model_registry.h"

// As if the model's headers were those of the next interface version.
#undef OBSVERIFY_MODEL_API_VERSION
#define OBSVERIFY_MODEL_API_VERSION (::obsverify::kModelApiVersion + 1)

namespace user_test {

const obsverify::Model& WrongVersionModel() {
  static const obsverify::Model model = [] {
    obsverify::Model m;
    m.name = "wrong_version";
    m.description = "registered with another model interface version";
    return m;
  }();
  return model;
}

}  // namespace user_test

OBSVERIFY_REGISTER_MODEL(user_test::WrongVersionModel);
