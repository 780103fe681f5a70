// One run with the per-sample facts that its metrics do not show: how many grid samples the
// law saturated at, and whether an STA run stayed on the exact invariant eo = 0 (docs/model.md
// §1.4), where the observer reproduces the plant bit for bit and the STA collapses onto the
// nominal loop. A figure of such a run is a property of that non-generic set, which round-off
// in another implementation leaves (studies/roundoff.h).
#pragma once

#include <span>
#include <vector>

#include "models/loop_config.h"
#include "solvers/simulation_options.h"
#include "solvers/simulation_result.h"
#include "studies/member_batches.h"

namespace obsverify {

struct WatchedRun {
  SimulationResult result;
  long saturated_samples = 0;  // grid samples with |u_raw| > u_max
  bool on_invariant = false;   // STA: eo == 0 exactly at every sample of a completed run
};

WatchedRun SimulateWatched(const LoopConfig& config, const SimulationOptions& options);

// The runs of one batch of BatchJobs() (studies/member_batches.h), in the order of
// batch.members: SimulateWatched() for the jobs with watched[j], Simulate() for the others
// (their saturated_samples stays 0), bit for bit, run in lanes where batch.lanes (each watched
// lane counts its saturated samples from its own recording, as the scalar run does).
std::vector<WatchedRun> SimulateWatchedBatch(std::span<const SimulationJob> jobs,
                                             const std::vector<bool>& watched,
                                             const MemberBatch& batch, int lanes = kEnsembleLanes);

}  // namespace obsverify
