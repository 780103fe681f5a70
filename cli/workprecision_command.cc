// obsverify workprecision: error against cost for every solver on one closed loop, or on one
// configuration of another registered model (--model).
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cli/cli_util.h"
#include "cli/commands.h"
#include "cli/model_options.h"
#include "reports/parameter_json.h"
#include "solvers/simulation_result.h"
#include "solvers/solver_registry.h"
#include "studies/model_work_precision.h"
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
  // Another model's only.
  std::optional<std::string> reference_solver, from;
  std::optional<long> max_steps;
  ModelArgs model;
};

std::vector<std::string> SplitSolvers(const std::string& text) {
  std::vector<std::string> names;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = text.find(',', start);
    names.push_back(text.substr(start, comma - start));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return names;
}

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
  if (a.solvers) o.solvers = SplitSolvers(*a.solvers);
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

// Another model's sweep: every solver over its ladder, --dts for a fixed-step one, --rtols for
// an adaptive one, whose model step (the relay's boundary layer) is the finest of --dts. By
// default the solvers the configuration cannot run on are left out, with a note.
ModelWorkPrecisionOptions BuildModelSweep(const WorkPrecisionArgs& a, const ModelRun& run,
                                          Notes* notes) {
  const WorkPrecisionOptions defaults;
  const std::vector<double> dts = a.dts ? ParseNumbers("--dts", *a.dts) : defaults.dts;
  const std::vector<double> rtols = a.rtols ? ParseNumbers("--rtols", *a.rtols) : defaults.rtols;
  const double h = *std::min_element(dts.begin(), dts.end());
  ModelWorkPrecisionOptions o;
  o.repeats = a.repeats;
  o.repeat_budget_seconds = a.repeat_budget;
  if (a.reference_solver) {
    if (a.reference_solver->empty())
      throw UsageError("--reference-solver: empty (a solver name, or none)");
    o.reference_solver = *a.reference_solver == "none" ? "" : *a.reference_solver;
  }
  std::vector<std::string> names;
  if (a.solvers) {
    names = SplitSolvers(*a.solvers);
  } else {
    for (const SolverInfo& s : Solvers()) names.emplace_back(s.name);
  }
  std::string skipped;
  for (const std::string& name : names) {
    const SolverInfo* info = FindSolver(name);
    if (info == nullptr) throw UsageError("--solvers: unknown solver '" + name + "'");
    std::vector<ModelWorkSetup> mine;
    if (info->fixed_step) {
      for (double dt : dts) mine.push_back({name, dt, NAN});
    } else {
      for (double r : rtols) mine.push_back({name, h, r});
    }
    std::string error;
    const SimulationOptions first = SetupOptions(run.options, mine.front(), o.atol_per_rtol);
    if (!a.solvers && first.IsValid(&error) && !run.config->FitsOptions(first, &error)) {
      skipped += (skipped.empty() ? "" : ", ") + name;
      continue;
    }
    o.setups.insert(o.setups.end(), mine.begin(), mine.end());
  }
  if (!skipped.empty())
    notes->push_back("solvers left out, this configuration cannot run on them: " + skipped +
                     " (name one in --solvers for the reason)");
  if (o.setups.empty()) throw UsageError("workprecision: no solver can run this configuration");
  return o;
}

nlohmann::json MetricsJson(const Model& m, const std::vector<double>& values) {
  nlohmann::json j = nlohmann::json::object();
  for (std::size_t i = 0; i < m.metrics.size(); ++i)
    j[std::string(m.metrics[i].name)] = Num(i < values.size() ? values[i] : NAN);
  return j;
}

nlohmann::json ModelWorkPrecisionJson(const ModelWorkPrecisionResult& r) {
  const Model& m = *r.model;
  const ModelRunResult& ref = r.reference_result;
  nlohmann::json j;
  j["model"] = m.name;
  j["parameters"] = reports::ParametersJson(*r.config);
  j["T"] = r.base.T;
  j["from"] = r.base.t_from;
  j["status"] = ref.ok() ? "ok" : "failed";
  if (!ref.ok()) j["message"] = "the reference failed: " + ref.message;
  j["reference"] = {{"setup", r.reference},
                    {"status", std::string(StatusName(ref.status))},
                    {"message", ref.message},
                    {"note", ref.note},
                    {"metrics", MetricsJson(m, ref.metrics)}};
  j["points"] = nlohmann::json::array();
  for (const ModelWorkPoint& p : r.points) {
    j["points"].push_back({{"solver", p.setup.solver},
                           {"dt", Num(p.setup.dt)},
                           {"rtol", Num(p.setup.rtol)},
                           {"status", std::string(StatusName(p.result.status))},
                           {"message", p.result.message},
                           {"note", p.result.note},
                           {"metrics", MetricsJson(m, p.result.metrics)},
                           {"error", MetricsJson(m, p.error)},
                           {"median_seconds", p.median_seconds},
                           {"timed_runs", p.timed_runs},
                           {"steps", p.result.stats.steps},
                           {"rhs_evals", p.result.stats.rhs_evals},
                           {"rejected_steps", p.result.stats.rejected_steps}});
  }
  return j;
}

