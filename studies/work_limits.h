// Limits on the size of one command's work (docs/cli.md §1, docs/study_format.md "Limits"):
// the number of simulations (an ensemble's members, a map's points times their members) and the
// total number of grid steps over them (T / dt summed over every run). Both are counted from the
// options before anything is allocated or run, so that a typo (a thousand kick sizes on a
// 100 x 100 map) is one error line instead of hours and an exhausted memory.
#pragma once

#include <string>

#include "solvers/simulation_options.h"

namespace obsverify {

// The defaults: every embedded study together takes 1/281 and 1/33 of them
// (docs/study_format.md, "Limits of the work").
inline constexpr long kDefaultMaxRuns = 2'000'000;
inline constexpr long kDefaultMaxTotalSteps = 20'000'000'000L;

struct WorkLimits {
  long runs = kDefaultMaxRuns;               // simulations; raised by --max-runs
  long total_steps = kDefaultMaxTotalSteps;  // sum of T / dt; raised by --max-total-steps
  // True when both are >= 1; `error` names the field otherwise.
  bool IsValid(std::string* error) const;
};

// The grid steps of one run: T / dt for a run with a fixed step; 0 without one (an adaptive
// solver's steps are bounded per run by max_steps instead) or for options that do not validate.
double GridStepsOf(const SimulationOptions& o);

// A count of simulations and steps, in doubles so that no product overflows.
struct WorkCount {
  double runs = 0, steps = 0;
  // n runs of these options.
  void Add(double n, const SimulationOptions& o) {
    runs += n;
    steps += n * GridStepsOf(o);
  }
  void Add(const WorkCount& w) {
    runs += w.runs;
    steps += w.steps;
  }
};

// True when `w` is within `limits`; otherwise `error` says which limit, by how much, and the
// option that raises it ("1.2e+08 simulations, more than the limit of 2000000 (--max-runs
// raises it)").
bool WithinLimits(const WorkCount& w, const WorkLimits& limits, std::string* error);

}  // namespace obsverify
