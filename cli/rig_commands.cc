// obsverify rig-synth, identify, replay: rig logs (docs/model.md §5, docs/rig_log_format.md).
#include <fmt/format.h>

#include <cmath>
#include <memory>
#include <numbers>
#include <optional>
#include <string>

#include "cli/cli_util.h"
#include "cli/commands.h"
#include "replay/identification.h"
#include "replay/replay.h"
#include "replay/rig_log.h"
#include "replay/rig_metrics.h"
#include "replay/rig_synth.h"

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

// ---------------------------------------------------------------------------------------------
struct SynthArgs {
  std::string experiment, out;
  std::optional<double> J, b, c, vt, kp, kv, L, nu, k1, T;
  std::optional<std::string> scheme, gamma, thh_0, prior;
  std::uint64_t seed = 1;
  bool ideal = false;
  std::optional<double> counts_per_rev, disturbance, asymmetry, stribeck_ratio, backlash_deg;
  std::optional<int> latency_samples, substeps, levels;
  std::optional<double> hold, phase_b_duration;
  bool json = false;
};

RigSynthOptions BuildSynth(const SynthArgs& a) {
  RigSynthOptions o;
  if (a.experiment == "identification") {
    o.experiment = RigExperiment::kIdentification;
  } else if (a.experiment == "tracking") {
    o.experiment = RigExperiment::kTracking;
  } else {
    throw UsageError("--experiment: unknown experiment '" + a.experiment +
                     "' (identification, tracking)");
  }
  const double J = a.J.value_or(o.plant.J), b = a.b.value_or(o.plant.b),
               c = a.c.value_or(o.plant.c);
  o.vt = a.vt.value_or(o.vt);
  if (a.ideal) {
    o.plant = RigPlantParams::Ideal(J, b, c, o.vt);
    o.disturbance_std = 0;
  } else {
    o.plant.J = J;
    o.plant.b = b;
    o.plant.c = c;
  }
  if (a.asymmetry) o.plant.coulomb_asymmetry = *a.asymmetry;
  if (a.stribeck_ratio) o.plant.stribeck_ratio = *a.stribeck_ratio;
  if (a.backlash_deg) o.plant.backlash = *a.backlash_deg * std::numbers::pi / 180.0;
  if (a.counts_per_rev) o.counts_per_rev = *a.counts_per_rev;
  if (a.disturbance) o.disturbance_std = *a.disturbance;
  if (a.latency_samples) o.latency_samples = *a.latency_samples;
  if (a.substeps) o.substeps = *a.substeps;
  if (a.levels) o.levels = *a.levels;
  if (a.hold) o.hold = *a.hold;
  if (a.phase_b_duration) o.phase_b_duration = *a.phase_b_duration;
  o.seed = a.seed;
  if (a.scheme) {
    const auto s = ParseScheme(*a.scheme);
    if (!s) throw UsageError("--scheme: unknown scheme '" + *a.scheme + "' (ii, sta-sign, sta-bl)");
    // The synthesised rig's 500 Hz loop steps its observer by explicit Euler (docs/model.md §1.6).
    if (*s == Scheme::kStaImplicit)
      throw UsageError(
          "--scheme: sta-implicit is not available in rig-synth (ii, sta-sign, sta-bl)");
    o.scheme = *s;
  }
  if (a.kp) o.gains.kp = *a.kp;
  if (a.kv) o.gains.kv = *a.kv;
  if (a.L) o.L = *a.L;
  if (a.nu) o.nu = *a.nu;
  if (a.k1) o.k1 = *a.k1;
  if (a.T) o.T = *a.T;
  if (a.gamma) o.gamma = ParseList<2>("--gamma", *a.gamma);
  if (a.thh_0) o.thh_0 = ParseList<2>("--thh-0", *a.thh_0);
  if (a.prior) o.prior = ParseList<2>("--prior", *a.prior);
  std::string error;
  if (!o.IsValid(&error)) throw UsageError(error);
  return o;
}

