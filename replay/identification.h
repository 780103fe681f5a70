// The paper's two-phase identification of the rig model (section "Identification"):
//   J q'' + b q' + c tanh(vt q') = u,   vt fixed (a smoothing choice, not identified).
//
// The input the plant saw over [t_k, t_{k+1}) is duty_{k-m}, m = latency / sample_period.
//
// Phase A (staircase of constant duty in both directions): the applied input is cut into levels
// by the change-point rule of replay/level_segments.h (a measured duty is level + noise; the
// tolerance is k times the noise estimated from the staircase's first differences, 0 for a
// noise-free log, docs/model.md §5.1). In each constant-input segment the
// steady velocity is taken from POSITION ENDPOINTS only, v = (q_end - q_mid) / (t_end - t_mid)
// over the segment's second half. At steady state q'' = 0 and tanh(vt v) = sign(v), so
//   |u| = b |v| + c_dir,   dir = sign(u),
// a linear least-squares fit with one slope b and an intercept per direction; c is their mean
// and the Coulomb asymmetry (c+ - c-) / c. Segments where the motor did not move in the
// direction of the input (stuck below breakaway) are listed but not used.
//
// Phase B (sinusoids): J is fitted with b and c pinned, by integrating the model once over
// consecutive windows [ta, tb] so that no acceleration is needed:
//   J (w(tb) - w(ta)) = int u dt - b (q(tb) - q(ta)) - c int tanh(vt w) dt,
// one linear equation in J per window; int u is exact for a held input, w is the smoothed
// derivative of q. The same equations with J, b, c all free are the "free fit" whose
// disagreement with Phase A the paper reads as unmodelled dynamics. Finally the fitted model is
// integrated through Phase B under the recorded input and compared with the log.
#pragma once

#include <optional>
#include <stdexcept>
#include <vector>

#include "replay/rig_log.h"
#include "replay/smoothed_derivative.h"

namespace obsverify {

class IdentificationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct IdentificationOptions {
  std::optional<double> vt;  // default: the log's vt metadata, else the paper's (kPaperRig)
  double min_segment = 0.5;  // s: shortest constant-input run that counts as Phase A
  double window = 0.1;       // s: Phase B integration window
  SmoothingOptions smoothing{0.02, 3};
  int substeps = 10;  // RK4 steps per sample for the model check
};

struct SteadySegment {
  double t_begin = 0, t_end = 0;  // the segment of constant applied input
  double duty = 0;                // the segment's mean applied input
  double velocity = 0;            // second-half endpoint velocity, rad/s
  double drift = 0;               // (v 4th quarter - v 3rd quarter) / |v|: is it steady?
  bool used = false;              // moved in the input's direction
};

struct IdentificationResult {
  double vt = 20;
  long latency_samples = 0;
  // Phase A.
  double duty_noise_sigma = 0;  // sigma estimated from the staircase's first differences
  double level_tolerance = 0;   // k sigma: how far a sample may leave its level's mean
  std::vector<SteadySegment> segments;
  int segments_used = 0;
  double b = 0, c = 0;
  std::optional<double> c_pos, c_neg, asymmetry;  // when both directions are present
  double phase_a_rms_residual = 0;                // duty
  // Phase B.
  double phase_b_start = 0;  // s
  int windows = 0;
  double J = 0;
  double phase_b_rms_residual = 0;       // duty * s per window
  double phase_b_relative_residual = 0;  // rms residual / rms of int u
  double J_free = 0, b_free = 0, c_free = 0;
  // The fitted model integrated through Phase B from the logged state.
  double model_rms_position_error = 0;  // rad
  double model_max_position_error = 0;  // rad
  double model_rms_velocity_error = 0;  // rad/s, against the smoothed derivative
};

// Throws IdentificationError when the log cannot support the fit (no Phase A segments in
// enough directions, no Phase B, a singular fit).
IdentificationResult Identify(const RigLog& log, const IdentificationOptions& options = {});

}  // namespace obsverify
