// obsverify converge: one configuration over a ladder of steps (studies/convergence.h).
#include <fmt/format.h>

#include <cmath>
#include <memory>
#include <optional>
#include <string>

#include "cli/cli_util.h"
#include "cli/commands.h"
#include "cli/loop_options.h"
#include "cli/model_options.h"
#include "reports/convergence_json.h"
#include "reports/parameter_json.h"
#include "solvers/solver_registry.h"
#include "studies/model_convergence.h"

namespace obsverify::cli {
namespace {

nlohmann::json Opt(const std::optional<double>& x) {
  return x && std::isfinite(*x) ? nlohmann::json(*x) : nlohmann::json();
}
nlohmann::json Num(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(); }

nlohmann::json ModelConvergenceJson(const ModelConvergenceReport& r) {
  const Model& m = *r.model;
  nlohmann::json j;
  j["model"] = m.name;
  j["parameters"] = reports::ParametersJson(*r.config);
  j["solver"] = r.options.solver;
  j["T"] = r.options.T;
  j["from"] = r.options.t_from;
  j["rows"] = nlohmann::json::array();
  for (const ModelConvergenceRow& row : r.rows) {
    nlohmann::json jr;
    jr["h"] = row.h;
    jr["status"] = std::string(StatusName(row.result.status));
    jr["steps"] = row.result.stats.steps;
    for (std::size_t i = 0; i < m.metrics.size(); ++i) {
      const std::string name(m.metrics[i].name);
      jr["metrics"][name] = Num(row.result.ok() ? row.result.metrics[i] : NAN);
      jr["change"][name] = Opt(row.change[i]);
      jr["order"][name] = Opt(row.order[i]);
      jr["reference_difference"][name] = Opt(row.reference_difference[i]);
    }
    j["rows"].push_back(jr);
  }
  nlohmann::json metrics = nlohmann::json::object();
  for (std::size_t i = 0; i < m.metrics.size(); ++i) {
    const MetricConvergence& c = r.metrics[i];
    metrics[std::string(m.metrics[i].name)] = {{"order", Opt(c.order.p)},
                                               {"oscillatory", c.order.oscillatory},
                                               {"note", c.order.note},
                                               {"richardson", Opt(c.richardson)},
                                               {"gci", Opt(c.gci)}};
  }
  j["metrics"] = metrics;
  nlohmann::json ref = {{"solver", r.reference_solver},
                        {"available", r.reference_available},
                        {"note", r.reference_note}};
  for (std::size_t i = 0; i < m.metrics.size(); ++i)
    ref["metrics"][std::string(m.metrics[i].name)] =
        Num(r.reference_available ? r.reference.metrics[i] : NAN);
  j["reference"] = ref;
  return j;
}

std::string ModelConvergenceText(const ModelConvergenceReport& r) {
  const Model& m = *r.model;
  std::string out =
      fmt::format("model {}  scheme {}  solver {}  window [{:g}, {:g}] s\n", m.name,
                  r.config->scheme(), r.options.solver, r.options.t_from, r.options.T);
  for (std::size_t i = 0; i < m.metrics.size(); ++i) {
    out += fmt::format("  {}\n  {:>10} {:>22} {:>12} {:>8} {:>12}\n", m.metrics[i].name, "h",
                       "value", "change", "order", "vs ref");
    for (const ModelConvergenceRow& row : r.rows) {
      auto cell = [](const std::optional<double>& x, const char* spec) {
        return x ? fmt::format(fmt::runtime(spec), *x) : std::string("-");
      };
      out +=
          fmt::format("  {:>10g} {:>22.15g} {:>12} {:>8} {:>12}\n", row.h,
                      row.result.ok() ? row.result.metrics[i] : NAN, cell(row.change[i], "{:.3e}"),
                      cell(row.order[i], "{:.3f}"), cell(row.reference_difference[i], "{:.3e}"));
    }
    const MetricConvergence& c = r.metrics[i];
    out += fmt::format("  order {}  Richardson {}  GCI {}{}\n",
                       c.order.p ? fmt::format("{:.3f}", *c.order.p) : "-",
                       c.richardson ? fmt::format("{:.15g}", *c.richardson) : "-",
                       c.gci ? fmt::format("{:.3e}", *c.gci) : "-",
                       c.order.note.empty() ? "" : "  (" + c.order.note + ")");
  }
  if (!r.reference_solver.empty()) {
    out += fmt::format("reference {}: {}\n", r.reference_solver,
                       r.reference_available ? "ok" : "not available");
    if (!r.reference_note.empty() && r.reference_note != "ok")
      out += "  " + r.reference_note + "\n";
  }
  return out;
}

}  // namespace

using reports::ConvergenceJson;
using reports::ConvergenceText;

namespace {

// --reference is the reference trajectory here as in every loop command; a solver name (or
// none) there means the reference solver, whose option is --reference-solver.
void RefuseSolverAsReference(const std::string& reference) {
  if (reference == "none" || FindSolver(reference) != nullptr)
    throw UsageError(
        "converge: --reference is the reference trajectory (paper, multisine); the reference "
        "solver is --reference-solver");
}

struct ConvergeArgs : LoopArgs {
  std::string dts = "1e-3,5e-4,2.5e-4,1.25e-4";
  std::string reference_solver = "cvode-bdf";
  ModelArgs model;
  int threads = 0;
  bool json = false;
};

// The ladder of either kind (ConvergenceOptions, ModelConvergenceOptions) from the flags.
template <typename LadderOptions>
LadderOptions LadderFromArgs(const ConvergeArgs& a) {
  LadderOptions o;
  o.dts = ParseNumbers("--dts", a.dts);
  o.reference_solver = a.reference_solver == "none" ? "" : a.reference_solver;
  o.threads = a.threads;
  return o;
}

int RunModelConverge(const CLI::App& sub, const ConvergeArgs& a, Notes* notes) {
  static constexpr std::string_view kFlags[] = {"--dts", "--reference", "--reference-solver",
                                                "--threads", "--json"};
  const ModelRun run = BuildModelRun(sub, a.model, kFlags, notes, false);
  const auto mo = LadderFromArgs<ModelConvergenceOptions>(a);
  std::string error;
  if (!ValidateModelConvergence(*run.config, run.options, mo, &error))
    throw UsageError(InLoopFlagWords(InModelFlagWords(run.config->model(), error), true));
  const ModelConvergenceReport r = RunModelConvergence(*run.config, run.options, mo);
  if (a.json) {
    PrintJson(ModelConvergenceJson(r));
  } else {
    fmt::print("{}", ModelConvergenceText(r));
  }
  return 0;
}

int RunPendulumConverge(const CLI::App& sub, const ConvergeArgs& a, Notes* notes) {
  RequirePendulumOptions(sub, a.model);
  LoopArgs loop = a;
  auto [config, options] = BuildLoop(loop, notes, /*require_step=*/false);
  const auto co = LadderFromArgs<ConvergenceOptions>(a);
  std::string error;
  if (!ValidateConvergence(config, options, co, &error))
    throw UsageError(InLoopFlagWords(error, /*ladder=*/true));
  const ConvergenceReport r = RunConvergence(config, options, co);
  if (a.json) {
    PrintJson(ConvergenceJson(r));
  } else {
    fmt::print("{}", ConvergenceText(r));
  }
  return 0;
}

}  // namespace

void RegisterConverge(CLI::App& app, Action* action) {
  auto args = std::make_shared<ConvergeArgs>();
  CLI::App* sub = app.add_subcommand(
      "converge", "Step convergence of one configuration: order, Richardson, GCI, reference");
  AddLoopOptions(sub, args.get(), /*with_dt=*/false);
  sub->add_option("--dts", args->dts, "Ladder of steps h, comma-separated [1e-3,...,1.25e-4]");
  sub->add_option("--reference-solver", args->reference_solver,
                  "Continuous-time reference solver, or 'none' [cvode-bdf]");
  sub->add_option("--threads", args->threads, "Worker threads [hardware concurrency]");
  sub->add_flag("--json", args->json, "Print one JSON object instead of a table");
  AddModelOptions(sub, &args->model);
  sub->callback([sub, args, action] {
    *action = WithNotes([sub, args](Notes* notes) {
      if (const auto it = args->parameters.by_flag.find("reference");
          it != args->parameters.by_flag.end() && it->second)
        RefuseSolverAsReference(*it->second);
      if (args->threads < 0) throw UsageError("--threads must be >= 0");
      if (!IsPendulumRun(args->model)) return RunModelConverge(*sub, *args, notes);
      return RunPendulumConverge(*sub, *args, notes);
    });
  });
}

}  // namespace obsverify::cli