// ---------------------------------------------------------------------------------------------
struct ReplayArgs {
  std::string file;
  std::optional<double> J, b, c, vt, kp, kv, L, nu, k1, rtol, atol, v0;
  std::optional<long> max_steps;
  std::optional<std::string> gamma, thh_0, prior, observers, solvers;
  double spectrum_from = 2;
  bool json = false;
};

nlohmann::json RunJson(const ReplayResult& res, const ReplayRun& r) {
  nlohmann::json j;
  j["observer"] = r.observer;
  j["solver"] = r.solver;
  j["status"] = std::string(StatusName(r.status));
  j["message"] = r.message;
  const bool m = res.log_metrics.has_value();
  j["ise"] = m ? Number(res.log_metrics->ise) : nlohmann::json();
  j["itae"] = m ? Number(res.log_metrics->itae) : nlohmann::json();
  j["isc"] = m ? Number(res.log_metrics->isc) : nlohmann::json();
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

}  // namespace

void RegisterRigSynth(CLI::App& app, Action* action) {
  auto a = std::make_shared<SynthArgs>();
  CLI::App* sub = app.add_subcommand(
      "rig-synth", "Synthesise a rig log from the non-ideal rig plant (identification, tracking)");
  sub->add_option("--experiment", a->experiment, "identification | tracking")->required();
  sub->add_option("--out", a->out, "Log file to write")->required();
  sub->add_option("--J", a->J, "Inertia J [0.0287]");
  sub->add_option("--b", a->b, "Viscous friction b [0.1102]");
  sub->add_option("--c", a->c, "Coulomb friction c (mean of both directions) [0.1584]");
  sub->add_option("--vt", a->vt, "tanh sharpness of the model [20]");
  sub->add_option("--seed", a->seed,
                  "Random seed (encoder phase, backlash start, disturbance) [1]");
  sub->add_option("--scheme", a->scheme, "Tracking observer: sta-sign | sta-bl | ii [sta-sign]");
  sub->add_option("--kp", a->kp, "Tracking law kp [400]");
  sub->add_option("--kv", a->kv, "Tracking law kv [40]");
  sub->add_option("--L", a->L, "STA gain bound L [40]");
  sub->add_option("--nu", a->nu, "STA boundary-layer factor [5]");
  sub->add_option("--k1", a->k1, "I&I gain k1 [1]");
  sub->add_option("--gamma", a->gamma, "I&I adaptation gains g1,g2 [0.03,1]");
  sub->add_option("--thh-0", a->thh_0, "I&I initial estimate a,b [0,0]");
  sub->add_option("--prior", a->prior, "STA friction prior a,b [b,c]");
  sub->add_option("--T", a->T, "Tracking duration in seconds [12]");
  sub->add_flag("--ideal", a->ideal,
                "Plant = the tanh model exactly (no asymmetry, Stribeck, backlash, disturbance)");
  sub->add_option("--counts-per-rev", a->counts_per_rev, "Encoder counts per output rev [8384]");
  sub->add_option("--latency-samples", a->latency_samples, "Input latency in samples [1]");
  sub->add_option("--disturbance", a->disturbance, "Torque noise std, duty units [0.002]");
  sub->add_option("--asymmetry", a->asymmetry, "Coulomb asymmetry (c+ - c-)/c [0.106]");
  sub->add_option("--stribeck-ratio", a->stribeck_ratio, "Static / Coulomb friction [1.4]");
  sub->add_option("--backlash-deg", a->backlash_deg, "Gearbox backlash, total, degrees [1]");
  sub->add_option("--substeps", a->substeps, "RK4 plant steps per sample [20]");
  sub->add_option("--levels", a->levels, "Identification: duty levels of Phase A [6]");
  sub->add_option("--hold", a->hold, "Identification: s per level and direction [max(2, 12 J/b)]");
  sub->add_option("--phase-b-duration", a->phase_b_duration,
                  "Identification: s per Phase B sinusoid (0.5, 1, 2 Hz) [4]");
  sub->add_flag("--json", a->json, "Print one JSON object instead of a table");
  sub->callback([a, action] {
    *action = [a]() {
      const RigSynthOptions o = BuildSynth(*a);
      const RigLog log = SynthesiseRigLog(o);
      try {
        WriteRigLog(log, a->out);
      } catch (const std::runtime_error& e) {
        throw UsageError(e.what());
      }
      const std::optional<Metrics> m = LogTrackingMetrics(log);
      if (a->json) {
        nlohmann::json j{{"out", a->out},
                         {"experiment", a->experiment},
                         {"seed", o.seed},
                         {"samples", log.size()},
                         {"duration", log.t.back() - log.t.front()}};
        if (m) {
          j["scheme"] = std::string(SchemeName(o.scheme));
          j["ise"] = Number(m->ise);
          j["itae"] = Number(m->itae);
          j["isc"] = Number(m->isc);
        }
        PrintJson(j);
        return 0;
      }
      fmt::print("wrote {}: {} experiment, {} samples over {:g} s, seed {} (synthesised)\n", a->out,
                 a->experiment, log.size(), log.t.back() - log.t.front(), o.seed);
      if (m)
        fmt::print("  {} kp {:g} kv {:g}: ISE {:.6g}  ITAE {:.6g}  ISC {:.6g} (from the log)\n",
                   SchemeName(o.scheme), o.gains.kp, o.gains.kv, m->ise, m->itae, m->isc);
      return 0;
    };
  });
}

