// Replay of a rig log (docs/model.md §5): the recorded (counts -> rad, duty)
// sequence through every observer and every solver, and the rig model under the recorded input.
//
// Observer runs (sta-sign, sta-bl, ii): the observer is driven by the logged position y_k and
// the logged duty u_k, both held over [t_k, t_{k+1}), and advanced over each interval with the
// named solver. "euler" is one explicit Euler step per sample, i.e. the observer exactly as it
// runs on the rig at the log rate; "rk4" one classical RK4 step per sample; dopri5,
// cash-karp54, cvode-bdf and cvode-adams integrate the same held-input observer to their
// tolerances (SystemAdvancer, restarted at each sample), and so show what the rig's Euler
// discretisation of the observer changes. (The sign STA's right-hand side is discontinuous at
// eo = 0: an accurate solver resolves its chattering inside each interval, at a cost.) At each
// sample the run records the velocity estimate and the duty the law of docs/model.md §1.3 would
// send with it (replayed control). The "fd" run is the plain backward difference (y_k - y_{k-1})/dt
// with the friction prior (b, c) in the law.
//
// Model runs ("model"): the tanh rig model J q'' + b q' + c tanh(vt q') = u with the input held
// between samples and delayed by the log's latency, from the logged position and smoothed
// velocity at t_0 (or ReplayOptions::initial_velocity), with each solver; its position is
// compared with the log.
//
// Every run reports the log's ISE, ITAE, ISC (the same for all runs: they are the log's), the
// agreement of its velocity with an offline smoothed derivative of the log, and the energy of
// a control signal in the paper's bands (from spectrum_from on): the replayed control for
// observer runs, the logged duty for model runs.
#pragma once

#include <array>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "models/control_law.h"
#include "models/plant.h"
#include "replay/rig_log.h"
#include "replay/smoothed_derivative.h"
#include "solvers/simulation_result.h"
#include "studies/spectrum.h"

namespace obsverify {

struct ReplayOptions {
  // Model and controller; unset values come from the log's metadata, then from the paper's
  // rig (kPaperRig, models/rig_parameters.h).
  std::optional<double> J, b, c, vt, kp, kv, L, nu, k1;
  std::optional<std::array<double, 2>> gamma, thh_0, prior;
  std::vector<std::string> observers{"sta-sign", "sta-bl", "sta-implicit", "ii", "fd"};
  std::vector<std::string> solvers;  // empty: DefaultReplaySolvers()
  // Model runs start from the logged position and this velocity; default the smoothed
  // derivative at t_0 (one-sided there, so only approximate; a log known to start at rest
  // should say 0).
  std::optional<double> initial_velocity;
  double spectrum_from = 2;  // s, as the paper's spectrum figure
  SmoothingOptions smoothing{0.05, 3};
  double rtol = 1e-8, atol = 1e-10;  // adaptive solvers and CVODE
  long max_steps = 20'000;           // per sample interval (adaptive solvers and CVODE)

  bool IsValid(std::string* error) const;
};

// Solvers replay can use on a held-input interval: euler, rk4 (one step per sample) and every
// SystemAdvancer solver (dopri5, cash-karp54, cvode-bdf, cvode-adams).
std::vector<std::string> ReplaySolvers();
// The default set: euler at the log rate, rk4, dopri5, cvode-bdf.
std::vector<std::string> DefaultReplaySolvers();

struct ReplayRun {
  std::string observer;  // sta-sign, sta-bl, sta-implicit, ii, fd, model
  std::string solver;    // euler, rk4, ...; "none" for fd
  SimulationStatus status = SimulationStatus::kNotRun;
  std::string message;
  // Velocity against the smoothed derivative of the logged position (samples away from the
  // smoothing window's reach of the ends).
  // NaN (null in JSON) until a run completes: a failed run has no metrics.
  double velocity_rms_error = std::numeric_limits<double>::quiet_NaN(),
         velocity_max_error = std::numeric_limits<double>::quiet_NaN();
  // Model runs: position against the log.
  std::optional<double> position_rms_error, position_max_error;
  // Observer runs with a reference: the replayed control.
  std::optional<double> control_rms_vs_log;  // rms(replayed - logged duty)
  std::optional<double> isc_replayed;
  std::optional<SpectrumBands> bands;  // none for an observer run without a reference
  SolverStatistics stats;
};

struct ReplayResult {
  std::size_t samples = 0;
  double sample_period = 0, t_begin = 0, t_end = 0;
  long latency_samples = 0;
  PlantParams model;
  ControlGains gains;
  double L = 0, nu = 0, k1 = 0;
  std::array<double, 2> gamma{}, thh_0{}, prior{};
  std::optional<Metrics> log_metrics;  // ISE, ITAE, ISC of the log (needs a reference)
  SpectrumBands log_bands;             // logged duty from spectrum_from on
  std::vector<ReplayRun> runs;
};

// Precondition: options.IsValid().
ReplayResult Replay(const RigLog& log, const ReplayOptions& options);

}  // namespace obsverify
