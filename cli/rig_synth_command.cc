// obsverify rig-synth: a rig log from the non-ideal rig plant (docs/model.md §5,
// docs/rig_log_format.md).
#include <fmt/format.h>

#include <cmath>
#include <memory>
#include <numbers>
#include <optional>
#include <string>

#include "cli/cli_util.h"
#include "cli/commands.h"
#include "cli/rig_common.h"
#include "models/field_message.h"
#include "replay/rig_log.h"
#include "replay/rig_metrics.h"
#include "replay/rig_synth.h"

namespace obsverify::cli {
namespace {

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
    // The synthesised rig's 500 Hz loop steps its observer by explicit Euler (docs/model.md §1.7).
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

}  // namespace

void RegisterRigSynth(CLI::App& app, Action* action) {
  auto a = std::make_shared<SynthArgs>();
  CLI::App* sub = app.add_subcommand(
      "rig-synth", "Synthesise a rig log from the non-ideal rig plant (identification, tracking)");
  AddSynthOptions(sub, a.get());
  sub->callback([a, action] { *action = [a] { return RunSynth(*a); }; });
}

}  // namespace obsverify::cli