void RegisterIdentify(CLI::App& app, Action* action) {
  struct Args {
    std::string file;
    std::optional<double> vt, window;
    bool json = false;
  };
  auto a = std::make_shared<Args>();
  CLI::App* sub =
      app.add_subcommand("identify", "Two-phase identification of J, b, c from a rig log");
  sub->add_option("file", a->file, "Rig log (identification experiment)")->required();
  sub->add_option("--vt", a->vt, "tanh sharpness, fixed [log's vt, else 20]");
  sub->add_option("--window", a->window, "Phase B integration window in seconds [0.1]");
  sub->add_flag("--json", a->json, "Print one JSON object instead of a table");
  sub->callback([a, action] {
    *action = [a]() {
      IdentificationOptions o;
      if (a->vt) {
        if (!(std::isfinite(*a->vt) && *a->vt > 0)) throw UsageError("--vt must be > 0");
        o.vt = a->vt;
      }
      if (a->window) {
        if (!(std::isfinite(*a->window) && *a->window > 0))
          throw UsageError("--window must be > 0");
        o.window = *a->window;
      }
      const RigLog log = ReadLogOrThrow(a->file);
      IdentificationResult r;
      try {
        r = Identify(log, o);
      } catch (const IdentificationError& e) {
        throw UsageError(a->file + ": " + e.what());
      }
      if (a->json) {
        nlohmann::json segs = nlohmann::json::array();
        for (const SteadySegment& s : r.segments)
          segs.push_back({{"t_begin", s.t_begin},
                          {"t_end", s.t_end},
                          {"duty", s.duty},
                          {"velocity", s.velocity},
                          {"drift", s.drift},
                          {"used", s.used}});
        PrintJson({{"file", a->file},
                   {"J", r.J},
                   {"b", r.b},
                   {"c", r.c},
                   {"vt", r.vt},
                   {"c_pos", Optional(r.c_pos)},
                   {"c_neg", Optional(r.c_neg)},
                   {"asymmetry", Optional(r.asymmetry)},
                   {"latency_samples", r.latency_samples},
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
                   {"segments", segs}});
        return 0;
      }
      fmt::print("{}: two-phase identification of J q'' + b q' + c tanh({:g} q') = u\n", a->file,
                 r.vt);
      fmt::print("  Phase A ({} of {} constant-duty segments used, position endpoints)\n",
                 r.segments_used, r.segments.size());
      fmt::print("    b                 {:.6g}\n", r.b);
      fmt::print("    c                 {:.6g}\n", r.c);
      if (r.asymmetry)
        fmt::print("    c+ / c-           {:.6g} / {:.6g}   asymmetry (c+ - c-)/c {:+.2f}%\n",
                   *r.c_pos, *r.c_neg, 100 * *r.asymmetry);
      fmt::print("    rms residual      {:.3g} (duty)\n", r.phase_a_rms_residual);
      fmt::print("  Phase B (from t = {:g} s, {} windows, b and c pinned)\n", r.phase_b_start,
                 r.windows);
      fmt::print("    J                 {:.6g}\n", r.J);
      fmt::print("    rms residual      {:.3g} duty s ({:.2f}% of int u)\n", r.phase_b_rms_residual,
                 100 * r.phase_b_relative_residual);
      fmt::print("    free fit          J {:.6g}  b {:.6g}  c {:.6g}\n", r.J_free, r.b_free,
                 r.c_free);
      fmt::print(
          "    model vs log      position rms {:.3g} rad, max {:.3g} rad; velocity rms "
          "{:.3g} rad/s\n",
          r.model_rms_position_error, r.model_max_position_error, r.model_rms_velocity_error);
      return 0;
    };
  });
}

