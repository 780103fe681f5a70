#include "replay/rig_synth.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include "models/field_message.h"
#include "models/sampled_observer.h"
#include "replay/rig_metrics.h"
#include "solvers/integrators/system_step.h"
#include "solvers/simulation_options.h"

namespace obsverify {
namespace {

// Uniform in [0, 1) from the top 53 bits, and a standard normal by Box–Muller: both written
// out (not std::*_distribution, whose algorithms are implementation-defined) for bytes that do
// not depend on the standard library.
class Random {
 public:
  explicit Random(std::uint64_t seed) : engine_(seed) {}
  double Uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  double Normal() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    const double u1 = 1.0 - Uniform();  // (0, 1]
    const double u2 = Uniform();
    const double r = std::sqrt(-2.0 * std::log(u1));
    spare_ = r * std::sin(2.0 * std::numbers::pi * u2);
    has_spare_ = true;
    return r * std::cos(2.0 * std::numbers::pi * u2);
  }

 private:
  std::mt19937_64 engine_;
  double spare_ = 0;
  bool has_spare_ = false;
};

// t_k = k / rate when the rate is a whole number of hertz (500 Hz: t prints as 0.006, not
// 0.006000000000000001), else k dt.
double SampleTime(long k, double dt) {
  const double rate = 1.0 / dt;
  if (std::abs(rate - std::round(rate)) < 1e-9 * rate)
    return static_cast<double>(k) / std::round(rate);
  return static_cast<double>(k) * dt;
}

std::string Num(double x) { return fmt::format("{}", x); }

// The most samples a synthesised log may have: 1e7 (5.5 h at 500 Hz) is 240 MB of columns.
constexpr double kMaxSynthSamples = 1e7;
// The most samples of duty 0 an identification log may have before and after its protocol.
constexpr int kMaxPaddingSamples = 1'000'000;

// Duty magnitudes of Phase A: evenly spaced from 1.5x the largest breakaway friction to 0.9.
double LowestLevel(const RigSynthOptions& o) {
  const RigPlantParams& p = o.plant;
  return 1.5 * p.c * (1.0 + 0.5 * p.coulomb_asymmetry) * std::max(1.0, p.stribeck_ratio);
}

double HoldTime(const RigSynthOptions& o) {
  return o.hold > 0 ? o.hold : std::max(2.0, 12.0 * o.plant.J / o.plant.b);
}

// The identification protocol as a duty schedule on the sample grid, and where Phase B starts.
struct Schedule {
  std::vector<double> duty;
  long phase_b_start = 0;
};

Schedule IdentificationSchedule(const RigSynthOptions& o) {
  const double dt = o.sample_period;
  Schedule s;
  s.duty.assign(static_cast<std::size_t>(o.lead_in), 0.0);
  const long hold = std::max(1L, std::lround(HoldTime(o) / dt));
  const double lo = LowestLevel(o), hi = 0.9;
  for (int i = 0; i < o.levels; ++i) {
    const double level = lo + (hi - lo) * i / (o.levels - 1);
    for (double sign : {1.0, -1.0}) s.duty.insert(s.duty.end(), hold, sign * level);
  }
  s.phase_b_start = static_cast<long>(s.duty.size());
  for (double f : o.phase_b_hz) {
    const long n = std::lround(o.phase_b_duration / dt);
    for (long k = 0; k < n; ++k)
      s.duty.push_back(o.phase_b_amplitude *
                       std::sin(2.0 * std::numbers::pi * f * static_cast<double>(k) * dt));
  }
  s.duty.insert(s.duty.end(), static_cast<std::size_t>(o.tail), 0.0);
  s.duty.push_back(0.0);  // the last sample: the plant has been brought to the end
  return s;
}

// The rig: plant, encoder, latency line and disturbance. Sample() reads the encoder at t_k;
// Advance() applies the duty computed at t_k (after the latency) and integrates to t_{k+1}.
class SampledRig {
 public:
  SampledRig(const RigSynthOptions& o, Random& random)
      : o_(o),
        random_(random),
        plant_(o.plant),
        counts_per_rad_(o.counts_per_rev / (2.0 * std::numbers::pi)),
        phase_(random.Uniform()),
        x_(plant_.RestState(0.0, 2.0 * random.Uniform() - 1.0)),
        pending_(static_cast<std::size_t>(o.latency_samples), 0.0) {}

