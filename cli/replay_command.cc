// obsverify replay: a rig log through every observer and the rig model (docs/model.md §5,
// docs/rig_log_format.md).
#include <fmt/format.h>

#include <cmath>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cli/cli_util.h"
#include "cli/commands.h"
#include "cli/rig_common.h"
#include "models/rig_parameters.h"
#include "replay/replay.h"
#include "replay/rig_log.h"

namespace obsverify::cli {
namespace {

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
  j["total"] = NumberOrNull(b.total);
  j["resolution_hz"] = NumberOrNull(b.resolution_hz);
  nlohmann::json bands = nlohmann::json::array();
  for (const BandEnergy& e : b.bands)
    bands.push_back({{"name", e.band.name},
                     {"lo_hz", e.band.lo_hz},
                     {"hi_hz", e.band.hi_hz},
                     {"energy", NumberOrNull(e.energy)},
                     {"fraction", NumberOrNull(e.fraction)}});
  j["bands"] = bands;
  return j;
}

std::string BandFraction(const std::optional<SpectrumBands>& b, std::size_t i) {
  return b && i < b->bands.size() ? fmt::format("{:.4f}", b->bands[i].fraction) : "-";
}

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
  j["velocity_rms_error"] = NumberOrNull(r.velocity_rms_error);
  j["velocity_max_error"] = NumberOrNull(r.velocity_max_error);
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

void RegisterReplay(CLI::App& app, Action* action) {
  auto a = std::make_shared<ReplayArgs>();
  CLI::App* sub = app.add_subcommand(
      "replay", "Replay a rig log through every observer and the rig model with every solver");
  AddReplayOptions(sub, a.get());
  sub->callback([a, action] { *action = [a] { return RunReplay(*a); }; });
}

}  // namespace obsverify::cli
