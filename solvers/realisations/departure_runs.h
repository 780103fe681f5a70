// Departure sweeps (docs/model.md §4, "Kicks at a time"): members of one run that differ only
// in a kick at a time share the run up to the kick. The nominal (unkicked) run is computed once,
// in lanes, and kept every `checkpoint_every` grid steps as a copy of the lane batch's whole
// state; a batch of members resumes from the last checkpoint at or before its earliest kick, so
// a sweep over the departure time costs the part of each run after its kick.
#pragma once

#include <atomic>
#include <memory>
#include <span>
#include <vector>

#include "models/loop_config.h"
#include "solvers/simulation_options.h"
#include "solvers/simulation_result.h"

namespace obsverify {

class LaneDepartures;

// Members of one run that differ only in a kick at a time share the run up to the kick.
class DepartureRunner {
 public:
  // base.kick must be inactive (otherwise nominal() and every member fail, saying so).
  // checkpoint_every: grid steps between kept checkpoints of the nominal (unkicked) run;
  // memory is (n / checkpoint_every) checkpoints of one lane batch (a few kB each).
  DepartureRunner(const LoopConfig& base, const SimulationOptions& options,
                  long checkpoint_every = 256);
  ~DepartureRunner();
  DepartureRunner(const DepartureRunner&) = delete;
  DepartureRunner& operator=(const DepartureRunner&) = delete;

  // Result i is bit for bit Simulate(base with kick = kicks[i], options), every field, path
  // facts included. Lane batches (where LanesSupport: euler, plain/order-b/order-c/vector, the
  // STA schemes) of up to `lanes` kicks (at most 8, the checkpoints' width) resume from the
  // nominal's checkpoint at or before their earliest kick step; anything else (fused, the I&I,
  // other solvers) runs Simulate() member by member. A kick at or after the step at which the
  // nominal diverged gives the nominal's result (the run ends before it). Thread-safe: several
  // Run() calls may share one runner.
  std::vector<SimulationResult> Run(std::span<const TimedKick> kicks, int lanes = 8) const;
  // The unkicked run (Simulate(base, options)).
  const SimulationResult& nominal() const { return nominal_; }
  // Grid steps advanced so far, the nominal's included, lanes counted once per batch.
  long StepsRun() const { return steps_run_.load(); }

 private:
  LoopConfig base_;
  SimulationOptions options_;
  std::unique_ptr<const LaneDepartures> lanes_;  // null: member by member
  SimulationResult nominal_;
  mutable std::atomic<long> steps_run_{0};
};

}  // namespace obsverify
