// The boundary of the fused realisation (docs/model.md §4): the closed loop compiled a second
// time, with FMA contraction, in the object library obsverify_fused (solvers/CMakeLists.txt).
// Only builtin and standard types cross it, never a type or function of the project: the fused
// objects hold their own copy of the model and the Euler loop in obsverify_fused::, so a project
// type would be two distinct types on the two sides. The namespace's name is not the token that
// the fused build renames, so both sides see this one. Used by
// solvers/realisations/simulate_arith.cc only.
#pragma once

#include <cstddef>
#include <string>

namespace obsverify_fused_abi {

// Trajectory samples out of the fused loop: outputs are (e1, u, u_raw, v) as in LoopOutputs,
// x the closed-loop state of length n.
struct Sink {
  double every = 0;
  void* context = nullptr;
  void (*fn)(void* context, double t, const double* outputs, const double* x,
             std::size_t n) = nullptr;
};

struct Input {
  // The resolved, valid LoopConfig as its object representation (it is trivially copyable and
  // both sides compile it from the same header).
  const std::byte* config = nullptr;
  std::size_t config_size = 0;
  double dt = 0, T = 0, t_from = 0, divergence_bound = 0;
  // The window of the sup metrics (SimulationOptions::sup_from, resolved: never NaN).
  double sup_from = 0;
  // Without a sink the run takes its path facts (solvers/integrators/path_metrics.h) itself, from
  // every sample, as Simulate() would from a recording of them: the accumulator has no product, so
  // contraction cannot change it, and each sample no longer crosses this boundary.
  const Sink* sink = nullptr;  // optional
};

struct Output {
  int status = 0;  // SimulationStatus as an integer
  std::string message;
  double t_end = 0, diverged_at = 0;
  double ise = 0, itae = 0, isc = 0;
  long steps = 0, rhs_evals = 0;
  // The path facts, taken when Input::sink is null and the run ended ok.
  bool has_path = false;
  double eo_sup = 0, e2_sup = 0, u_tv = 0;
  bool on_invariant = false;
  // The departure from the invariant (PathMetrics, docs/model.md §4).
  bool started_on_invariant = false;
  double departed_at = 0, eo_departed_at = 0, time_off_invariant = 0;
};

// One explicit Euler run of the configured loop in the fused arithmetic. Precondition:
// CpuHasFma() (solvers/realisations/arithmetic.h); the caller checks it.
Output RunFusedEuler(const Input& in);

}  // namespace obsverify_fused_abi