std::string Cell(double x, const char* spec) {
  return std::isfinite(x) ? fmt::format(fmt::runtime(spec), x) : std::string("-");
}

void PrintModelWorkPrecision(const ModelWorkPrecisionResult& r) {
  const Model& m = *r.model;
  const ModelRunResult& ref = r.reference_result;
  fmt::print("work-precision, model {}, scheme {}, window [{:g}, {:g}] s\n", m.name,
             r.config->scheme(), r.base.t_from, r.base.T);
  if (!ref.ok()) {
    fmt::print("reference: {}  {}: {}\nfailed: no reference, no errors to measure\n", r.reference,
               StatusName(ref.status), ref.message);
    return;
  }
  std::string values;
  for (std::size_t i = 0; i < m.metrics.size(); ++i)
    values += fmt::format("  {} {}", m.metrics[i].name, Cell(ref.metrics[i], "{:.10g}"));
  fmt::print("reference: {}{}\n", r.reference, values);
  fmt::print("absolute error of each metric against the reference\n");
  std::string head = fmt::format("{:<12} {:>9} {:>9}", "solver", "h", "rtol");
  for (const MetricInfo& mi : m.metrics) head += fmt::format(" {:>10}", mi.name);
  fmt::print("{} {:>10} {:>10} {:>9} {:>9}\n", head, "median s", "rhs", "steps", "status");
  for (const ModelWorkPoint& p : r.points) {
    std::string row = fmt::format("{:<12} {:>9} {:>9}", p.setup.solver, Cell(p.setup.dt, "{:.3g}"),
                                  Cell(p.setup.rtol, "{:.3g}"));
    for (double e : p.error) row += fmt::format(" {:>10}", Cell(e, "{:.3e}"));
    fmt::print("{} {:>10.4g} {:>10} {:>9} {:>9}\n", row, p.median_seconds, p.result.stats.rhs_evals,
               p.result.stats.steps, StatusName(p.result.status));
  }
}

int RunModelWorkPrecisionCommand(const CLI::App& sub, const WorkPrecisionArgs& a, Notes* notes) {
  static constexpr std::string_view kFlags[] = {
      "--solvers",          "--dts", "--rtols", "--repeats", "--repeat-budget",
      "--reference-solver", "--json"};
  const ModelRun run = BuildModelRun(sub, a.model, kFlags, notes, /*require_step=*/false);
  const ModelWorkPrecisionOptions o = BuildModelSweep(a, run, notes);
  static constexpr FieldFlag kSweepFlags[] = {
      {"ModelWorkPrecisionOptions::repeats", "--repeats"},
      {"ModelWorkPrecisionOptions::repeat_budget_seconds", "--repeat-budget"},
      {"ModelWorkPrecisionOptions::reference_solver", "--reference-solver"},
      {"ModelWorkPrecisionOptions::setups.rtol", "--rtols"}};
  std::string error;
  if (!ValidateModelWorkPrecision(*run.config, run.options, o, &error))
    throw UsageError(InFlagWords(InModelFlagWords(run.config->model(), error), kSweepFlags));
  const ModelWorkPrecisionResult r = RunModelWorkPrecision(*run.config, run.options, o);
  if (a.json) {
    PrintJson(ModelWorkPrecisionJson(r));
  } else {
    PrintModelWorkPrecision(r);
  }
  return r.reference_result.ok() ? 0 : kExitFailure;
}

// The pendulum's path takes no flag of another model, nor the other models' reference choice.
void RequirePendulumSweep(const WorkPrecisionArgs& a) {
  for (const auto& [flag, value] : a.model.params.by_flag) {
    if (value.has_value())
      throw UsageError("--" + flag +
                       " is not a parameter of model 'pendulum' (see `obsverify models`)");
  }
  if (a.from || a.max_steps)
    throw UsageError(std::string(a.from ? "--from" : "--max-steps") +
                     " is an option of workprecision --model (not the pendulum)");
  if (a.reference_solver)
    throw UsageError(
        "--reference-solver: the pendulum's reference is cvode-bdf at rtol = 1e-11 (the option "
        "is another model's)");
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
  sub->add_option("--reference-solver", a->reference_solver,
                  "Another model's reference: a solver at rtol 1e-11 (a fixed-step one at a "
                  "quarter of the finest h), or 'none' for the finest setup [cvode-bdf]");
  sub->add_option("--from", a->from, "Another model's metric window start, s [0]");
  sub->add_option("--max-steps", a->max_steps,
                  "Another model's step limit of an adaptive run [5000000]");
  sub->add_flag("--json", a->json, "Print one JSON object instead of a table");
  AddModelOptions(sub, &a->model);
  sub->callback([sub, a, action] {
    *action = WithNotes([sub, a](Notes* notes) {
      if (!IsPendulumRun(a->model)) return RunModelWorkPrecisionCommand(*sub, *a, notes);
      RequirePendulumSweep(*a);
      return RunWorkPrecisionCommand(*a);
    });
  });
}

}  // namespace obsverify::cli
