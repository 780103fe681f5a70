#include "solvers/realisations/departure_runs.h"

#include <algorithm>
#include <string>

#include "solvers/loop/lane_euler_sta.h"
#include "solvers/loop/simulate.h"

namespace obsverify {
namespace {

LoopConfig WithKick(LoopConfig c, const TimedKick& kick) {
  c.kick = kick;
  return c;
}

}  // namespace

DepartureRunner::DepartureRunner(const LoopConfig& base, const SimulationOptions& options,
                                 long checkpoint_every)
    : base_(base), options_(options) {
  if (base.kick.active()) {
    nominal_.status = SimulationStatus::kFailed;
    nominal_.message = "a departure run's base configuration must have no kick";
    return;
  }
  long steps = 0;
  lanes_ = MakeLaneDepartures(base, options, std::max(1L, checkpoint_every), &steps);
  if (lanes_ != nullptr) {
    nominal_ = lanes_->nominal();
  } else {
    nominal_ = Simulate(base, options);
    steps = nominal_.stats.steps;
  }
  steps_run_ = steps;
}

DepartureRunner::~DepartureRunner() = default;

std::vector<SimulationResult> DepartureRunner::Run(std::span<const TimedKick> kicks,
                                                   int lanes) const {
  std::vector<SimulationResult> out(kicks.size());
  if (base_.kick.active()) {
    std::fill(out.begin(), out.end(), nominal_);
    return out;
  }
  // Members that need a run of their own, in the order of their kick steps, so that a batch's
  // kicks lie close together and its resume point is late.
  std::vector<std::size_t> todo;
  std::vector<long> step(kicks.size(), 0);
  for (std::size_t i = 0; i < kicks.size(); ++i) {
    if (!kicks[i].active()) {  // the unkicked member is the nominal run
      out[i] = nominal_;
      continue;
    }
    const LoopConfig c = WithKick(base_, kicks[i]);
    std::string error;
    if (lanes_ == nullptr || !ResolveConfig(c, options_).IsValid(&error) ||
        !KickFitsOptions(c.kick, options_, &error)) {
      out[i] = Simulate(c, options_);  // member by member; an invalid kick fails here
      steps_run_ += out[i].stats.steps;
      continue;
    }
    step[i] = KickStep(kicks[i].t, options_.dt);
    // The nominal ended (diverged) before this kick: so does the member.
    if (step[i] >= nominal_.stats.steps) {
      out[i] = nominal_;
      continue;
    }
    todo.push_back(i);
  }
  std::stable_sort(todo.begin(), todo.end(),
                   [&](std::size_t a, std::size_t b) { return step[a] < step[b]; });
  const std::size_t width = static_cast<std::size_t>(std::clamp(lanes, 1, kDepartureLanes));
  std::vector<TimedKick> batch;
  for (std::size_t b = 0; b < todo.size(); b += width) {
    const std::size_t m = std::min(width, todo.size() - b);
    batch.clear();
    for (std::size_t j = 0; j < m; ++j) batch.push_back(kicks[todo[b + j]]);
    long steps = 0;
    std::vector<SimulationResult> r = lanes_->RunBatch(batch, &steps);
    steps_run_ += steps;
    for (std::size_t j = 0; j < m; ++j) out[todo[b + j]] = std::move(r[j]);
  }
  return out;
}

}  // namespace obsverify
