// obsverify workprecision: error against cost for every solver on one closed loop.
#include <fmt/format.h>

#include <cmath>
#include <memory>
#include <optional>

#include "cli/cli_util.h"
#include "cli/commands.h"
#include "solvers/simulation_result.h"
#include "studies/work_precision.h"

namespace obsverify::cli {
namespace {

nlohmann::json Num(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(); }

struct WorkPrecisionArgs {
  std::string scheme = "ii";
  double kp = 1600, kv = 1100, L = 15, T = 60, layer_h = 1e-3;
  // Unset: the defaults; given, parsed (an empty value is refused, not read as the default).
  std::optional<std::string> solvers, dts, rtols;
  int repeats = 3;
  double repeat_budget = 1.0;
  bool json = false;
};

WorkPrecisionOptions BuildWorkPrecision(const WorkPrecisionArgs& a) {
  WorkPrecisionOptions o;
  const auto scheme = ParseScheme(a.scheme);
  if (!scheme) throw UsageError("--scheme: unknown scheme '" + a.scheme + "'");
  o.config.scheme = *scheme;
  o.config.gains = {a.kp, a.kv};
  o.config.L = a.L;
  o.config.layer_h = a.layer_h;
  o.T = a.T;
  o.repeats = a.repeats;
  o.repeat_budget_seconds = a.repeat_budget;
  if (a.solvers) {
    std::size_t start = 0;
    while (true) {
      const std::size_t comma = a.solvers->find(',', start);
      o.solvers.push_back(a.solvers->substr(start, comma - start));
      if (comma == std::string::npos) break;
      start = comma + 1;
    }
  }
  if (a.dts) o.dts = ParseNumbers("--dts", *a.dts);
  if (a.rtols) o.rtols = ParseNumbers("--rtols", *a.rtols);
  std::string error;
  static constexpr FieldFlag kFlags[] = {
      {"WorkPrecisionOptions::repeats", "--repeats"},
      {"WorkPrecisionOptions::repeat_budget_seconds", "--repeat-budget"},
      {"WorkPrecisionOptions::dts", "--dts"},
      {"WorkPrecisionOptions::rtols", "--rtols"},
      {"WorkPrecisionOptions::T", "--T"}};
  if (!o.IsValid(&error)) throw UsageError(InFlagWords(error, kFlags));
  return o;
}

nlohmann::json WorkPrecisionJson(const std::string& scheme, const WorkPrecisionResult& r) {
  nlohmann::json j;
  j["scheme"] = scheme;
  j["reference"] = r.reference;
  const bool ok = r.reference_status == SimulationStatus::kOk;
  j["status"] = ok ? "ok" : "failed";
  j["reference_status"] = std::string(StatusName(r.reference_status));
  if (!ok) j["message"] = "the reference failed: " + r.reference_message;
  j["reference_ise"] = Num(r.reference_metrics.ise);
  j["reference_isc"] = Num(r.reference_metrics.isc);
  j["points"] = nlohmann::json::array();
  for (const WorkPrecisionPoint& p : r.points) {
    j["points"].push_back({{"solver", p.solver},
                           {"dt", Num(p.dt)},
                           {"rtol", Num(p.rtol)},
                           {"status", std::string(StatusName(p.status))},
                           {"ise", Num(p.metrics.ise)},
                           {"isc", Num(p.metrics.isc)},
                           {"ise_error", Num(p.ise_error)},
                           {"isc_error", Num(p.isc_error)},
                           {"median_seconds", p.median_seconds},
                           {"timed_runs", p.timed_runs},
                           {"steps", p.stats.steps},
                           {"rhs_evals", p.stats.rhs_evals},
                           {"rejected_steps", p.stats.rejected_steps}});
  }
  return j;
}

void PrintWorkPrecision(const WorkPrecisionArgs& a, const WorkPrecisionResult& r) {
  fmt::print("work-precision, scheme {}, (kp, kv) = ({:g}, {:g}), T = {:g} s\n", a.scheme, a.kp,
             a.kv, a.T);
  if (r.reference_status != SimulationStatus::kOk) {
    fmt::print("reference: {}  {}: {}\nfailed: no reference, no errors to measure\n", r.reference,
               StatusName(r.reference_status), r.reference_message);
    return;
  }
  fmt::print("reference: {}  ISE {:.10g}  ISC {:.10g}\n", r.reference, r.reference_metrics.ise,
             r.reference_metrics.isc);
  fmt::print("{:<14} {:>10} {:>10} {:>11} {:>11} {:>11} {:>10} {:>9}\n", "solver", "h", "rtol",
             "ISE err", "ISC err", "median s", "rhs", "status");
  for (const WorkPrecisionPoint& p : r.points) {
    fmt::print("{:<14} {:>10.3g} {:>10.3g} {:>11.3e} {:>11.3e} {:>11.4g} {:>10} {:>9}\n", p.solver,
               p.dt, p.rtol, p.ise_error, p.isc_error, p.median_seconds, p.stats.rhs_evals,
               StatusName(p.status));
  }
}

int RunWorkPrecisionCommand(const WorkPrecisionArgs& a) {
  const WorkPrecisionResult r = RunWorkPrecision(BuildWorkPrecision(a));
  if (a.json) {
    PrintJson(WorkPrecisionJson(a.scheme, r));
  } else {
    PrintWorkPrecision(a, r);
  }
  // Without its reference the comparison did not happen: a numerical outcome, exit 1.
  return r.reference_status == SimulationStatus::kOk ? 0 : kExitFailure;
}

}  // namespace

void RegisterWorkPrecision(CLI::App& app, Action* action) {
  auto a = std::make_shared<WorkPrecisionArgs>();
  CLI::App* sub = app.add_subcommand(
      "workprecision", "Error against median time for every solver over a ladder of h or rtol");
  sub->add_option("--scheme", a->scheme, "ii | sta-sign | sta-bl [ii]");
  sub->add_option("--kp", a->kp, "Proportional gain [1600]");
  sub->add_option("--kv", a->kv, "Derivative gain [1100]");
  sub->add_option("--L", a->L, "STA gain bound [15]");
  sub->add_option("--T", a->T, "Horizon in seconds [60]");
  sub->add_option("--layer-h", a->layer_h,
                  "Boundary-layer h, held fixed so that every solver integrates one ODE [1e-3]");
  sub->add_option("--solvers", a->solvers, "Comma-separated solver names [all]");
  sub->add_option("--dts", a->dts, "Step ladder of the fixed-step solvers [1e-3,...,6.25e-5]");
  sub->add_option("--rtols", a->rtols, "Tolerance ladder of the adaptive solvers [1e-4..1e-8]");
  sub->add_option("--repeats", a->repeats,
                  "Timing runs of a point at most; the median is reported [3]");
  sub->add_option("--repeat-budget", a->repeat_budget,
                  "Seconds: a point is run again only while its runs took less [1]");
  sub->add_flag("--json", a->json, "Print one JSON object instead of a table");
  sub->callback([a, action] { *action = [a] { return RunWorkPrecisionCommand(*a); }; });
}

}  // namespace obsverify::cli
