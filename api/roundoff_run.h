// The round-off ensemble of one configuration as a call the front ends share (`obsverify
// roundoff` and the Python module): studies/roundoff.h over a run built from parameter text
// (api/loop_run.h), and its JSON.
#pragma once

#include <atomic>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "api/errors.h"
#include "api/loop_run.h"
#include "studies/roundoff.h"
#include "studies/spec/published_value.h"
#include "studies/work_limits.h"

namespace obsverify::api {

struct RoundoffArgs : LoopArgs {
  std::string realisations = "plain,fused,order-b,order-c";
  std::string kicks = "eo,x2,xh2";
  std::string magnitudes = "ulp,1e-15,1e-14,1e-13,1e-12";
  double scale = 1.0;
  // The departure-time design (studies/roundoff.h): uniform points, or explicit times.
  int departure_points = 10;
  std::string kick_times;         // "3.3,3.4": replaces the uniform points
  bool kick_times_given = false;  // --kick-times was given (an empty list is refused)
  std::string kick_states = "xh2";
  std::string kick_sizes = "1e-15";
  std::string kick_signs = "+,-";
  std::string match;  // "ise=0.02988,isc=3651": figures a member must reproduce jointly
  // With --match: search the departure windows (studies/departure.h) by bisection.
  bool explain = false;
  double coarse_step = 0.1;
  int threads = 0;
  bool json = false;
  WorkLimits limits = {};  // --max-runs, --max-total-steps
  // Read between batches (the Python module's Ctrl-C); once true, ComputeRoundoff throws
  // Cancelled (studies/parallel_for.h). Null: never cancelled.
  const std::atomic<bool>* stop = nullptr;
};

struct RoundoffRun {
  LoopConfig config;
  SimulationOptions options;
  std::vector<RoundoffMember> members;
  std::vector<SimulationResult> results;  // the exact run, then the members
  std::vector<char> on_invariant;         // parallel to results
  std::vector<std::string> skipped;       // realisations left out, with the reason
  std::map<std::string, PublishedValue> match;
  // Unset when there is nothing to compare: the exact run did not finish ok (failed or
  // diverged: its metrics are not numbers) or no member did; `failure` says which.
  std::optional<EnsembleSummary> summary;
  std::string failure;
  std::optional<Explanation> explanation;  // --explain
  Notes notes;  // the loop options given that have no effect (api/errors.h)
};

// Validates (UsageError on bad input, an ensemble beyond args.limits included) and runs the
// ensemble over args.threads threads.
RoundoffRun ComputeRoundoff(const RoundoffArgs& args);
// Whether run `r` reproduces every figure of `match` to its printed digits (--match).
bool MatchesJointly(const SimulationResult& r, const std::map<std::string, PublishedValue>& match);
// `obsverify roundoff --json`.
nlohmann::json RoundoffJson(const RoundoffRun& run);

}  // namespace obsverify::api
