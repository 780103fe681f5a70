// roundoff --model NAME for a registered model other than the pendulum (studies/model_roundoff.h):
// the run configured from the model's rows, every kickable state moved at t = 0 by +-m (one ulp
// to 1e-12, --magnitudes, --scale), the members run on the threads and MPI ranks, and each
// metric's ensemble statistics and class.
#pragma once

#include <CLI/CLI.hpp>

#include "cli/cli_util.h"
#include "cli/model_options.h"
#include "cli/roundoff_command.h"

namespace obsverify::cli {

int RunModelRoundoff(const CLI::App& sub, const ModelArgs& model, const RoundoffArgs& args,
                     Notes* notes);

}  // namespace obsverify::cli
