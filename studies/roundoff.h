// Round-off sensitivity ensembles. Some published figures depend on round-off: the sign STA
// started exactly on its sliding surface (exact prior, xh(0) = x(0)) keeps eo = 0 for ever in
// exact arithmetic and, because sign(0) = 0, in our discrete loop too; an implementation whose
// observer and plant round differently leaves the surface after a few steps and chatters.
// To tell a meaningful figure from a numerical accident, the run is repeated with the initial
// observer error moved by a few units of round-off:
//   xh2(0) -> xh2(0) + delta_k,   delta_k = k eps s,   s = max(|xh2(0)|, scale),
//   eps = 2^-52,  k = +1, -1, +2, -2, ..., +members/2, -members/2,
// and the spread of each metric over the members is reported beside the unperturbed value.
#pragma once

#include <span>
#include <vector>

#include "models/loop_config.h"
#include "solvers/simulation_result.h"

namespace obsverify {

struct RoundoffOptions {
  int members = 16;    // even
  double scale = 1.0;  // rad/s
};

// The perturbation of member i (0-based): k = i/2 + 1 with sign + for even i, - for odd i.
double RoundoffPerturbation(const LoopConfig& base, const RoundoffOptions& o, int member);
std::vector<LoopConfig> RoundoffMembers(const LoopConfig& base, const RoundoffOptions& o);

struct Spread {
  double base = 0;  // the unperturbed run
  double median = 0, min = 0, max = 0, mean = 0, stddev = 0;
  double spread = 0;        // (max - min) / |median|
  bool base_inside = true;  // min <= base <= max
};

struct EnsembleSummary {
  int members = 0;
  int failed = 0;  // members that diverged or failed (left out of the statistics)
  Spread ise, itae, isc;
  // Round-off sensitive: the unperturbed value lies outside the members' range, or the members
  // disagree by more than 1e-6 relative. A figure that is not sensitive is a property of the
  // configuration; one that is, is a property of the arithmetic.
  bool sensitive = false;
};

EnsembleSummary SummariseEnsemble(const SimulationResult& base,
                                  std::span<const SimulationResult> members);

}  // namespace obsverify
