// obsverify roundoff: the command's options over the shared call (api/roundoff_run.h), named
// here too.
#pragma once

#include "api/roundoff_run.h"
#include "studies/work_limits.h"

namespace CLI {
class App;
}  // namespace CLI

namespace obsverify::cli {

using api::ComputeRoundoff;
using api::MatchesJointly;
using api::RoundoffArgs;
using api::RoundoffJson;
using api::RoundoffRun;

// The options --max-runs and --max-total-steps (roundoff, study, map: docs/cli.md §1).
void AddWorkLimitOptions(CLI::App* sub, WorkLimits* limits);

}  // namespace obsverify::cli
