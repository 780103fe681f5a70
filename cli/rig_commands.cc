// obsverify rig-synth, identify, replay: rig logs (docs/model.md §5, docs/rig_log_format.md).
#include <fmt/format.h>

#include <cmath>
#include <memory>
#include <numbers>
#include <optional>
#include <string>

#include "cli/cli_util.h"
#include "cli/commands.h"
#include "models/field_message.h"
#include "models/rig_parameters.h"
#include "replay/identification.h"
#include "replay/replay.h"
#include "replay/rig_log.h"
#include "replay/rig_metrics.h"
#include "replay/rig_synth.h"
#include "solvers/metric_names.h"

namespace obsverify::cli {
namespace {

nlohmann::json Number(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(); }
nlohmann::json Optional(const std::optional<double>& x) {
  return x ? Number(*x) : nlohmann::json();
}

RigLog ReadLogOrThrow(const std::string& path) {
  try {
    return ReadRigLog(path);
  } catch (const RigLogError& e) {
    throw UsageError(e.what());
  }
}

std::vector<std::string> SplitNames(const std::string& s) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = s.find(',', start);
    out.push_back(s.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

nlohmann::json BandsJson(const SpectrumBands& b) {
  nlohmann::json j = nlohmann::json::object();
  j["total"] = Number(b.total);
  j["resolution_hz"] = Number(b.resolution_hz);
  nlohmann::json bands = nlohmann::json::array();
  for (const BandEnergy& e : b.bands)
    bands.push_back({{"name", e.band.name},
                     {"lo_hz", e.band.lo_hz},
                     {"hi_hz", e.band.hi_hz},
                     {"energy", Number(e.energy)},
                     {"fraction", Number(e.fraction)}});
  j["bands"] = bands;
  return j;
}

std::string BandFraction(const std::optional<SpectrumBands>& b, std::size_t i) {
  return b && i < b->bands.size() ? fmt::format("{:.4f}", b->bands[i].fraction) : "-";
}

// The log's ISE, ITAE, ISC, or nulls when it has no reference.
void PutLogMetrics(const std::optional<Metrics>& m, nlohmann::json* j) {
  for (int i = 0; i < kMetricCount; ++i)
    (*j)[kMetricNames[i]] = m ? Number(MetricValue(*m, i)) : nlohmann::json();
}

// The tracking law and observer gains a tracking log is synthesised with (LoopConfig words:
// RigSynthOptions validates them through the controller's LoopConfig).
constexpr FieldFlag kControllerFlags[] = {
    {"LoopConfig::gains.kp", "--kp"}, {"LoopConfig::gains.kv", "--kv"},
    {"LoopConfig::L", "--L"},         {"LoopConfig::nu", "--nu"},
    {"LoopConfig::k1", "--k1"},       {"LoopConfig::gamma", "--gamma"},
    {"LoopConfig::thh_0", "--thh-0"}, {"LoopConfig::prior", "--prior"},
    {"LoopConfig::plant.J", "--J"},   {"LoopConfig::plant.th1", "--b"},
    {"LoopConfig::plant.th2", "--c"}, {"LoopConfig::plant.vt", "--vt"},
};

constexpr FieldFlag kSynthFlags[] = {
    {"RigSynthOptions::plant.J", "--J"},
    {"RigSynthOptions::plant.b", "--b"},
    {"RigSynthOptions::plant.c", "--c"},
    {"RigSynthOptions::vt", "--vt"},
    {"RigSynthOptions::plant.coulomb_asymmetry", "--asymmetry"},
    {"RigSynthOptions::plant.stribeck_ratio", "--stribeck-ratio"},
    {"RigSynthOptions::counts_per_rev", "--counts-per-rev"},
    {"RigSynthOptions::latency_samples", "--latency-samples"},
    {"RigSynthOptions::disturbance_std", "--disturbance"},
    {"RigSynthOptions::duty_noise_std", "--duty-noise"},
    {"RigSynthOptions::substeps", "--substeps"},
    {"RigSynthOptions::T", "--T"},
    {"RigSynthOptions::levels", "--levels"},
    {"RigSynthOptions::hold", "--hold"},
    {"RigSynthOptions::phase_b_duration", "--phase-b-duration"},
    {"RigSynthOptions::lead_in", "--lead-in"},
    {"RigSynthOptions::tail", "--tail"},
};

constexpr FieldFlag kReplayFlags[] = {
    {"ReplayOptions::J", "--J"},
    {"ReplayOptions::b", "--b"},
    {"ReplayOptions::c", "--c"},
    {"ReplayOptions::vt", "--vt"},
    {"ReplayOptions::kp", "--kp"},
    {"ReplayOptions::kv", "--kv"},
    {"ReplayOptions::L", "--L"},
    {"ReplayOptions::nu", "--nu"},
    {"ReplayOptions::k1", "--k1"},
    {"ReplayOptions::spectrum_from", "--spectrum-from"},
    {"ReplayOptions::initial_velocity", "--v0"},
    {"ReplayOptions::rtol", "--rtol"},
    {"ReplayOptions::atol", "--atol"},
    {"ReplayOptions::max_steps", "--max-steps"},
    {"ReplayOptions::observers", "--observers"},
    {"ReplayOptions::solvers", "--solvers"},
};

// ---------------------------------------------------------------------------------------------
struct SynthArgs {
  std::string experiment, out;
  std::optional<double> J, b, c, vt, kp, kv, L, nu, k1, T;
  std::optional<std::string> scheme, gamma, thh_0, prior;
  std::uint64_t seed = RigSynthOptions{}.seed;
  bool ideal = false;
  std::optional<double> counts_per_rev, disturbance, duty_noise, asymmetry, stribeck_ratio,
      backlash_deg;
  std::optional<int> latency_samples, substeps, levels, lead_in, tail;
  std::optional<double> hold, phase_b_duration;
  bool json = false;
};

RigExperiment ParseExperiment(const std::string& name) {
  if (name == "identification") return RigExperiment::kIdentification;
  if (name == "tracking") return RigExperiment::kTracking;
  throw UsageError("--experiment: unknown experiment '" + name + "' (identification, tracking)");
}

// The plant and its non-idealities; --ideal starts from the tanh model itself.
void ApplySynthPlant(const SynthArgs& a, RigSynthOptions* o) {
  const double J = a.J.value_or(o->plant.J), b = a.b.value_or(o->plant.b),
               c = a.c.value_or(o->plant.c);
  o->vt = a.vt.value_or(o->vt);
  if (a.ideal) {
    o->plant = RigPlantParams::Ideal(J, b, c, o->vt);
    o->disturbance_std = 0;
  } else {
    o->plant.J = J;
    o->plant.b = b;
    o->plant.c = c;
  }
  if (a.asymmetry) o->plant.coulomb_asymmetry = *a.asymmetry;
  if (a.stribeck_ratio) o->plant.stribeck_ratio = *a.stribeck_ratio;
  if (a.backlash_deg) {
    // Checked in the option's own unit: the struct holds radians.
    if (!(std::isfinite(*a.backlash_deg) && *a.backlash_deg >= 0))
      throw UsageError(FieldMessage("--backlash-deg", *a.backlash_deg, "must be >= 0"));
    if (a.ideal && *a.backlash_deg > 0)
      throw UsageError(FieldMessage("--backlash-deg", *a.backlash_deg,
                                    "the --ideal plant has a rigid gear and no backlash"));
    o->plant.backlash = *a.backlash_deg * std::numbers::pi / 180.0;
  }
}

void ApplySynthSampling(const SynthArgs& a, RigSynthOptions* o) {
  if (a.counts_per_rev) o->counts_per_rev = *a.counts_per_rev;
  if (a.disturbance) o->disturbance_std = *a.disturbance;
  if (a.duty_noise) o->duty_noise_std = *a.duty_noise;
  if (a.latency_samples) o->latency_samples = *a.latency_samples;
  if (a.substeps) o->substeps = *a.substeps;
  if (a.levels) o->levels = *a.levels;
  if (a.hold) o->hold = *a.hold;
  if (a.phase_b_duration) o->phase_b_duration = *a.phase_b_duration;
  if (a.lead_in) o->lead_in = *a.lead_in;
  if (a.tail) o->tail = *a.tail;
  o->seed = a.seed;
}

void ApplySynthController(const SynthArgs& a, RigSynthOptions* o) {
  if (a.scheme) {
    const auto s = ParseScheme(*a.scheme);
    if (!s) throw UsageError("--scheme: unknown scheme '" + *a.scheme + "' (ii, sta-sign, sta-bl)");
    // The synthesised rig's 500 Hz loop steps its observer by explicit Euler (docs/model.md §1.6).
    if (*s == Scheme::kStaImplicit)
      throw UsageError(
          "--scheme: sta-implicit is not available in rig-synth (ii, sta-sign, sta-bl)");
    o->scheme = *s;
  }
  if (a.kp) o->gains.kp = *a.kp;
  if (a.kv) o->gains.kv = *a.kv;
  if (a.L) o->L = *a.L;
  if (a.nu) o->nu = *a.nu;
  if (a.k1) o->k1 = *a.k1;
  if (a.T) o->T = *a.T;
  if (a.gamma) o->gamma = ParseList<2>("--gamma", *a.gamma);
  if (a.thh_0) o->thh_0 = ParseList<2>("--thh-0", *a.thh_0);
  if (a.prior) o->prior = ParseList<2>("--prior", *a.prior);
}

RigSynthOptions BuildSynth(const SynthArgs& a) {
  RigSynthOptions o;
  o.experiment = ParseExperiment(a.experiment);
  ApplySynthPlant(a, &o);
  ApplySynthSampling(a, &o);
  ApplySynthController(a, &o);
  std::string error;
  if (!o.IsValid(&error))
    throw UsageError(InFlagWords(InFlagWords(error, kSynthFlags), kControllerFlags));
  return o;
}

void AddSynthOptions(CLI::App* sub, SynthArgs* a) {
  // The defaults in the help are the structs' own.
  const RigSynthOptions d;
  sub->add_option("--experiment", a->experiment, "identification | tracking")->required();
  sub->add_option("--out", a->out, "Log file to write")->required();
  sub->add_option("--J", a->J, "Inertia J" + HelpDefault(d.plant.J));
  sub->add_option("--b", a->b, "Viscous friction b" + HelpDefault(d.plant.b));
  sub->add_option("--c", a->c,
                  "Coulomb friction c (mean of both directions)" + HelpDefault(d.plant.c));
  sub->add_option("--vt", a->vt, "tanh sharpness of the model" + HelpDefault(d.vt));
  sub->add_option("--seed", a->seed,
                  "Random seed (encoder phase, backlash start, disturbance)" +
                      HelpDefault(static_cast<double>(d.seed)));
  sub->add_option(
      "--scheme", a->scheme,
      "Tracking observer: sta-sign | sta-bl | ii [" + std::string(SchemeName(d.scheme)) + "]");
  sub->add_option("--kp", a->kp, "Tracking law kp" + HelpDefault(d.gains.kp));
  sub->add_option("--kv", a->kv, "Tracking law kv" + HelpDefault(d.gains.kv));
  sub->add_option("--L", a->L, "STA gain bound L" + HelpDefault(d.L));
  sub->add_option("--nu", a->nu, "STA boundary-layer factor" + HelpDefault(d.nu));
  sub->add_option("--k1", a->k1, "I&I gain k1" + HelpDefault(d.k1));
  sub->add_option("--gamma", a->gamma, "I&I adaptation gains g1,g2" + HelpDefault(d.gamma));
  sub->add_option("--thh-0", a->thh_0, "I&I initial estimate a,b" + HelpDefault(d.thh_0));
  sub->add_option("--prior", a->prior, "STA friction prior a,b [b,c]");
  sub->add_option("--T", a->T, "Tracking duration in seconds" + HelpDefault(d.T));
  sub->add_flag("--ideal", a->ideal,
                "Plant = the tanh model exactly (no asymmetry, Stribeck, backlash, disturbance)");
  sub->add_option("--counts-per-rev", a->counts_per_rev,
                  "Encoder counts per output rev" + HelpDefault(d.counts_per_rev));
  sub->add_option("--latency-samples", a->latency_samples,
                  "Input latency in samples" + HelpDefault(d.latency_samples));
  sub->add_option("--disturbance", a->disturbance,
                  "Torque noise std, duty units" + HelpDefault(d.disturbance_std));
  sub->add_option(
      "--duty-noise", a->duty_noise,
      "Noise std of the logged (measured) duty around the command" + HelpDefault(d.duty_noise_std));
  sub->add_option("--asymmetry", a->asymmetry,
                  "Coulomb asymmetry (c+ - c-)/c" + HelpDefault(d.plant.coulomb_asymmetry));
  sub->add_option("--stribeck-ratio", a->stribeck_ratio,
                  "Static / Coulomb friction" + HelpDefault(d.plant.stribeck_ratio));
  sub->add_option("--backlash-deg", a->backlash_deg,
                  fmt::format("Gearbox backlash, total, degrees [{:g}]",
                              d.plant.backlash * 180.0 / std::numbers::pi));
  sub->add_option("--substeps", a->substeps,
                  "RK4 plant steps per sample" + HelpDefault(d.substeps));
  sub->add_option("--levels", a->levels,
                  "Identification: duty levels of Phase A" + HelpDefault(d.levels));
  sub->add_option("--hold", a->hold, "Identification: s per level and direction [max(2, 12 J/b)]");
  sub->add_option(
      "--phase-b-duration", a->phase_b_duration,
      "Identification: s per Phase B sinusoid (0.5, 1, 2 Hz)" + HelpDefault(d.phase_b_duration));
  sub->add_option(
      "--lead-in", a->lead_in,
      "Identification: samples at duty 0 before the staircase" + HelpDefault(d.lead_in));
  sub->add_option("--tail", a->tail,
                  "Identification: samples at duty 0 after Phase B" + HelpDefault(d.tail));
  sub->add_flag("--json", a->json, "Print one JSON object instead of a table");
}

int RunSynth(const SynthArgs& a) {
  const RigSynthOptions o = BuildSynth(a);
  RigLog log;
  try {
    log = SynthesiseRigLog(o);
  } catch (const RigSynthError& e) {
    throw UsageError(e.what());  // no log is written
  }
  try {
    WriteRigLog(log, a.out);
  } catch (const std::runtime_error& e) {
    throw IoError(e.what());
  }
  const std::optional<Metrics> m = LogTrackingMetrics(log);
  const double duration = log.t.back() - log.t.front();
  if (a.json) {
    nlohmann::json j{{"out", a.out},
                     {"experiment", a.experiment},
                     {"seed", o.seed},
                     {"samples", log.size()},
                     {"duration", duration}};
    if (m) {
      j["scheme"] = std::string(SchemeName(o.scheme));
      PutLogMetrics(m, &j);
    }
    PrintJson(j);
    return 0;
  }
  fmt::print("wrote {}: {} experiment, {} samples over {:g} s, seed {} (synthesised)\n", a.out,
             a.experiment, log.size(), duration, o.seed);
  if (m)
    fmt::print("  {} kp {:g} kv {:g}: ISE {:.6g}  ITAE {:.6g}  ISC {:.6g} (from the log)\n",
               SchemeName(o.scheme), o.gains.kp, o.gains.kv, m->ise, m->itae, m->isc);
  return 0;
}

// ---------------------------------------------------------------------------------------------
struct IdentifyArgs {
  std::string file;
  std::optional<double> vt, window;
  bool json = false;
};

IdentificationOptions BuildIdentification(const IdentifyArgs& a) {
  IdentificationOptions o;
  if (a.vt) {
    if (!(std::isfinite(*a.vt) && *a.vt > 0))
      throw UsageError(FieldMessage("--vt", *a.vt, "must be > 0"));
    o.vt = a.vt;
  }
  if (a.window) {
    if (!(std::isfinite(*a.window) && *a.window > 0))
      throw UsageError(FieldMessage("--window", *a.window, "must be > 0"));
    o.window = *a.window;
  }
  return o;
}

nlohmann::json IdentificationJson(const std::string& file, const IdentificationResult& r) {
  nlohmann::json segs = nlohmann::json::array();
  for (const SteadySegment& s : r.segments)
    segs.push_back({{"t_begin", s.t_begin},
                    {"t_end", s.t_end},
                    {"duty", s.duty},
                    {"velocity", s.velocity},
                    {"drift", s.drift},
                    {"used", s.used}});
  return {{"file", file},
          {"J", r.J},
          {"b", r.b},
          {"c", r.c},
          {"vt", r.vt},
          {"c_pos", Optional(r.c_pos)},
          {"c_neg", Optional(r.c_neg)},
          {"asymmetry", Optional(r.asymmetry)},
          {"latency_samples", r.latency_samples},
          {"duty_noise_sigma", r.duty_noise_sigma},
          {"level_tolerance", r.level_tolerance},
          {"phase_a_segments_used", r.segments_used},
          {"phase_a_rms_residual", r.phase_a_rms_residual},
          {"phase_b_start", r.phase_b_start},
          {"phase_b_windows", r.windows},
          {"phase_b_rms_residual", r.phase_b_rms_residual},
          {"phase_b_relative_residual", r.phase_b_relative_residual},
          {"free_fit", {{"J", r.J_free}, {"b", r.b_free}, {"c", r.c_free}}},
          {"model_rms_position_error", r.model_rms_position_error},
          {"model_max_position_error", r.model_max_position_error},
          {"model_rms_velocity_error", r.model_rms_velocity_error},
          {"segments", segs}};
}

void PrintIdentification(const std::string& file, const IdentificationResult& r) {
  fmt::print("{}: two-phase identification of J q'' + b q' + c tanh({:g} q') = u\n", file, r.vt);
  fmt::print("  Phase A ({} of {} constant-duty segments used, position endpoints)\n",
             r.segments_used, r.segments.size());
  if (r.level_tolerance > 0)
    fmt::print("    levels            duty noise sigma {:.3g}, tolerance {:.3g}\n",
               r.duty_noise_sigma, r.level_tolerance);
  fmt::print("    b                 {:.6g}\n", r.b);
  fmt::print("    c                 {:.6g}\n", r.c);
  if (r.asymmetry)
    fmt::print("    c+ / c-           {:.6g} / {:.6g}   asymmetry (c+ - c-)/c {:+.2f}%\n", *r.c_pos,
               *r.c_neg, 100 * *r.asymmetry);
  fmt::print("    rms residual      {:.3g} (duty)\n", r.phase_a_rms_residual);
  fmt::print("  Phase B (from t = {:g} s, {} windows, b and c pinned)\n", r.phase_b_start,
             r.windows);
  fmt::print("    J                 {:.6g}\n", r.J);
  fmt::print("    rms residual      {:.3g} duty s ({:.2f}% of int u)\n", r.phase_b_rms_residual,
             100 * r.phase_b_relative_residual);
  fmt::print("    free fit          J {:.6g}  b {:.6g}  c {:.6g}\n", r.J_free, r.b_free, r.c_free);
  fmt::print(
      "    model vs log      position rms {:.3g} rad, max {:.3g} rad; velocity rms "
      "{:.3g} rad/s\n",
      r.model_rms_position_error, r.model_max_position_error, r.model_rms_velocity_error);
}

int RunIdentify(const IdentifyArgs& a) {
  const IdentificationOptions o = BuildIdentification(a);
  const RigLog log = ReadLogOrThrow(a.file);
  IdentificationResult r;
  try {
    r = Identify(log, o);
  } catch (const IdentificationError& e) {
    throw UsageError(a.file + ": " + e.what());
  }
  if (a.json) {
    PrintJson(IdentificationJson(a.file, r));
  } else {
    PrintIdentification(a.file, r);
  }
  return 0;
}

// ---------------------------------------------------------------------------------------------
struct ReplayArgs {
  std::string file;
  std::optional<double> J, b, c, vt, kp, kv, L, nu, k1, rtol, atol, v0;
  std::optional<long> max_steps;
  std::optional<std::string> gamma, thh_0, prior, observers, solvers;
  double spectrum_from = ReplayOptions{}.spectrum_from;
  bool json = false;
};

ReplayOptions BuildReplay(const ReplayArgs& a) {
  ReplayOptions o;
  o.J = a.J;
  o.b = a.b;
  o.c = a.c;
  o.vt = a.vt;
  o.kp = a.kp;
  o.kv = a.kv;
  o.L = a.L;
  o.nu = a.nu;
  o.k1 = a.k1;
  if (a.gamma) o.gamma = ParseList<2>("--gamma", *a.gamma);
  if (a.thh_0) o.thh_0 = ParseList<2>("--thh-0", *a.thh_0);
  if (a.prior) o.prior = ParseList<2>("--prior", *a.prior);
  if (a.observers) o.observers = SplitNames(*a.observers);
  if (a.solvers) o.solvers = SplitNames(*a.solvers);
  if (a.rtol) o.rtol = *a.rtol;
  if (a.atol) o.atol = *a.atol;
  if (a.max_steps) o.max_steps = *a.max_steps;
  o.spectrum_from = a.spectrum_from;
  o.initial_velocity = a.v0;
  std::string error;
  CheckValid(o.IsValid(&error), error, kReplayFlags);
  return o;
}

std::string Names(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "" : ",") + n;
  return out;
}

// "[log's, else <the paper's rig>]".
std::string LogsElse(const std::string& value) { return " [log's, else " + value + "]"; }
std::string LogsElse(double x) { return LogsElse(ShortestNumber(x)); }

void AddReplayModelOptions(CLI::App* sub, ReplayArgs* a) {
  constexpr RigParameters r = kPaperRig;
  sub->add_option("--J", a->J, "Model inertia" + LogsElse(r.J));
  sub->add_option("--b", a->b, "Model viscous friction" + LogsElse(r.b));
  sub->add_option("--c", a->c, "Model Coulomb friction" + LogsElse(r.c));
  sub->add_option("--vt", a->vt, "Model tanh sharpness" + LogsElse(r.vt));
  sub->add_option("--kp", a->kp, "Law kp" + LogsElse(r.kp));
  sub->add_option("--kv", a->kv, "Law kv" + LogsElse(r.kv));
  sub->add_option("--L", a->L, "STA L" + LogsElse(r.L));
  sub->add_option("--nu", a->nu, "STA boundary-layer factor" + LogsElse(r.nu));
  sub->add_option("--k1", a->k1, "I&I k1" + LogsElse(r.k1));
  sub->add_option(
      "--gamma", a->gamma,
      "I&I gains g1,g2" + LogsElse(ShortestNumber(r.gamma[0]) + "," + ShortestNumber(r.gamma[1])));
  sub->add_option("--thh-0", a->thh_0,
                  "I&I initial estimate" +
                      LogsElse(ShortestNumber(r.thh_0[0]) + "," + ShortestNumber(r.thh_0[1])));
  sub->add_option("--prior", a->prior, "STA and fd friction prior" + LogsElse("b,c"));
}

void AddReplayOptions(CLI::App* sub, ReplayArgs* a) {
  const ReplayOptions d;
  sub->add_option("file", a->file, "Rig log")->required();
  AddReplayModelOptions(sub, a);
  sub->add_option("--observers", a->observers, "Comma list [" + Names(d.observers) + "]");
  std::string known;
  for (const std::string& s : ReplaySolvers()) known += (known.empty() ? "" : ", ") + s;
  sub->add_option("--solvers", a->solvers,
                  "Comma list of " + known + " [" + Names(DefaultReplaySolvers()) + "]");
  sub->add_option("--rtol", a->rtol, "Relative tolerance (adaptive solvers)" + HelpDefault(d.rtol));
  sub->add_option("--atol", a->atol, "Absolute tolerance (adaptive solvers)" + HelpDefault(d.atol));
  sub->add_option("--max-steps", a->max_steps,
                  "Step limit per sample interval" + HelpDefault(static_cast<double>(d.max_steps)));
  sub->add_option("--v0", a->v0, "Model start velocity [smoothed derivative at t_0]");
  sub->add_option("--spectrum-from", a->spectrum_from,
                  "Spectrum window start in s" + HelpDefault(d.spectrum_from));
  sub->add_flag("--json", a->json, "Print one JSON object instead of a table");
}

nlohmann::json RunJson(const ReplayResult& res, const ReplayRun& r) {
  nlohmann::json j;
  j["observer"] = r.observer;
  j["solver"] = r.solver;
  j["status"] = std::string(StatusName(r.status));
  j["message"] = r.message;
  PutLogMetrics(res.log_metrics, &j);
  j["velocity_rms_error"] = Number(r.velocity_rms_error);
  j["velocity_max_error"] = Number(r.velocity_max_error);
  j["position_rms_error"] = Optional(r.position_rms_error);
  j["position_max_error"] = Optional(r.position_max_error);
  j["control_rms_vs_log"] = Optional(r.control_rms_vs_log);
  j["isc_replayed"] = Optional(r.isc_replayed);
  j["control_signal"] = r.observer == "model" ? "logged duty" : "replayed control";
  j["spectrum"] = r.bands ? BandsJson(*r.bands) : nlohmann::json();
  j["steps"] = r.stats.steps;
  j["rhs_evals"] = r.stats.rhs_evals;
  j["rejected_steps"] = r.stats.rejected_steps;
  return j;
}

nlohmann::json ReplayJson(const std::string& file, const ReplayResult& r) {
  nlohmann::json runs = nlohmann::json::array();
  for (const ReplayRun& run : r.runs) runs.push_back(RunJson(r, run));
  nlohmann::json model{{"J", r.model.J},   {"b", r.model.th1}, {"c", r.model.th2},
                       {"vt", r.model.vt}, {"kp", r.gains.kp}, {"kv", r.gains.kv},
                       {"L", r.L},         {"nu", r.nu},       {"k1", r.k1},
                       {"gamma", r.gamma}, {"thh_0", r.thh_0}, {"prior", r.prior}};
  nlohmann::json logj{
      {"file", file},         {"samples", r.samples}, {"sample_period", r.sample_period},
      {"t_begin", r.t_begin}, {"t_end", r.t_end},     {"latency_samples", r.latency_samples}};
  PutLogMetrics(r.log_metrics, &logj);
  logj["duty_spectrum"] = BandsJson(r.log_bands);
  return {{"log", logj}, {"parameters", model}, {"runs", runs}};
}

void PrintReplayHeader(const std::string& file, const ReplayResult& r, double spectrum_from) {
  fmt::print("{}: {} samples at {:g} s over [{:g}, {:g}] s, latency {} sample(s)\n", file,
             r.samples, r.sample_period, r.t_begin, r.t_end, r.latency_samples);
  fmt::print("  model J {:g} b {:g} c {:g} vt {:g};  law kp {:g} kv {:g};  STA L {:g}\n", r.model.J,
             r.model.th1, r.model.th2, r.model.vt, r.gains.kp, r.gains.kv, r.L);
  if (r.log_metrics)
    fmt::print("  from the log: ISE {:.6g}  ITAE {:.6g}  ISC {:.6g}\n", r.log_metrics->ise,
               r.log_metrics->itae, r.log_metrics->isc);
  else
    fmt::print("  the log has no reference: no ISE/ITAE, no replayed control\n");
  fmt::print(
      "  v: velocity against the smoothed derivative of the log (rad/s); q: model "
      "position against the log (rad);\n  u-duty: rms of the replayed control minus the "
      "logged duty; energy fractions of the control from t = {:g} s\n",
      spectrum_from);
}

void PrintReplayRuns(const ReplayResult& r) {
  fmt::print("  {:<9}{:<10}{:<9}{:>10}{:>10}{:>10}{:>10}{:>8}{:>8}{:>8}\n", "observer", "solver",
             "status", "v rms", "v max", "q rms", "u-duty", "<5Hz", "20-100", "nyq");
  std::vector<std::string> notes;
  auto opt = [](const std::optional<double>& x) {
    return x ? fmt::format("{:.3g}", *x) : std::string("-");
  };
  for (const ReplayRun& run : r.runs) {
    if (run.status != SimulationStatus::kOk) {
      fmt::print("  {:<9}{:<10}{:<9}  (note {})\n", run.observer, run.solver,
                 StatusName(run.status), notes.size() + 1);
      notes.push_back(run.observer + " " + run.solver + ": " + run.message);
      continue;
    }
    fmt::print("  {:<9}{:<10}{:<9}{:>10.3g}{:>10.3g}{:>10}{:>10}{:>8}{:>8}{:>8}\n", run.observer,
               run.solver, StatusName(run.status), run.velocity_rms_error, run.velocity_max_error,
               opt(run.position_rms_error), opt(run.control_rms_vs_log), BandFraction(run.bands, 0),
               BandFraction(run.bands, 1), BandFraction(run.bands, 2));
  }
  for (std::size_t i = 0; i < notes.size(); ++i) {
    std::string note = notes[i];
    for (char& ch : note)
      if (ch == '\n') ch = ' ';
    fmt::print("  note {}: {}\n", i + 1, note);
  }
}

int RunReplay(const ReplayArgs& a) {
  const ReplayOptions o = BuildReplay(a);
  const RigLog log = ReadLogOrThrow(a.file);
  const ReplayResult r = Replay(log, o);
  if (a.json) {
    PrintJson(ReplayJson(a.file, r));
    return 0;
  }
  PrintReplayHeader(a.file, r, a.spectrum_from);
  PrintReplayRuns(r);
  return 0;
}

}  // namespace

void RegisterRigSynth(CLI::App& app, Action* action) {
  auto a = std::make_shared<SynthArgs>();
  CLI::App* sub = app.add_subcommand(
      "rig-synth", "Synthesise a rig log from the non-ideal rig plant (identification, tracking)");
  AddSynthOptions(sub, a.get());
  sub->callback([a, action] { *action = [a] { return RunSynth(*a); }; });
}

void RegisterIdentify(CLI::App& app, Action* action) {
  auto a = std::make_shared<IdentifyArgs>();
  CLI::App* sub =
      app.add_subcommand("identify", "Two-phase identification of J, b, c from a rig log");
  sub->add_option("file", a->file, "Rig log (identification experiment)")->required();
  sub->add_option("--vt", a->vt,
                  "tanh sharpness, fixed [log's vt, else " + ShortestNumber(kPaperRig.vt) + "]");
  sub->add_option(
      "--window", a->window,
      "Phase B integration window in seconds" + HelpDefault(IdentificationOptions{}.window));
  sub->add_flag("--json", a->json, "Print one JSON object instead of a table");
  sub->callback([a, action] { *action = [a] { return RunIdentify(*a); }; });
}

void RegisterReplay(CLI::App& app, Action* action) {
  auto a = std::make_shared<ReplayArgs>();
  CLI::App* sub = app.add_subcommand(
      "replay", "Replay a rig log through every observer and the rig model with every solver");
  AddReplayOptions(sub, a.get());
  sub->callback([a, action] { *action = [a] { return RunReplay(*a); }; });
}

}  // namespace obsverify::cli