  // Throws RigSynthError where the encoder reading is not an int64 (a plant that blew up):
  // a non-finite position must not become a count.
  std::int64_t Counts() const {
    const double c = std::floor(x_[0] * counts_per_rad_ + phase_);
    if (!(std::abs(c) < 9e18))
      throw RigSynthError(fmt::format("the synthesised plant diverged: position {} rad", x_[0]));
    return static_cast<std::int64_t>(c);
  }
  double Radians(std::int64_t counts) const { return CountsToRadians(counts, o_.counts_per_rev); }

  void Advance(double t, double duty) {
    double applied = duty;
    if (!pending_.empty()) {  // a FIFO of latency_samples duties
      applied = pending_[head_];
      pending_[head_] = duty;
      head_ = (head_ + 1) % pending_.size();
    }
    plant_.set_input(applied, o_.disturbance_std > 0 ? o_.disturbance_std * random_.Normal() : 0);
    const double h = o_.sample_period / o_.substeps;
    for (int i = 0; i < o_.substeps; ++i) rk4_.Step(plant_, x_, t + i * h, h);
  }

 private:
  const RigSynthOptions& o_;
  Random& random_;
  RigPlant plant_;
  double counts_per_rad_;
  double phase_;
  RigPlant::State x_;
  Rk4SystemStepper<RigPlant::kSize> rk4_;
  std::vector<double> pending_;
  std::size_t head_ = 0;
};

// The driver's measurement of the duty it applied: the command plus n_k ~ N(0, s^2), drawn
// from a stream of its own so that the plant and its other random draws do not change.
class MeasuredDuty {
 public:
  explicit MeasuredDuty(const RigSynthOptions& o)
      : std_(o.duty_noise_std), random_(o.seed ^ 0xd1b54a32d192ed03ULL) {}
  double operator()(double commanded) {
    return std_ > 0 ? commanded + std_ * random_.Normal() : commanded;
  }

 private:
  double std_;
  Random random_;
};

LoopConfig ControllerConfig(const RigSynthOptions& o) {
  LoopConfig c;
  c.scheme = o.scheme;
  c.plant = o.Model();
  c.reference = ReferenceKind::kMultisine;
  c.gains = o.gains;
  c.L = o.L;
  c.nu = o.nu;
  c.layer_h = o.sample_period;
  c.prior = o.prior.value_or(std::array<double, 2>{o.plant.b, o.plant.c});
  c.k1 = o.k1;
  c.gamma = o.gamma;
  c.thh_0 = o.thh_0;
  return c;
}

// Closed-loop tracking with one observer type: the rig's 500 Hz loop.
template <class Observer>
void RunTracking(const RigSynthOptions& o, const LoopConfig& c, const Observer& observer,
                 typename SampledObserver<Observer>::State z, SampledRig& rig, RigLog& log) {
  const double dt = o.sample_period;
  const long n = std::lround(o.T / dt);
  const Reference reference(ReferenceKind::kMultisine);
  SampledObserver<Observer> so(observer);
  MeasuredDuty measured(o);
  for (long k = 0; k <= n; ++k) {
    const double t = SampleTime(k, dt);
    const std::int64_t counts = rig.Counts();
    const double y = rig.Radians(counts);
    const ReferenceSample r = reference.At(t);
    const double duty = ControlAt(c.plant, c.gains, y, so.Estimate(y, z), r);
    if (!std::isfinite(duty))
      throw RigSynthError(
          fmt::format("the synthesised loop diverged: duty {} at t = {} s", duty, t));
    log.t.push_back(t);
    log.counts.push_back(counts);
    log.duty.push_back(measured(duty));
    log.ref.push_back(r.xd);
    if (k == n) break;
    so.set_inputs(y, duty);
    EulerSystemStep(so, z, t, dt);
    rig.Advance(t, duty);
  }
}

// The checks of RigSynthOptions::IsValid: each is true when it holds, else false with the
// message in *error (when error is not null).
class OptionCheck {
 public:
  explicit OptionCheck(std::string* error) : error_(error) {}
  bool That(bool ok, std::string_view field, double value, std::string_view problem) const {
    return ok || FailValidation(error_, FieldMessage(field, value, problem));
  }
  bool Positive(std::string_view field, double x) const {
    return That(IsFinite(x) && x > 0, field, x, "must be > 0");
  }
  bool NonNegative(std::string_view field, double x) const {
    return That(IsFinite(x) && x >= 0, field, x, "must be >= 0");
  }
  bool Refuse(std::string message) const { return FailValidation(error_, std::move(message)); }

