// obsverify identify: J, b, c from an identification rig log (docs/model.md §5,
// docs/rig_log_format.md).
#include <fmt/format.h>

#include <cmath>
#include <memory>
#include <optional>
#include <string>

#include "cli/cli_util.h"
#include "cli/commands.h"
#include "cli/rig_common.h"
#include "models/field_message.h"
#include "models/rig_parameters.h"
#include "replay/identification.h"
#include "replay/rig_log.h"

namespace obsverify::cli {
namespace {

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

}  // namespace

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

}  // namespace obsverify::cli