void RegisterReplay(CLI::App& app, Action* action) {
  auto a = std::make_shared<ReplayArgs>();
  CLI::App* sub = app.add_subcommand(
      "replay", "Replay a rig log through every observer and the rig model with every solver");
  sub->add_option("file", a->file, "Rig log")->required();
  sub->add_option("--J", a->J, "Model inertia [log's, else 0.0287]");
  sub->add_option("--b", a->b, "Model viscous friction [log's, else 0.1102]");
  sub->add_option("--c", a->c, "Model Coulomb friction [log's, else 0.1584]");
  sub->add_option("--vt", a->vt, "Model tanh sharpness [log's, else 20]");
  sub->add_option("--kp", a->kp, "Law kp [log's, else 400]");
  sub->add_option("--kv", a->kv, "Law kv [log's, else 40]");
  sub->add_option("--L", a->L, "STA L [log's, else 40]");
  sub->add_option("--nu", a->nu, "STA boundary-layer factor [log's, else 5]");
  sub->add_option("--k1", a->k1, "I&I k1 [log's, else 1]");
  sub->add_option("--gamma", a->gamma, "I&I gains g1,g2 [log's, else 0.03,1]");
  sub->add_option("--thh-0", a->thh_0, "I&I initial estimate [log's, else 0,0]");
  sub->add_option("--prior", a->prior, "STA and fd friction prior [log's, else b,c]");
  sub->add_option("--observers", a->observers, "Comma list [sta-sign,sta-bl,ii,fd]");
  sub->add_option("--solvers", a->solvers,
                  "Comma list of euler, rk4, dopri5, cash-karp54, cvode-bdf, cvode-adams "
                  "[euler,rk4,dopri5,cvode-bdf]");
  sub->add_option("--rtol", a->rtol, "Relative tolerance (adaptive solvers) [1e-8]");
  sub->add_option("--atol", a->atol, "Absolute tolerance (adaptive solvers) [1e-10]");
  sub->add_option("--max-steps", a->max_steps, "Step limit per sample interval [20000]");
  sub->add_option("--v0", a->v0, "Model start velocity [smoothed derivative at t_0]");
  sub->add_option("--spectrum-from", a->spectrum_from, "Spectrum window start in s [2]");
  sub->add_flag("--json", a->json, "Print one JSON object instead of a table");
  sub->callback([a, action] {
    *action = [a]() {
      ReplayOptions o;
      o.J = a->J;
      o.b = a->b;
      o.c = a->c;
      o.vt = a->vt;
      o.kp = a->kp;
      o.kv = a->kv;
      o.L = a->L;
      o.nu = a->nu;
      o.k1 = a->k1;
      if (a->gamma) o.gamma = ParseList<2>("--gamma", *a->gamma);
      if (a->thh_0) o.thh_0 = ParseList<2>("--thh-0", *a->thh_0);
      if (a->prior) o.prior = ParseList<2>("--prior", *a->prior);
      if (a->observers) o.observers = SplitNames(*a->observers);
      if (a->solvers) o.solvers = SplitNames(*a->solvers);
      if (a->rtol) o.rtol = *a->rtol;
      if (a->atol) o.atol = *a->atol;
      if (a->max_steps) o.max_steps = *a->max_steps;
      o.spectrum_from = a->spectrum_from;
      o.initial_velocity = a->v0;
      std::string error;
      if (!o.IsValid(&error)) throw UsageError(error);
      const RigLog log = ReadLogOrThrow(a->file);
      const ReplayResult r = Replay(log, o);
      if (a->json) {
        nlohmann::json runs = nlohmann::json::array();
        for (const ReplayRun& run : r.runs) runs.push_back(RunJson(r, run));
        nlohmann::json model{{"J", r.model.J},   {"b", r.model.th1}, {"c", r.model.th2},
                             {"vt", r.model.vt}, {"kp", r.gains.kp}, {"kv", r.gains.kv},
                             {"L", r.L},         {"nu", r.nu},       {"k1", r.k1},
                             {"gamma", r.gamma}, {"thh_0", r.thh_0}, {"prior", r.prior}};
        nlohmann::json logj{
            {"file", a->file},
            {"samples", r.samples},
            {"sample_period", r.sample_period},
            {"t_begin", r.t_begin},
            {"t_end", r.t_end},
            {"latency_samples", r.latency_samples},
            {"ise", r.log_metrics ? Number(r.log_metrics->ise) : nlohmann::json()},
            {"itae", r.log_metrics ? Number(r.log_metrics->itae) : nlohmann::json()},
            {"isc", r.log_metrics ? Number(r.log_metrics->isc) : nlohmann::json()},
            {"duty_spectrum", BandsJson(r.log_bands)}};
        PrintJson({{"log", logj}, {"parameters", model}, {"runs", runs}});
        return 0;
      }
      fmt::print("{}: {} samples at {:g} s over [{:g}, {:g}] s, latency {} sample(s)\n", a->file,
                 r.samples, r.sample_period, r.t_begin, r.t_end, r.latency_samples);
      fmt::print("  model J {:g} b {:g} c {:g} vt {:g};  law kp {:g} kv {:g};  STA L {:g}\n",
                 r.model.J, r.model.th1, r.model.th2, r.model.vt, r.gains.kp, r.gains.kv, r.L);
      if (r.log_metrics)
        fmt::print("  from the log: ISE {:.6g}  ITAE {:.6g}  ISC {:.6g}\n", r.log_metrics->ise,
                   r.log_metrics->itae, r.log_metrics->isc);
      else
        fmt::print("  the log has no reference: no ISE/ITAE, no replayed control\n");
      fmt::print(
          "  v: velocity against the smoothed derivative of the log (rad/s); q: model "
          "position against the log (rad);\n  u-duty: rms of the replayed control minus the "
          "logged duty; energy fractions of the control from t = {:g} s\n",
          a->spectrum_from);
      fmt::print("  {:<9}{:<10}{:<9}{:>10}{:>10}{:>10}{:>10}{:>8}{:>8}{:>8}\n", "observer",
                 "solver", "status", "v rms", "v max", "q rms", "u-duty", "<5Hz", "20-100", "nyq");
      std::vector<std::string> notes;
      for (const ReplayRun& run : r.runs) {
        if (run.status != SimulationStatus::kOk) {
          fmt::print("  {:<9}{:<10}{:<9}  (note {})\n", run.observer, run.solver,
                     StatusName(run.status), notes.size() + 1);
          notes.push_back(run.observer + " " + run.solver + ": " + run.message);
          continue;
        }
        auto opt = [](const std::optional<double>& x) {
          return x ? fmt::format("{:.3g}", *x) : std::string("-");
        };
        fmt::print("  {:<9}{:<10}{:<9}{:>10.3g}{:>10.3g}{:>10}{:>10}{:>8}{:>8}{:>8}\n",
                   run.observer, run.solver, StatusName(run.status), run.velocity_rms_error,
                   run.velocity_max_error, opt(run.position_rms_error), opt(run.control_rms_vs_log),
                   BandFraction(run.bands, 0), BandFraction(run.bands, 1),
                   BandFraction(run.bands, 2));
      }
      for (std::size_t i = 0; i < notes.size(); ++i) {
        std::string note = notes[i];
        for (char& ch : note)
          if (ch == '\n') ch = ' ';
        fmt::print("  note {}: {}\n", i + 1, note);
      }
      return 0;
    };
  });
}

}  // namespace obsverify::cli
