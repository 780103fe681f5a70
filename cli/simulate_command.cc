// obsverify simulate: one closed loop, one solver, its metrics (docs/cli.md).
#include <fmt/format.h>

#include <cmath>
#include <iostream>
#include <memory>
#include <optional>
#include <string>

#include "cli/cli_util.h"
#include "cli/commands.h"
#include "cli/loop_options.h"
#include "cli/model_options.h"
#include "cli/trajectory_file.h"
#include "reports/model_run_json.h"
#include "reports/parameter_json.h"
#include "reports/result_json.h"
#include "solvers/loop/simulate.h"
#include "solvers/solver_registry.h"

namespace obsverify::cli {

using reports::SimulationJson;

namespace {

struct SimulateArgs : LoopArgs {
  ModelArgs model;
  bool json = false;
  std::optional<std::string> trajectory;
  std::optional<double> every;
  std::optional<double> max_trajectory_bytes;
};

// The run's status (with where and why it ended early) and its solver statistics: the same lines
// for a pendulum run (SimulationResult) and a run of any model (ModelRunResult).
template <class Result>
void PrintStatusLines(const Result& r) {
  fmt::print("  status {}", StatusName(r.status));
  if (r.status == SimulationStatus::kDiverged)
    fmt::print(" at t = {:g} s ({})", r.diverged_at, r.message);
  if (r.status == SimulationStatus::kFailed) fmt::print(" at t = {:g} s ({})", r.t_end, r.message);
  fmt::print("  steps {}  rhs evaluations {}\n", r.stats.steps, r.stats.rhs_evals);
  const SolverStatistics& st = r.stats;
  if (st.rejected_steps > 0 || st.jac_evals > 0 || st.roots > 0 || st.sliding_intervals > 0) {
    fmt::print("  rejected steps {}  jacobians {}  roots {}  sliding intervals {}\n",
               st.rejected_steps, st.jac_evals, st.roots, st.sliding_intervals);
  }
}

void PrintTable(const LoopConfig& c, const SimulationOptions& o, const SimulationResult& r) {
  fmt::print("scheme {}  solver {}  kp {:g}  kv {:g}", SchemeName(c.scheme), o.solver, c.gains.kp,
             c.gains.kv);
  if (IsSta(c.scheme)) fmt::print("  L {:g}", c.L);
  if (!std::isnan(o.dt)) fmt::print("  h {:g} s", o.dt);
  if (o.arithmetic != Arithmetic::kPlain) fmt::print("  arith {}", ArithmeticName(o.arithmetic));
  fmt::print("  window [{:g}, {:g}] s\n", o.t_from, o.T);
  fmt::print("  {:<8}{:>14}\n", "metric", "value");
  fmt::print("  {:<8}{:>14.7g}\n", "ISE", r.metrics.ise);
  fmt::print("  {:<8}{:>14.7g}\n", "ITAE", r.metrics.itae);
  fmt::print("  {:<8}{:>14.7g}\n", "ISC", r.metrics.isc);
  PrintStatusLines(r);
}

// Where an STA run left the exact invariant (docs/model.md §4), one line; empty for the I&I
// and for a run that did not finish.
std::string DepartureLine(const LoopConfig& c, const SimulationResult& r) {
  if (!IsSta(c.scheme) || !r.ok()) return "";
  const PathMetrics& p = r.path;
  if (p.on_invariant)
    return "  the run stayed on the exact invariant eo = 0: the observer reproduced the plant bit "
           "for bit (see `obsverify roundoff`)\n";
  const std::string eo =
      std::isnan(p.eo_departed_at)
          ? std::string("eo stayed 0")
          : fmt::format("eo at {:.7g} s; {:.7g} s off it", p.eo_departed_at, p.time_off_invariant);
  if (p.started_on_invariant)
    return fmt::format("  departed the invariant at t = {:.7g} s ({})\n", p.departed_at, eo);
  if (!std::isnan(p.eo_departed_at))
    return fmt::format("  started off the invariant (xh2(0) != x2(0)); {}\n", eo);
  return "  started off the invariant (eo(0) != 0)\n";
}

void PrintModelTable(const ModelConfig& c, const SimulationOptions& o, const ModelRunResult& r) {
  const Model& m = c.model();
  fmt::print("model {}  scheme {}  solver {}", m.name, c.scheme(), o.solver);
  if (!std::isnan(o.dt)) fmt::print("  h {:g} s", o.dt);
  fmt::print("  window [{:g}, {:g}] s\n", o.t_from, o.T);
  std::string params;
  const nlohmann::json parameters = reports::ParametersJson(c);
  for (auto it = parameters.begin(); it != parameters.end(); ++it)
    if (it.key() != "scheme")
      params += fmt::format(
          "  {} {}", it.key(),
          it.value().is_number() ? fmt::format("{}", it.value().get<double>()) : it.value().dump());
  if (!params.empty()) fmt::print("{}\n", params);
  fmt::print("  {:<10}{:>22}\n", "metric", "value");
  for (std::size_t i = 0; i < m.metrics.size(); ++i)
    fmt::print("  {:<10}{:>22.15g}\n", m.metrics[i].name,
               i < r.metrics.size() ? r.metrics[i] : std::nan(""));
  PrintStatusLines(r);
  if (m.invariant && r.ok()) {
    if (r.on_invariant)
      fmt::print("  reached the invariant {} and stayed on it to T\n", m.invariant->text);
    else if (!std::isnan(r.departed_at))
      fmt::print("  left the invariant {} at t = {:.7g} s\n", m.invariant->text, r.departed_at);
  }
}

// simulate --model NAME for a model other than the pendulum.
int SimulateModel(const CLI::App& sub, const SimulateArgs& a, Notes* notes) {
  static constexpr std::string_view kCommandFlags[] = {"--json", "--trajectory", "--every",
                                                       "--max-trajectory-bytes"};
  const ModelRun run = BuildModelRun(sub, a.model, kCommandFlags, notes);
  if (a.trajectory) TrajectoryFile::CheckPath(*a.trajectory);
  const double every = TrajectoryEvery(a.every, a.trajectory.has_value(), notes);
  if (a.max_trajectory_bytes && !a.trajectory)
    notes->push_back("--max-trajectory-bytes is used with --trajectory only");
  const double max_bytes = a.max_trajectory_bytes.value_or(kDefaultTrajectoryBytes);
  const Model& m = run.config->model();
  if (a.trajectory) {
    if (!(max_bytes > 0))
      throw UsageError(fmt::format("--max-trajectory-bytes = {:g}: must be > 0", max_bytes));
    const double columns = 1.0 + static_cast<double>(m.states.size() + m.outputs.size());
    const TrajectoryLimit limit{max_bytes, kCsvBytesPerColumn * columns, "--trajectory",
                                CsvTrajectoryLimit(max_bytes).raise};
    CheckTrajectorySize(run.options, every, limit);
  }
  ModelRunResult r;
  try {
    if (a.trajectory) {
      TrajectoryFile file(*a.trajectory, m, max_bytes);
      ModelRecording rec;
      rec.every = every;
      rec.sink = [&file](const ModelSample& s) { file.Write(s); };
      r = run.config->Simulate(run.options, &rec);
      file.Commit();
    } else {
      r = run.config->Simulate(run.options);
    }
  } catch (const TrajectoryIoError& e) {
    notes->clear();
    fmt::print(stderr, "obsverify: I/O error: --trajectory: {}\n", e.what());
    return 1;
  }
  if (!r.note.empty()) notes->push_back(r.note);
  if (a.json) {
    PrintJson(reports::ModelRunJson(*run.config, run.options, r));
  } else {
    PrintModelTable(*run.config, run.options, r);
  }
  return r.status == SimulationStatus::kFailed ? 1 : 0;
}

}  // namespace

void RegisterSimulate(CLI::App& app, Action* action) {
  auto args = std::make_shared<SimulateArgs>();
  CLI::App* sub = app.add_subcommand("simulate", "Simulate one closed loop and print its metrics");
  AddLoopOptions(sub, args.get());
  AddModelOptions(sub, &args->model);
  sub->add_flag("--json", args->json, "Print one JSON object instead of a table");
  sub->add_option("--trajectory", args->trajectory,
                  "Write the run's samples to this CSV file (t, states, u, u_raw, e1, eo, v; "
                  "another model: t, its states, its outputs)");
  sub->add_option("--every", args->every,
                  "With --trajectory: seconds between rows (first sample at or after each "
                  "multiple) [every sample]");
  sub->add_option("--max-trajectory-bytes", args->max_trajectory_bytes,
                  "With --trajectory: the largest file accepted, in bytes [2147483648 = 2 GiB]");
  sub->callback([sub, args, action] {
    *action = WithNotes([sub, args](Notes* notes) {
      if (!IsPendulumRun(args->model)) return SimulateModel(*sub, *args, notes);
      RequirePendulumOptions(*sub, args->model);
      const auto [config, options] = BuildLoop(*args, notes);
      if (args->trajectory) TrajectoryFile::CheckPath(*args->trajectory);
      const double every = TrajectoryEvery(args->every, args->trajectory.has_value(), notes);
      if (args->max_trajectory_bytes && !args->trajectory)
        notes->push_back("--max-trajectory-bytes is used with --trajectory only");
      const double max_bytes = args->max_trajectory_bytes.value_or(kDefaultTrajectoryBytes);
      if (args->trajectory) {
        if (!(max_bytes > 0))
          throw UsageError(fmt::format("--max-trajectory-bytes = {:g}: must be > 0", max_bytes));
        CheckTrajectorySize(options, every, CsvTrajectoryLimit(max_bytes));
      }
      std::optional<TrajectoryFile> file;
      SimulationResult r;
      try {
        if (args->trajectory) {
          file.emplace(*args->trajectory, config.scheme, max_bytes);
          Recording rec;
          rec.every = every;
          rec.sink = [&file](const TrajectorySample& s) { file->Write(s); };
          r = Simulate(config, options, &rec);
          file->Commit();
        } else {
          r = Simulate(config, options);
        }
      } catch (const TrajectoryIoError& e) {
        // An I/O failure, not bad input: its own message, exit 1 (docs/cli.md §2). The first
        // failed write ends the run.
        notes->clear();
        fmt::print(stderr, "obsverify: I/O error: --trajectory: {}\n", e.what());
        return 1;
      }
      // How the scheme was realised (sta-implicit under a continuous-time solver), on stderr
      // like every note; the JSON carries it too.
      if (!r.note.empty()) notes->push_back(r.note);
      // The input was validated in BuildLoop(); a failure here is the solver's (step limit,
      // unresolved chattering, a CVODE error): a result with its time and reason, exit 1.
      if (args->json) {
        PrintJson(SimulationJson(config, options, r));
      } else {
        PrintTable(config, options, r);
        fmt::print("{}", DepartureLine(config, r));
      }
      return r.status == SimulationStatus::kFailed ? 1 : 0;
    });
  });
}

}  // namespace obsverify::cli
