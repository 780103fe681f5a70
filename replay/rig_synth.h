// Synthesised rig logs: the non-ideal rig plant (models/rig_plant.h) under the paper's
// identification protocol or its closed-loop tracking protocol, sampled as the rig samples it.
//
// Per sample k (t_k = k dt, 500 Hz by default):
//   counts_k = floor(qm(t_k) cpr / 2 pi + phase)          encoder quantisation (random phase)
//   duty_k   = the protocol's duty, or the controller's: the observer's estimate from z_k,
//              the law of docs/model.md §1.3 on the identified model, saturated to [-1, 1]; then
//              one explicit Euler step of the observer with (y_k, duty_k) (the rig's 500 Hz loop)
//   the plant receives duty_{k - latency} + d_k over [t_k, t_{k+1})   latency, disturbance
//   and is integrated with `substeps` RK4 steps per sample.
//   logged duty_k = duty_k + n_k, n_k ~ N(0, duty_noise_std^2)   what a driver that logs the
//              MEASURED duty records (0: the commanded duty itself); the plant still receives
//              the commanded duty_{k - latency}, so the log's `latency` keeps its meaning.
// Everything random (encoder phase, initial backlash position, d_k ~ N(0, s^2)) comes from one
// mt19937_64 seeded with `seed` and a Box–Muller transform written out here, so a seed gives the
// same bytes on every platform with the same libm. The measured-duty noise n_k has a stream of
// its own (seeded from `seed`), so adding it changes the logged duty and nothing else.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "models/control_law.h"
#include "models/loop_config.h"
#include "models/rig_parameters.h"
#include "models/rig_plant.h"
#include "replay/rig_log.h"
#include "solvers/simulation_result.h"

namespace obsverify {

enum class RigExperiment { kIdentification, kTracking };

struct RigSynthOptions {
  RigExperiment experiment = RigExperiment::kTracking;
  // The plant: J, b, c of the tanh model and the non-idealities around them (paper defaults).
  RigPlantParams plant;
  double vt = kPaperRig.vt;  // tanh sharpness of the model the controller uses
  // Sampling and actuation.
  double sample_period = 0.002;    // 500 Hz
  double counts_per_rev = 8384;    // Pololu 37D, 131:1
  int latency_samples = 1;         // paper: 2.000 +- 0.057 ms round trip
  double disturbance_std = 0.002;  // duty-equivalent torque noise per sample
  double duty_noise_std = 0;       // noise of the logged (measured) duty around the command
  int substeps = 20;               // RK4 steps of the plant per sample (0.1 ms at 500 Hz)
  std::uint64_t seed = 1;

  // Tracking: xd = sin t + sin 3t / 3 + sin 5t / 5 over [0, T] (paper section "Protocol").
  Scheme scheme = Scheme::kStaSign;
  ControlGains gains{kPaperRig.kp, kPaperRig.kv};
  double L = kPaperRig.L;
  double nu = kPaperRig.nu;
  double k1 = kPaperRig.k1;
  std::array<double, 2> gamma = kPaperRig.gamma;
  std::array<double, 2> thh_0 = kPaperRig.thh_0;
  std::optional<std::array<double, 2>> prior;  // STA prior, default (b, c)
  double T = 12;

  // Identification (paper: Phase A staircase of constant duty levels in both directions,
  // Phase B sinusoids at three frequencies).
  int levels = 6;   // duty magnitudes, evenly spaced in [1.5 c_static_max, 0.9]
  double hold = 0;  // s per level and direction; 0: max(2 s, 12 J/b), ~12 time constants
  std::array<double, 3> phase_b_hz{0.5, 1.0, 2.0};
  double phase_b_amplitude = 0.8;  // duty
  double phase_b_duration = 4;     // s per frequency
  // Samples at duty 0 before the staircase (the lead-in of a driver whose first command is
  // applied one sample late) and after the last sinusoid, before the final sample.
  int lead_in = 0;
  int tail = 0;

  bool IsValid(std::string* error) const;
  // The identified model the controller uses: J, b, c, vt, duty limit 1.
  PlantParams Model() const;
};

// A synthesis whose plant or loop left the finite numbers (IsValid() bounds the step against
// the plant's fastest mode, so this is a safety net): no log is written from it.
class RigSynthError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Precondition: options.IsValid(). Throws RigSynthError on a non-finite sample.
RigLog SynthesiseRigLog(const RigSynthOptions& options);

// For the hardware tables (paper Tables 7 and 8) computed from synthesised logs: one tracking
// log for the given scheme, gains and seed, and its ISE, ITAE, ISC over the whole run
// (LogTrackingMetrics of the log). Table 7 is (kp, kv) = (400, 40) over a few seeds for
// sta-sign and ii; Table 8 is kp = 4000 with kv in {200, 60, 25, 10}. Label the results as
// synthesised: the plant is models/rig_plant.h, not the paper's motor.
struct SynthesisedTrackingRun {
  RigLog log;
  Metrics metrics;
};
// Precondition: options.IsValid() (with experiment = tracking, which this sets).
SynthesisedTrackingRun SynthesiseTrackingRun(const RigSynthOptions& options);
// The paper's rig and protocol with everything else at its default.
SynthesisedTrackingRun SynthesiseTrackingRun(Scheme scheme, const ControlGains& gains,
                                             std::uint64_t seed, double L = kPaperRig.L);

}  // namespace obsverify
