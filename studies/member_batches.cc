#include "studies/member_batches.h"

#include <algorithm>

#include "solvers/lane_euler_sta.h"
#include "solvers/simulate.h"
#include "studies/result_codec.h"

namespace obsverify {
namespace {

// The members as independent runs: a member's batching is BatchJobs()'s (one realisation per
// batch follows from SameOptions, since a member's options differ from the base only in it).
std::vector<SimulationJob> MemberJobs(const LoopConfig& base, const SimulationOptions& options,
                                      std::span<const RoundoffMember> members) {
  std::vector<SimulationJob> jobs;
  jobs.reserve(members.size());
  for (const RoundoffMember& m : members) jobs.push_back({m.Apply(base), m.Apply(options)});
  return jobs;
}

}  // namespace

std::vector<MemberBatch> BatchMembers(const LoopConfig& base, const SimulationOptions& options,
                                      std::span<const RoundoffMember> members, int lanes) {
  return BatchJobs(MemberJobs(base, options, members), lanes);
}

void RunMemberBatch(const LoopConfig& base, const SimulationOptions& options,
                    std::span<const RoundoffMember> members, const MemberBatch& batch,
                    std::span<SimulationResult> results, int lanes) {
  std::vector<SimulationResult> r = RunJobBatch(MemberJobs(base, options, members), batch, lanes);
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
                                          const MemberBatch& batch, int lanes,
                                          std::span<const Recording* const> recordings) {
  if (!batch.lanes) {
    std::vector<SimulationResult> out;
    for (std::size_t i = 0; i < batch.members.size(); ++i) {
      const SimulationJob& job = jobs[batch.members[i]];
      out.push_back(
          Simulate(job.config, job.options, i < recordings.size() ? recordings[i] : nullptr));
    }
    return out;
  }
  std::vector<LoopConfig> configs;
  for (int j : batch.members) configs.push_back(jobs[j].config);
  const SimulationOptions& o = jobs[batch.members.front()].options;
  return lanes > 8 ? SimulateLanes<16>(configs, o, recordings)
                   : SimulateLanes<8>(configs, o, recordings);
}

void Encode(ByteWriter& w, const BatchResults& b) { Encode(w, b.results); }
void Decode(ByteReader& r, BatchResults* b) { Decode(r, &b->results); }

}  // namespace obsverify
