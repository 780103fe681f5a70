// Units of work of one round-off ensemble (studies/roundoff.h): the members that the lane kernel
// runs bit for bit like the scalar loop (solvers/loop/lane_euler_sta.h: plain, order-b, order-c on
// the STA schemes under Euler) are grouped, realisation by realisation and in member order, into
// batches of up to `lanes` members that advance together; every other member (fused, the I&I,
// other solvers) is a batch of its own and runs through Simulate(). The results are therefore
// those of the members run one by one, whatever the batching or the thread count.
#pragma once

#include <span>
#include <string>
#include <vector>

#include "models/loop_config.h"
#include "solvers/integrators/trajectory.h"
#include "solvers/simulation_options.h"
#include "solvers/simulation_result.h"
#include "studies/byte_codec.h"
#include "studies/roundoff.h"

namespace obsverify {

// The default lane width of the ensembles (bench/lanes_benchmark.cc measures 8 and 16).
inline constexpr int kEnsembleLanes = 8;

struct MemberBatch {
  std::vector<int> members;  // indices into the member list, ascending
  bool lanes = false;        // run in lanes; otherwise one member through Simulate()
  // Members kicked during the run (RoundoffMember::kick), all of one realisation: they share
  // the run up to their kicks (solvers/realisations/departure_runs.h), so they form one batch.
  bool departure = false;
};

// Every member lands in exactly one batch; batches are in member order, the departure batch of
// a realisation where its first departure member stands. lanes: 8 or 16. The
// members are batched as the independent runs (m.Apply(base), m.Apply(options)) by BatchJobs()
// below, which keeps one realisation to a batch.
std::vector<MemberBatch> BatchMembers(const LoopConfig& base, const SimulationOptions& options,
                                      std::span<const RoundoffMember> members,
                                      int lanes = kEnsembleLanes);

// Simulates the batch's members, in the order of batch.members: result i is
// Simulate(members[m].Apply(base), members[m].Apply(options)) for m = batch.members[i]. Only the
// batch's members are built into runs, so running every batch costs the ensemble's size once.
std::vector<SimulationResult> RunMemberBatch(const LoopConfig& base,
                                             const SimulationOptions& options,
                                             std::span<const RoundoffMember> members,
                                             const MemberBatch& batch, int lanes = kEnsembleLanes);

// How many member runs BatchMembers() and RunMemberBatch() have built so far, over all threads:
// one per member each handles (the measure of their planning work that the tests check).
long MemberJobsBuilt();

// One independent run: a map's point or one of its members (studies/map.h), a sweep's point.
struct SimulationJob {
  LoopConfig config;
  SimulationOptions options;
};

// Batches of independent runs (a map's, an ensemble's members through BatchMembers()): a run that
// the lane kernel reproduces bit for bit (LanesSupport) joins the open batch whose first run has
// the same scheme and reference and options equal in every field, bit for bit, while it has
// fewer than `lanes` runs; any other run is a batch of its own. The batches are in job order
// and every job lands in exactly one. lanes: 8 or 16.
std::vector<MemberBatch> BatchJobs(std::span<const SimulationJob> jobs, int lanes = kEnsembleLanes);

// The batch's results, in the order of batch.members: Simulate(jobs[j].config, jobs[j].options,
// recordings[i]) for the i-th job j of the batch, bit for bit, run in lanes where batch.lanes.
// recordings is empty or holds one optional recording per job of the batch, in batch order.
std::vector<SimulationResult> RunJobBatch(std::span<const SimulationJob> jobs,
                                          const MemberBatch& batch, int lanes = kEnsembleLanes,
                                          std::span<const Recording* const> recordings = {});

// Whether two runs' options agree in every field, doubles bit for bit (so that an unset NaN
// equals an unset NaN): the condition for sharing a lane batch.
bool SameOptions(const SimulationOptions& a, const SimulationOptions& b);
// Every field of the options, doubles bit for bit: the bytes SameOptions compares.
std::string OptionsBytes(const SimulationOptions& o);

// A batch's results with their codec (studies/byte_codec.h), for DistributedFor.
struct BatchResults {
  std::vector<SimulationResult> results;
};
void Encode(ByteWriter& w, const BatchResults& b);
void Decode(ByteReader& r, BatchResults* b);

}  // namespace obsverify
