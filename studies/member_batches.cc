#include "studies/member_batches.h"

#include <algorithm>

#include "solvers/lane_euler_sta.h"
#include "solvers/simulate.h"
#include "studies/result_codec.h"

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

static_assert(AggregateFieldCount<SimulationOptions>() == 12, "update SameOptions()");

bool SameOptions(const SimulationOptions& a, const SimulationOptions& b) {
  const auto bytes = [](const SimulationOptions& o) {
    ByteWriter w;
    w.Str(o.solver);
    w.F64(o.dt);
    w.F64(o.T);
    w.F64(o.t_from);
    w.F64(o.sup_from);
    w.F64(o.rtol);
    w.F64(o.atol);
    w.Str(o.plant_solver);
    w.I64(o.max_steps);
    w.F64(o.divergence_bound);
    w.Enum(o.arithmetic);
    w.Enum(o.jacobian);
    return w.Take();
  };
  return bytes(a) == bytes(b);
}

std::vector<MemberBatch> BatchJobs(std::span<const SimulationJob> jobs, int lanes) {
  std::vector<MemberBatch> out;
  std::vector<std::size_t> open;  // lane batches with room, oldest first
  for (int j = 0; j < static_cast<int>(jobs.size()); ++j) {
    const SimulationJob& job = jobs[j];
    if (!LanesSupport(std::span(&job.config, 1), job.options, nullptr)) {
      out.push_back({{j}, false});
      continue;
    }
    bool joined = false;
    for (std::size_t k = 0; k < open.size() && !joined; ++k) {
      MemberBatch& b = out[open[k]];
      const SimulationJob& first = jobs[b.members.front()];
      const LoopConfig pair[] = {first.config, job.config};
      if (!SameOptions(first.options, job.options) || !LanesSupport(pair, first.options, nullptr))
        continue;
      b.members.push_back(j);
      if (static_cast<int>(b.members.size()) >= lanes) open.erase(open.begin() + k);
      joined = true;
    }
    if (!joined) {
      out.push_back({{j}, true});
      open.push_back(out.size() - 1);
    }
  }
  return out;
}

std::vector<SimulationResult> RunJobBatch(std::span<const SimulationJob> jobs,
                                          const MemberBatch& batch, int lanes) {
  if (!batch.lanes) {
    std::vector<SimulationResult> out;
    for (int j : batch.members) out.push_back(Simulate(jobs[j].config, jobs[j].options));
    return out;
  }
  std::vector<LoopConfig> configs;
  for (int j : batch.members) configs.push_back(jobs[j].config);
  const SimulationOptions& o = jobs[batch.members.front()].options;
  return lanes > 8 ? SimulateLanes<16>(configs, o) : SimulateLanes<8>(configs, o);
}

void Encode(ByteWriter& w, const BatchResults& b) { Encode(w, b.results); }
void Decode(ByteReader& r, BatchResults* b) { Decode(r, &b->results); }

}  // namespace obsverify