 private:
  std::string* error_;
};

// The plant's parameters, each in its range, and backlash only with a load to play against.
bool ValidPlant(const RigPlantParams& p, double vt, const OptionCheck& check) {
  if (!check.Positive("RigSynthOptions::plant.J", p.J) ||
      !check.Positive("RigSynthOptions::plant.b", p.b) ||
      !check.NonNegative("RigSynthOptions::plant.c", p.c) ||
      !check.Positive("RigSynthOptions::vt", vt))
    return false;
  if (!check.That(
          IsFinite(p.coulomb_asymmetry) && p.coulomb_asymmetry >= 0 && p.coulomb_asymmetry < 2,
          "RigSynthOptions::plant.coulomb_asymmetry", p.coulomb_asymmetry, "must be in [0, 2)") ||
      !check.That(IsFinite(p.stribeck_ratio) && p.stribeck_ratio >= 1,
                  "RigSynthOptions::plant.stribeck_ratio", p.stribeck_ratio, "must be >= 1") ||
      !check.Positive("RigSynthOptions::plant.stribeck_velocity", p.stribeck_velocity) ||
      !check.Positive("RigSynthOptions::plant.friction_velocity", p.friction_velocity) ||
      !check.NonNegative("RigSynthOptions::plant.backlash", p.backlash))
    return false;
  if (!check.That(IsFinite(p.load_inertia_fraction) && p.load_inertia_fraction >= 0 &&
                      p.load_inertia_fraction < 1,
                  "RigSynthOptions::plant.load_inertia_fraction", p.load_inertia_fraction,
                  "must be in [0, 1)") ||
      !check.That(IsFinite(p.load_viscous_fraction) && p.load_viscous_fraction >= 0 &&
                      p.load_viscous_fraction <= 1,
                  "RigSynthOptions::plant.load_viscous_fraction", p.load_viscous_fraction,
                  "must be in [0, 1]"))
    return false;
  if (p.backlash > 0 && p.rigid())
    return check.Refuse(FieldMessage("RigSynthOptions::plant.backlash", p.backlash,
                                     "needs a load inertia (plant.load_inertia_fraction > 0)"));
  return true;
}

// The sampling, the encoder, the actuation noise and the number of RK4 substeps.
bool ValidSampling(const RigSynthOptions& o, const OptionCheck& check) {
  return check.Positive("RigSynthOptions::sample_period", o.sample_period) &&
         check.That(IsFinite(o.counts_per_rev) && o.counts_per_rev > 0 && o.counts_per_rev <= 1e15,
                    "RigSynthOptions::counts_per_rev", o.counts_per_rev, "must be in (0, 1e15]") &&
         check.That(o.latency_samples >= 0 && o.latency_samples <= 1000,
                    "RigSynthOptions::latency_samples", o.latency_samples,
                    "must be in [0, 1000]") &&
         check.NonNegative("RigSynthOptions::disturbance_std", o.disturbance_std) &&
         check.That(IsFinite(o.duty_noise_std) && o.duty_noise_std >= 0 && o.duty_noise_std <= 1,
                    "RigSynthOptions::duty_noise_std", o.duty_noise_std, "must be in [0, 1]") &&
         check.That(o.substeps >= 1 && o.substeps <= 10000, "RigSynthOptions::substeps", o.substeps,
                    "must be in [1, 10000]");
}

// RK4 substeps must resolve the fastest plant modes: the gear resonance and the friction
// slope c s / (vf Jm) (explicit RK4 is stable to |h lambda| ~ 2.8; ask for margin).
bool ValidStepSize(const RigSynthOptions& o, const OptionCheck& check) {
  const RigPlantParams& p = o.plant;
  const double h = o.sample_period / o.substeps;
  const double jm = p.J * (1.0 - p.load_inertia_fraction);
  const double friction_rate =
      p.c * (1 + 0.5 * p.coulomb_asymmetry) * p.stribeck_ratio / (p.friction_velocity * jm);
  const double gear_rate = p.rigid() ? 0.0 : 2.0 * std::numbers::pi * p.gear_resonance_hz;
  // The viscous modes b_m / J_m and b_l / J_l (models/rig_plant.h): a large b makes them the
  // fastest, and an RK4 step beyond its stability bound would write non-finite samples.
  const double viscous_rate =
      p.rigid() ? p.b / p.J
                : std::max(p.b * (1.0 - p.load_viscous_fraction) / jm,
                           p.b * p.load_viscous_fraction / (p.J * p.load_inertia_fraction));
  if (!check.Positive("RigSynthOptions::plant.gear_resonance_hz", p.gear_resonance_hz) ||
      !check.NonNegative("RigSynthOptions::plant.gear_damping_ratio", p.gear_damping_ratio))
    return false;
  const double fastest = std::max({friction_rate, gear_rate, viscous_rate});
  if (!(h * fastest <= 1.0))
    return check.Refuse(FieldMessage("RigSynthOptions::substeps", o.substeps,
                                     fmt::format("too few for the plant's fastest mode "
                                                 "({:.0f} 1/s): need h * rate <= 1",
                                                 fastest)));
  return true;
}

// A tracking run: a duration of whole samples, bounded, and a controller the loop accepts.
bool ValidTracking(const RigSynthOptions& o, const OptionCheck& check) {
  if (!check.Positive("RigSynthOptions::T", o.T)) return false;
  if (GridSteps(o.T, o.sample_period) < 1)
    return check.Refuse(
        FieldMessage("RigSynthOptions::T", o.T, "must be a whole number of samples"));
  if (o.T / o.sample_period > kMaxSynthSamples)
    return check.Refuse(FieldMessage("RigSynthOptions::T", o.T,
                                     fmt::format("is more than {:g} samples", kMaxSynthSamples)));
  std::string loop_error;
  if (!ControllerConfig(o).IsValid(&loop_error)) return check.Refuse(loop_error);
  return true;
}

// An identification run: a staircase below full duty, Phase B sinusoids well below Nyquist,
// and a protocol of at most kMaxSynthSamples samples.
bool ValidIdentification(const RigSynthOptions& o, const OptionCheck& check) {
  if (!check.That(o.levels >= 2 && o.levels <= 100, "RigSynthOptions::levels", o.levels,
                  "must be in [2, 100]") ||
      !check.NonNegative("RigSynthOptions::hold", o.hold) ||
      !check.That(o.lead_in >= 0 && o.lead_in <= kMaxPaddingSamples, "RigSynthOptions::lead_in",
                  o.lead_in, "must be in [0, 1e6]") ||
      !check.That(o.tail >= 0 && o.tail <= kMaxPaddingSamples, "RigSynthOptions::tail", o.tail,
                  "must be in [0, 1e6]"))
    return false;
  if (LowestLevel(o) >= 0.9)
    return check.Refuse(FieldMessage("RigSynthOptions::plant.c", o.plant.c,
                                     fmt::format("friction too large for the staircase: the "
                                                 "lowest duty level 1.5 c_static = {:.3g} is "
                                                 "not below 0.9",
                                                 LowestLevel(o))));
  if (!check.That(
          IsFinite(o.phase_b_amplitude) && o.phase_b_amplitude > 0 && o.phase_b_amplitude <= 1,
          "RigSynthOptions::phase_b_amplitude", o.phase_b_amplitude, "must be in (0, 1]") ||
      !check.Positive("RigSynthOptions::phase_b_duration", o.phase_b_duration))
    return false;
  for (double f : o.phase_b_hz)
    if (!check.That(IsFinite(f) && f > 0 && f < 0.25 / o.sample_period,
                    "RigSynthOptions::phase_b_hz", f, "must be in (0, f_Nyquist / 2)"))
      return false;
  // IdentificationSchedule(): each level held in both directions, then the Phase B sinusoids.
  const double samples =
      2.0 * o.levels * std::max(1.0, HoldTime(o) / o.sample_period) +
      static_cast<double>(o.phase_b_hz.size()) * (o.phase_b_duration / o.sample_period) + 1 +
      o.lead_in + o.tail;
  if (!(samples <= kMaxSynthSamples))
    return check.Refuse(FieldMessage("RigSynthOptions::hold", HoldTime(o),
                                     fmt::format("the experiment would be {:.3g} samples, more "
                                                 "than {:g} (--levels, --hold, "
                                                 "--phase-b-duration)",
                                                 samples, kMaxSynthSamples)));
  return true;
}

// The metadata entries of a synthesised log, in the order they are written.
struct SynthMetadata {
  std::vector<RigLogMetaEntry> entries;
  void Add(std::string key, std::string value) {
    entries.push_back({std::move(key), std::move(value), 0});
  }
};

// A pair as the reader parses it back: "a,b".
std::string PairText(const std::array<double, 2>& a) { return fmt::format("{},{}", a[0], a[1]); }

// What every synthesised log records: that it is synthesised, its sampling and its plant.
void AddCommonMetadata(const RigSynthOptions& o, SynthMetadata& m) {
  const RigPlantParams& p = o.plant;
  m.Add("generator", "obsverify rig-synth (synthesised, not measured)");
  m.Add("experiment", o.experiment == RigExperiment::kTracking ? "tracking" : "identification");
  m.Add("seed", fmt::format("{}", o.seed));
  m.Add("sample_period", Num(o.sample_period));
  m.Add("counts_per_rev", Num(o.counts_per_rev));
  m.Add("latency", Num(o.latency_samples * o.sample_period));
  m.Add("J", Num(p.J));
  m.Add("b", Num(p.b));
  m.Add("c", Num(p.c));
  m.Add("vt", Num(o.vt));
  m.Add("coulomb_asymmetry", Num(p.coulomb_asymmetry));
  m.Add("stribeck_ratio", Num(p.stribeck_ratio));
  m.Add("stribeck_velocity", Num(p.stribeck_velocity));
  m.Add("friction_velocity", Num(p.friction_velocity));
  m.Add("backlash", Num(p.backlash));
  m.Add("load_inertia_fraction", Num(p.load_inertia_fraction));
  m.Add("load_viscous_fraction", Num(p.load_viscous_fraction));
  m.Add("gear_resonance_hz", Num(p.gear_resonance_hz));
  m.Add("gear_damping_ratio", Num(p.gear_damping_ratio));
  m.Add("disturbance_std", Num(o.disturbance_std));
  if (o.duty_noise_std > 0) m.Add("duty_noise_std", Num(o.duty_noise_std));
  m.Add("substeps", fmt::format("{}", o.substeps));
}

// A tracking log: its controller's metadata, then the closed loop with o.scheme's observer.
RigLog SynthesiseTracking(const RigSynthOptions& o, SynthMetadata m, SampledRig& rig) {
  const LoopConfig c = ControllerConfig(o);
  m.Add("scheme", std::string(SchemeName(o.scheme)));
  m.Add("reference", "multisine");
  m.Add("kp", Num(o.gains.kp));
  m.Add("kv", Num(o.gains.kv));
  if (IsSta(o.scheme)) {
    m.Add("L", Num(o.L));
    if (o.scheme == Scheme::kStaBoundaryLayer) m.Add("nu", Num(o.nu));
    m.Add("prior", PairText(c.EffectivePrior()));
  } else {
    m.Add("k1", Num(o.k1));
    m.Add("gamma", PairText(o.gamma));
    m.Add("thh_0", PairText(o.thh_0));
  }
  m.Add("T", Num(o.T));
  RigLog log;
  log.meta = RigLogMetadata::FromEntries(std::move(m.entries), "rig-synth");
  const long n = std::lround(o.T / o.sample_period) + 1;
  log.t.reserve(n);
  log.counts.reserve(n);
  log.duty.reserve(n);
  log.ref.reserve(n);
  if (IsSta(o.scheme)) {
    const StaObserver obs = MakeStaObserver(c);
    const double y0 = rig.Radians(rig.Counts());
    const auto z0 = obs.InitialState(y0, 0.0);
    RunTracking(o, c, obs, {z0[0], z0[1]}, rig, log);
  } else {
    const IiObserver obs = MakeIiObserver(c);
    const double y0 = rig.Radians(rig.Counts());
    const auto z0 = obs.InitialState(y0, 0.0, c.thh_0);
    RunTracking(o, c, obs, z0, rig, log);
  }
  return log;
}

// An identification log: the protocol's metadata, then the rig driven open-loop by its
// schedule.
RigLog SynthesiseIdentification(const RigSynthOptions& o, SynthMetadata m, SampledRig& rig) {
  const double dt = o.sample_period;
  const Schedule s = IdentificationSchedule(o);
  m.Add("phase_b_start", Num(SampleTime(s.phase_b_start, dt)));
  m.Add("levels", fmt::format("{}", o.levels));
  m.Add("hold", Num(HoldTime(o)));
  m.Add("phase_b_hz", fmt::format("{},{},{}", o.phase_b_hz[0], o.phase_b_hz[1], o.phase_b_hz[2]));
  m.Add("phase_b_amplitude", Num(o.phase_b_amplitude));
  if (o.lead_in > 0) m.Add("lead_in_samples", fmt::format("{}", o.lead_in));
  if (o.tail > 0) m.Add("tail_samples", fmt::format("{}", o.tail));
  RigLog log;
  log.meta = RigLogMetadata::FromEntries(std::move(m.entries), "rig-synth");
  const long n = static_cast<long>(s.duty.size());
  log.t.reserve(n);
  log.counts.reserve(n);
  log.duty.reserve(n);
  MeasuredDuty measured(o);
  for (long k = 0; k < n; ++k) {
    const double t = SampleTime(k, dt);
    log.t.push_back(t);
    log.counts.push_back(rig.Counts());
    log.duty.push_back(measured(s.duty[k]));
    if (k + 1 < n) rig.Advance(t, s.duty[k]);
  }
  return log;
}

}  // namespace

