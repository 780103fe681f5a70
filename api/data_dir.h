// Where the paper's data files live: $OBSVERIFY_DATA if set, else the data/ folder of the
// source tree this binary was built from (compiled in), overridable with --data.
#pragma once

#include <cstdlib>
#include <string>

namespace obsverify::api {

inline std::string DefaultDataDir() {
  if (const char* env = std::getenv("OBSVERIFY_DATA"); env != nullptr && *env != '\0') return env;
  return OBSVERIFY_DEFAULT_DATA_DIR;
}

}  // namespace obsverify::api
