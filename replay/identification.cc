#include "replay/identification.h"

#include <fmt/format.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "models/held_input_plant.h"
#include "models/rig_parameters.h"
#include "replay/level_segments.h"
#include "solvers/integrators/system_step.h"

namespace obsverify {
namespace {

// Input applied over [t_k, t_{k+1}): duty_{k-m}, or NaN before the first logged duty arrived.
std::vector<double> AppliedInput(const RigLog& log, long m) {
  std::vector<double> u(log.size(), std::nan(""));
  for (std::size_t k = static_cast<std::size_t>(m); k < log.size(); ++k) u[k] = log.duty[k - m];
  return u;
}

// Where Phase B starts: the metadata, else after the leading segments of constant input
// (docs/model.md §5.1: levels with the tolerance k sigma of a measured duty; exact runs for a
// noise-free one), passing over a short lead-in at rest (FirstShortAfterLeadIn). The last sample
// has no interval after it, so intervals are [m, n - 1).
std::size_t PhaseBStart(const RigLog& log, const std::vector<double>& u, std::size_t m,
                        std::size_t min_len) {
  const double dt = log.meta.sample_period;
  const std::size_t n = log.size();
  std::size_t kb = n - 1;
  if (log.meta.phase_b_start) {
    kb = static_cast<std::size_t>(
        std::lower_bound(log.t.begin(), log.t.end(), *log.meta.phase_b_start - 0.5 * dt) -
        log.t.begin());
    kb = std::min(n - 1, kb + m);  // the input change reaches the plant m samples later
  } else {
    const double tau = kLevelThresholdSigmas * DifferenceNoiseSigma(u, m, n - 1);
    const std::vector<LevelSegment> segments = LevelSegments(u, m, n - 1, tau);
    const std::size_t i = FirstShortAfterLeadIn(segments, min_len, tau);
    if (i < segments.size()) kb = segments[i].begin;
  }
  return kb;
}

// Phase A: steady velocities from position endpoints, in the levels of [m, ka) of the applied
// input u (the staircase alone, its noise estimated there, not in the sinusoids').
std::vector<SteadySegment> SteadySegments(const RigLog& log, const std::vector<double>& q,
                                          const std::vector<double>& u, std::size_t m,
                                          std::size_t ka, double tolerance, std::size_t min_len) {
  const double quantum = log.radians_per_count();
  std::vector<SteadySegment> segments;
  for (const LevelSegment& run : LevelSegments(u, m, ka, tolerance)) {
    const std::size_t len = run.end - run.begin;
    const double duty = run.mean;
    if (len < min_len || duty == 0) continue;
    const std::size_t mid = run.begin + len / 2, q3 = run.begin + (3 * len) / 4, e = run.end;
    SteadySegment s;
    s.t_begin = log.t[run.begin];
    s.t_end = log.t[e];
    s.duty = duty;
    s.velocity = (q[e] - q[mid]) / (log.t[e] - log.t[mid]);
    const double v3 = (q[q3] - q[mid]) / (log.t[q3] - log.t[mid]);
    const double v4 = (q[e] - q[q3]) / (log.t[e] - log.t[q3]);
    // Moved at least 20 encoder quanta over the half, in the input's direction.
    s.used = std::abs(q[e] - q[mid]) >= 20 * quantum && (s.velocity > 0) == (duty > 0);
    s.drift = s.velocity != 0 ? (v4 - v3) / std::abs(s.velocity) : 0.0;
    segments.push_back(s);
  }
  return segments;
}

// The Phase A fit of r.segments: |u| = b |v| + c+ [u > 0] + c- [u < 0] (or one intercept when
// the motor moved in one direction only).
void FitPhaseA(double min_segment, IdentificationResult& r) {
  int npos = 0, nneg = 0;
  for (const SteadySegment& s : r.segments) {
    if (!s.used) continue;
    ++r.segments_used;
    (s.duty > 0 ? npos : nneg)++;
  }
  if (r.segments_used < 3)
    throw IdentificationError(fmt::format(
        "Phase A needs at least 3 steady constant-duty segments (of >= {} s) in which the motor "
        "moves; found {}",
        min_segment, r.segments_used));
  const bool both = npos > 0 && nneg > 0;
  const int cols = both ? 3 : 2;
  Eigen::MatrixXd A(r.segments_used, cols);
  Eigen::VectorXd y(r.segments_used);
  int i = 0;
  for (const SteadySegment& s : r.segments) {
    if (!s.used) continue;
    A(i, 0) = std::abs(s.velocity);
    if (both) {
      A(i, 1) = s.duty > 0 ? 1 : 0;
      A(i, 2) = s.duty > 0 ? 0 : 1;
    } else {
      A(i, 1) = 1;
    }
    y(i) = std::abs(s.duty);
    ++i;
  }
  const auto qr = A.colPivHouseholderQr();
  if (qr.rank() < cols)
    throw IdentificationError("Phase A fit is singular: the steady velocities do not differ");
  const Eigen::VectorXd x = qr.solve(y);
  r.b = x(0);
  if (both) {
    r.c_pos = x(1);
    r.c_neg = x(2);
    r.c = 0.5 * (x(1) + x(2));
    r.asymmetry = (x(1) - x(2)) / r.c;
  } else {
    r.c = x(1);
  }
  r.phase_a_rms_residual = std::sqrt((A * x - y).squaredNorm() / r.segments_used);
  if (!(r.b > 0)) throw IdentificationError(fmt::format("Phase A gives b = {} <= 0", r.b));
}

// Phase B's integrated equations, one per window of win samples from kb:
// J dw = int u - b dq - c int tanh(vt w).
struct PhaseBWindows {
  std::vector<double> dw, rhs_u, dq, tanh_int;
};

// The windows from kb that fit before the last sample; int u is exact for the held input, the
// tanh term is integrated by the trapezoidal rule.
PhaseBWindows IntegrateWindows(const std::vector<double>& q, const std::vector<double>& w,
                               const std::vector<double>& u, double dt, std::size_t kb,
                               std::size_t n, std::size_t win, double vt) {
  PhaseBWindows b;
  for (std::size_t a = kb; a + win <= n - 1; a += win) {
    double integral_u = 0, integral_tanh = 0;
    for (std::size_t k = a; k < a + win; ++k) {
      integral_u += u[k] * dt;
      integral_tanh += 0.5 * dt * (std::tanh(vt * w[k]) + std::tanh(vt * w[k + 1]));
    }
    b.dw.push_back(w[a + win] - w[a]);
    b.rhs_u.push_back(integral_u);
    b.dq.push_back(q[a + win] - q[a]);
    b.tanh_int.push_back(integral_tanh);
  }
  return b;
}

// J by least squares with b and c pinned to Phase A's, its residuals, and the free fit of J, b
// and c together.
void FitPhaseB(const PhaseBWindows& b, IdentificationResult& r) {
  double num = 0, den = 0, sum_u2 = 0;
  for (int i = 0; i < r.windows; ++i) {
    const double target = b.rhs_u[i] - r.b * b.dq[i] - r.c * b.tanh_int[i];
    num += b.dw[i] * target;
    den += b.dw[i] * b.dw[i];
    sum_u2 += b.rhs_u[i] * b.rhs_u[i];
  }
  if (!(den > 0)) throw IdentificationError("Phase B: the velocity never changes");
  r.J = num / den;
  double sum_r2 = 0;
  for (int i = 0; i < r.windows; ++i) {
    const double res = b.rhs_u[i] - r.b * b.dq[i] - r.c * b.tanh_int[i] - r.J * b.dw[i];
    sum_r2 += res * res;
  }
  r.phase_b_rms_residual = std::sqrt(sum_r2 / r.windows);
  r.phase_b_relative_residual = sum_u2 > 0 ? std::sqrt(sum_r2 / sum_u2) : 0.0;

  Eigen::MatrixXd A(r.windows, 3);
  Eigen::VectorXd y(r.windows);
  for (int i = 0; i < r.windows; ++i) {
    A(i, 0) = b.dw[i];
    A(i, 1) = b.dq[i];
    A(i, 2) = b.tanh_int[i];
    y(i) = b.rhs_u[i];
  }
  const Eigen::VectorXd x = A.colPivHouseholderQr().solve(y);
  r.J_free = x(0);
  r.b_free = x(1);
  r.c_free = x(2);
  if (!(r.J > 0)) throw IdentificationError(fmt::format("Phase B gives J = {} <= 0", r.J));
}

// Model check: the fitted model through Phase B under the recorded (held) input, from the
// logged state at kb.
void CheckModel(const RigLog& log, const std::vector<double>& q, const std::vector<double>& w,
                const std::vector<double>& u, std::size_t kb, int substeps,
                IdentificationResult& r) {
  const std::size_t n = log.size();
  const HeldInputPlant::State x0{q[kb], w[kb]};
  HeldInputPlant model(PlantParams{r.J, r.b, r.c, 0.0, r.vt, 1.0}, Reference(), x0);
  HeldInputPlant::State x = x0;
  Rk4SystemStepper<HeldInputPlant::kSize> rk4;
  const double h = log.meta.sample_period / substeps;
  double se = 0, sv = 0, emax = 0;
  long count = 0;
  for (std::size_t k = kb; k + 1 < n; ++k) {
    model.set_input(u[k]);
    for (int i = 0; i < substeps; ++i) rk4.Step(model, x, log.t[k] + i * h, h);
    const double e = x[0] - q[k + 1], ev = x[1] - w[k + 1];
    se += e * e;
    sv += ev * ev;
    emax = std::max(emax, std::abs(e));
    ++count;
  }
  r.model_rms_position_error = std::sqrt(se / std::max(1L, count));
  r.model_max_position_error = emax;
  r.model_rms_velocity_error = std::sqrt(sv / std::max(1L, count));
}

}  // namespace

IdentificationResult Identify(const RigLog& log, const IdentificationOptions& opt) {
  IdentificationResult r;
  const double dt = log.meta.sample_period;
  const std::size_t n = log.size();
  r.vt = opt.vt.value_or(log.meta.vt.value_or(kPaperRig.vt));
  r.latency_samples = log.meta.latency_samples();
  const std::size_t m = static_cast<std::size_t>(r.latency_samples);
  if (n < m + 10) throw IdentificationError("log too short for identification");
  const std::vector<double> q = log.PositionRad();
  const std::vector<double> u = AppliedInput(log, r.latency_samples);
  const std::size_t min_len = std::max<std::size_t>(8, std::lround(opt.min_segment / dt));
  const std::size_t kb = PhaseBStart(log, u, m, min_len);
  r.phase_b_start = log.t[std::min(kb, n - 1)];

  // Phase A, in the staircase before Phase B.
  const std::size_t ka = std::max(m, kb);
  r.duty_noise_sigma = DifferenceNoiseSigma(u, m, ka);
  r.level_tolerance = kLevelThresholdSigmas * r.duty_noise_sigma;
  r.segments = SteadySegments(log, q, u, m, ka, r.level_tolerance, min_len);
  FitPhaseA(opt.min_segment, r);

  // Phase B: one integrated equation per window.
  const std::vector<double> w = SmoothedDerivative(q, dt, opt.smoothing, 1);
  const std::size_t win = std::max<std::size_t>(2, std::lround(opt.window / dt));
  const PhaseBWindows windows = IntegrateWindows(q, w, u, dt, kb, n, win, r.vt);
  r.windows = static_cast<int>(windows.dw.size());
  if (r.windows < 3)
    throw IdentificationError(
        fmt::format("Phase B needs at least 3 windows of {} s after t = {} s; the log has {}",
                    opt.window, r.phase_b_start, r.windows));
  FitPhaseB(windows, r);
  CheckModel(log, q, w, u, kb, opt.substeps, r);
  return r;
}

}  // namespace obsverify
