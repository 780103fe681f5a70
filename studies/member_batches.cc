#include "studies/member_batches.h"

#include "solvers/lane_euler_sta.h"
#include "solvers/simulate.h"

namespace obsverify {
namespace {

// Whether member m runs in lanes: a realisation the kernel reproduces bit for bit (vector is
// the kernel's own and batches as well).
bool InLanes(const LoopConfig& base, const SimulationOptions& options, const RoundoffMember& m) {
  const LoopConfig c = m.Apply(base);
  return LanesSupport(std::span(&c, 1), m.Apply(options), nullptr);
}

}  // namespace

std::vector<MemberBatch> BatchMembers(const LoopConfig& base, const SimulationOptions& options,
                                      std::span<const RoundoffMember> members, int lanes) {
  std::vector<MemberBatch> out;
  for (int m = 0; m < static_cast<int>(members.size()); ++m) {
    if (!InLanes(base, options, members[m])) {
      out.push_back({{m}, false});
      continue;
    }
    // Join the open batch of the same realisation if it has room: a batch holds one
    // realisation (the kernel is instantiated per realisation).
    MemberBatch* open = nullptr;
    for (MemberBatch& b : out)
      if (b.lanes && static_cast<int>(b.members.size()) < lanes &&
          members[b.members.front()].arithmetic == members[m].arithmetic)
        open = &b;
    if (open != nullptr) {
      open->members.push_back(m);
    } else {
      out.push_back({{m}, true});
    }
  }
  return out;
}

void RunMemberBatch(const LoopConfig& base, const SimulationOptions& options,
                    std::span<const RoundoffMember> members, const MemberBatch& batch,
                    std::span<SimulationResult> results, int lanes) {
  if (!batch.lanes) {
    for (int m : batch.members)
      results[m] = Simulate(members[m].Apply(base), members[m].Apply(options));
    return;
  }
  std::vector<LoopConfig> configs;
  for (int m : batch.members) configs.push_back(members[m].Apply(base));
  const SimulationOptions o = members[batch.members.front()].Apply(options);
  std::vector<SimulationResult> r =
      lanes > 8 ? SimulateLanes<16>(configs, o) : SimulateLanes<8>(configs, o);
  for (std::size_t i = 0; i < r.size(); ++i) results[batch.members[i]] = std::move(r[i]);
}

}  // namespace obsverify
