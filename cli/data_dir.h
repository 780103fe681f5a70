// The data folder is the front ends' shared one (api/data_dir.h), named here too.
#pragma once

#include "api/data_dir.h"

namespace obsverify::cli {

using api::DefaultDataDir;

}  // namespace obsverify::cli
