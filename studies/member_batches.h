// Units of work of one round-off ensemble (studies/roundoff.h): the members that the lane kernel
// runs bit for bit like the scalar loop (solvers/lane_euler_sta.h: plain, order-b, order-c on the
// STA schemes under Euler) are grouped, realisation by realisation and in member order, into
// batches of up to `lanes` members that advance together; every other member (fused, the I&I,
// other solvers) is a batch of its own and runs through Simulate(). The results are therefore
// those of the members run one by one, whatever the batching or the thread count.
#pragma once

#include <span>
#include <vector>

#include "models/loop_config.h"
#include "solvers/simulation_options.h"
#include "solvers/simulation_result.h"
#include "studies/roundoff.h"

namespace obsverify {

// The default lane width of the ensembles (bench/lanes_benchmark.cc measures 8 and 16).
inline constexpr int kEnsembleLanes = 8;

struct MemberBatch {
  std::vector<int> members;  // indices into the member list, ascending
  bool lanes = false;        // run in lanes; otherwise one member through Simulate()
};

// Every member lands in exactly one batch; batches are in member order. lanes: 8 or 16.
std::vector<MemberBatch> BatchMembers(const LoopConfig& base, const SimulationOptions& options,
                                      std::span<const RoundoffMember> members,
                                      int lanes = kEnsembleLanes);

// Simulates the batch's members: results[m] = Simulate(members[m].Apply(base),
// members[m].Apply(options)) for every m of the batch; results holds one slot per member.
void RunMemberBatch(const LoopConfig& base, const SimulationOptions& options,
                    std::span<const RoundoffMember> members, const MemberBatch& batch,
                    std::span<SimulationResult> results, int lanes = kEnsembleLanes);

}  // namespace obsverify