PlantParams RigSynthOptions::Model() const {
  return {plant.J, plant.b, plant.c, 0.0, vt, kPaperRig.u_max};
}

bool RigSynthOptions::IsValid(std::string* error) const {
  const OptionCheck check(error);
  if (!ValidPlant(plant, vt, check) || !ValidSampling(*this, check) || !ValidStepSize(*this, check))
    return false;
  return experiment == RigExperiment::kTracking ? ValidTracking(*this, check)
                                                : ValidIdentification(*this, check);
}

RigLog SynthesiseRigLog(const RigSynthOptions& o) {
  Random random(o.seed);
  SampledRig rig(o, random);
  SynthMetadata m;
  AddCommonMetadata(o, m);
  return o.experiment == RigExperiment::kTracking ? SynthesiseTracking(o, std::move(m), rig)
                                                  : SynthesiseIdentification(o, std::move(m), rig);
}

SynthesisedTrackingRun SynthesiseTrackingRun(const RigSynthOptions& options) {
  RigSynthOptions o = options;
  o.experiment = RigExperiment::kTracking;
  SynthesisedTrackingRun run;
  run.log = SynthesiseRigLog(o);
  run.metrics = *LogTrackingMetrics(run.log);
  return run;
}

SynthesisedTrackingRun SynthesiseTrackingRun(Scheme scheme, const ControlGains& gains,
                                             std::uint64_t seed, double L) {
  RigSynthOptions o;
  o.scheme = scheme;
  o.gains = gains;
  o.seed = seed;
  o.L = L;
  return SynthesiseTrackingRun(o);
}

}  // namespace obsverify
