#include "studies/member_batches.h"

#include <algorithm>
#include <atomic>
#include <string>
#include <unordered_map>

#include "solvers/loop/lane_euler_sta.h"
#include "solvers/loop/simulate.h"
#include "solvers/realisations/departure_runs.h"
#include "studies/result_codec.h"

namespace obsverify {
namespace {

std::atomic<long> member_jobs_built{0};

// A member as an independent run: its batching is BatchJobs()'s (one realisation per batch
// follows from SameOptions, since a member's options differ from the base only in it).
SimulationJob MemberJob(const LoopConfig& base, const SimulationOptions& options,
                        const RoundoffMember& m) {
  member_jobs_built.fetch_add(1, std::memory_order_relaxed);
  return {m.Apply(base), m.Apply(options)};
}

}  // namespace

long MemberJobsBuilt() { return member_jobs_built.load(std::memory_order_relaxed); }

std::vector<MemberBatch> BatchMembers(const LoopConfig& base, const SimulationOptions& options,
                                      std::span<const RoundoffMember> members, int lanes) {
  std::vector<SimulationJob> jobs;
  std::vector<int> index;  // member of each job
  jobs.reserve(members.size());
  std::vector<MemberBatch> departures;            // one per realisation, in order of appearance
  std::vector<std::pair<int, Arithmetic>> where;  // job count before it, its realisation
  for (int i = 0; i < static_cast<int>(members.size()); ++i) {
    const RoundoffMember& m = members[i];
    if (m.kick.active()) {
      member_jobs_built.fetch_add(1, std::memory_order_relaxed);
      auto it = std::find_if(where.begin(), where.end(),
                             [&](const auto& w) { return w.second == m.arithmetic; });
      if (it == where.end()) {
        where.emplace_back(static_cast<int>(jobs.size()), m.arithmetic);
        departures.push_back({{}, false, true});
        it = where.end() - 1;
      }
      departures[it - where.begin()].members.push_back(i);
      continue;
    }
    jobs.push_back(MemberJob(base, options, m));
    index.push_back(i);
  }
  std::vector<MemberBatch> out;
  std::size_t d = 0;
  for (MemberBatch& b : BatchJobs(jobs, lanes)) {
    while (d < where.size() && where[d].first <= b.members.front())
      out.push_back(std::move(departures[d++]));
    for (int& j : b.members) j = index[j];
    out.push_back(std::move(b));
  }
  while (d < where.size()) out.push_back(std::move(departures[d++]));
  return out;
}

// Only the batch's own members become jobs: a batch costs its size, not the ensemble's.
std::vector<SimulationResult> RunMemberBatch(const LoopConfig& base,
                                             const SimulationOptions& options,
                                             std::span<const RoundoffMember> members,
                                             const MemberBatch& batch, int lanes) {
  if (batch.departure) {
    // The runner's base is the members' run without its kick; member i is that run with
    // kick i, bit for bit (DepartureRunner's contract).
    const RoundoffMember& first = members[batch.members.front()];
    LoopConfig b = first.Apply(base);
    b.kick = TimedKick{};
    const DepartureRunner runner(b, first.Apply(options));
    std::vector<TimedKick> kicks;
    for (int m : batch.members) kicks.push_back(members[m].kick);
    member_jobs_built.fetch_add(static_cast<long>(kicks.size()), std::memory_order_relaxed);
    return runner.Run(kicks, lanes);
  }
  std::vector<SimulationJob> jobs;
  MemberBatch local{{}, batch.lanes};
  jobs.reserve(batch.members.size());
  local.members.reserve(batch.members.size());
  for (int m : batch.members) {
    local.members.push_back(static_cast<int>(jobs.size()));
    jobs.push_back(MemberJob(base, options, members[m]));
  }
  return RunJobBatch(jobs, local, lanes);
}

static_assert(AggregateFieldCount<SimulationOptions>() == 12, "update SameOptions()");

// Every field of the options, doubles bit for bit (so that an unset NaN equals an unset NaN).
std::string OptionsBytes(const SimulationOptions& o) {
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
}

namespace {

// Two runs that LanesSupport each may share a batch exactly when their options are the same and
// so are their scheme and reference (LanesSupport of the pair): this key says both at once.
std::string LaneKey(const SimulationJob& job) {
  ByteWriter w;
  w.Enum(job.config.scheme);
  w.Enum(job.config.reference);
  return OptionsBytes(job.options) + w.Take();
}

}  // namespace

bool SameOptions(const SimulationOptions& a, const SimulationOptions& b) {
  return OptionsBytes(a) == OptionsBytes(b);
}

// At most one open batch per key (a run opens one only when none with its key has room), so the
// run joins the batch the key names: what a scan of the open batches for the first compatible
// one finds, without the scan.
std::vector<MemberBatch> BatchJobs(std::span<const SimulationJob> jobs, int lanes) {
  std::vector<MemberBatch> out;
  std::unordered_map<std::string, std::size_t> open;  // lane batches with room, by key
  for (int j = 0; j < static_cast<int>(jobs.size()); ++j) {
    const SimulationJob& job = jobs[j];
    if (!LanesSupport(std::span(&job.config, 1), job.options, nullptr)) {
      out.push_back({{j}, false});
      continue;
    }
    std::string key = LaneKey(job);
    const auto it = open.find(key);
    if (it == open.end()) {
      out.push_back({{j}, true});
      open.emplace(std::move(key), out.size() - 1);
      continue;
    }
    MemberBatch& b = out[it->second];
    b.members.push_back(j);
    if (static_cast<int>(b.members.size()) >= lanes) open.erase(it);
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
