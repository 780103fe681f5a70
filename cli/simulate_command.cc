// obsverify simulate: one closed loop, one solver, its metrics (DESIGN §6).
#include <fmt/format.h>

#include <cmath>
#include <iostream>
#include <memory>
#include <optional>
#include <string>

#include "cli/cli_util.h"
#include "cli/commands.h"
#include "cli/result_json.h"
#include "solvers/simulate.h"
#include "solvers/solver_registry.h"

namespace obsverify::cli {
namespace {

struct SimulateArgs {
  std::string scheme;
  double kp = std::nan(""), kv = std::nan("");
  std::optional<double> dt, L, nu, k1;
  double T = 60, from = 0, xh2_0 = 0;
  std::optional<double> eo_0;
  std::optional<std::string> prior, thh_0, gamma;
  std::string solver = "euler";
  std::optional<std::string> plant_solver;
  std::optional<double> rtol, atol;
  std::optional<long> max_steps;
  std::string plant = "pendulum", reference;
  bool json = false;
};

void Note(const std::string& what) { std::cerr << "obsverify: note: " << what << '\n'; }

// Turns the parsed arguments into the two plain configuration structs, or throws UsageError.
std::pair<LoopConfig, SimulationOptions> Build(const SimulateArgs& a) {
  LoopConfig c;
  const auto scheme = ParseScheme(a.scheme);
  if (!scheme)
    throw UsageError("--scheme: unknown scheme '" + a.scheme + "' (ii, sta-sign, sta-bl)");
  c.scheme = *scheme;
  if (a.plant == "rig") {
    c.plant = PlantParams::Rig();
    c.reference = ReferenceKind::kMultisine;
  } else if (a.plant != "pendulum") {
    throw UsageError("--plant: unknown plant '" + a.plant + "' (pendulum, rig)");
  }
  if (!a.reference.empty()) {
    const auto ref = ParseReferenceKind(a.reference);
    if (!ref)
      throw UsageError("--reference: unknown reference '" + a.reference + "' (paper, multisine)");
    c.reference = *ref;
  }
  c.gains = {a.kp, a.kv};
  c.xh2_0 = a.xh2_0;
  if (IsSta(c.scheme)) {
    if (!a.L) throw UsageError("--L is required for --scheme " + a.scheme);
    c.L = *a.L;
    if (a.nu) {
      if (c.scheme != Scheme::kStaBoundaryLayer) Note("--nu is used by --scheme sta-bl only");
      c.nu = *a.nu;
    }
    if (a.prior) c.prior = ParseList<2>("--prior", *a.prior);
    if (a.eo_0) c.eo_0 = *a.eo_0;
    if (a.thh_0) Note("--thh-0 is used by --scheme ii only");
    if (a.k1) Note("--k1 is used by --scheme ii only");
    if (a.gamma) Note("--gamma is used by --scheme ii only");
  } else {
    if (a.L) Note("--L is used by the STA schemes only");
    if (a.nu) Note("--nu is used by --scheme sta-bl only");
    if (a.prior) Note("--prior is used by the STA schemes only (the I&I start is --thh-0)");
    if (a.eo_0) Note("--eo-0 is used by the STA schemes only");
    if (a.thh_0) c.thh_0 = ParseList<2>("--thh-0", *a.thh_0);
    if (a.k1) c.k1 = *a.k1;
    if (a.gamma) c.gamma = ParseList<2>("--gamma", *a.gamma);
  }

  SimulationOptions o;
  o.solver = a.solver;
  if (a.dt) o.dt = *a.dt;
  o.T = a.T;
  o.t_from = a.from;
  if (a.rtol) o.rtol = *a.rtol;
  if (a.atol) o.atol = *a.atol;
  if (a.plant_solver) {
    if (a.solver != "sampled") Note("--plant-solver is used by --solver sampled only");
    o.plant_solver = *a.plant_solver;
  }
  if (a.max_steps) o.max_steps = *a.max_steps;
  if (const SolverInfo* info = FindSolver(a.solver); info != nullptr && !info->uses_tolerances) {
    if (a.rtol || a.atol) Note("--rtol/--atol are used by the adaptive solvers and sampled only");
  }
  std::string error;
  if (!o.IsValid(&error)) throw UsageError(error);
  const LoopConfig resolved = ResolveConfig(c, o);
  if (!resolved.IsValid(&error)) throw UsageError(error);
  return {resolved, o};
}

void PrintTable(const LoopConfig& c, const SimulationOptions& o, const SimulationResult& r) {
  fmt::print("scheme {}  solver {}  kp {:g}  kv {:g}", SchemeName(c.scheme), o.solver, c.gains.kp,
             c.gains.kv);
  if (IsSta(c.scheme)) fmt::print("  L {:g}", c.L);
  if (!std::isnan(o.dt)) fmt::print("  h {:g} s", o.dt);
  fmt::print("  window [{:g}, {:g}] s\n", o.t_from, o.T);
  fmt::print("  {:<8}{:>14}\n", "metric", "value");
  fmt::print("  {:<8}{:>14.7g}\n", "ISE", r.metrics.ise);
  fmt::print("  {:<8}{:>14.7g}\n", "ITAE", r.metrics.itae);
  fmt::print("  {:<8}{:>14.7g}\n", "ISC", r.metrics.isc);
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

}  // namespace

void RegisterSimulate(CLI::App& app, Action* action) {
  auto args = std::make_shared<SimulateArgs>();
  CLI::App* sub = app.add_subcommand("simulate", "Simulate one closed loop and print its metrics");
  sub->add_option("--scheme", args->scheme, "Observer: ii | sta-sign | sta-bl")->required();
  sub->add_option("--kp", args->kp, "Proportional gain of the tracking law")->required();
  sub->add_option("--kv", args->kv, "Derivative gain of the tracking law")->required();
  sub->add_option("--dt", args->dt, "Step h in seconds (fixed-step solvers; sets the b.l. width)");
  sub->add_option("--L", args->L, "STA gain bound: kps = 1.5 sqrt(L), kis = 1.1 L");
  sub->add_option("--nu", args->nu, "Boundary-layer factor: sigma = tanh(eo / (nu h)) [5]");
  sub->add_option("--T", args->T, "Horizon in seconds [60]");
  sub->add_option("--from", args->from, "Metric window start in seconds [0]");
  sub->add_option("--xh2-0", args->xh2_0, "Initial velocity estimate xh2(0) [0]");
  sub->add_option("--eo-0", args->eo_0, "STA initial output error xh1(0) - x1(0) [0]");
  sub->add_option("--prior", args->prior, "STA friction prior a,b [th1,th2]");
  sub->add_option("--thh-0", args->thh_0, "I&I initial parameter estimate a,b [0,0]");
  sub->add_option("--k1", args->k1, "I&I gain k1 [1]");
  sub->add_option("--gamma", args->gamma, "I&I adaptation gains g1,g2 [0.03,1]");
  std::string solver_names;
  for (const SolverInfo& info : Solvers()) {
    solver_names += (solver_names.empty() ? "" : " | ") + std::string(info.name);
  }
  sub->add_option("--solver", args->solver, "Integrator: " + solver_names + " [euler]");
  sub->add_option("--plant-solver", args->plant_solver,
                  "Plant integrator of --solver sampled: cvode-bdf | cvode-adams | dopri5 | "
                  "cash-karp54 [cvode-bdf]");
  sub->add_option("--rtol", args->rtol, "Relative tolerance (adaptive solvers, sampled plant)");
  sub->add_option("--atol", args->atol, "Absolute tolerance (adaptive solvers, sampled plant)");
  sub->add_option("--max-steps", args->max_steps,
                  "Step limit of the adaptive solvers: status failed when reached [5000000]");
  sub->add_option("--plant", args->plant, "pendulum (paper) | rig (hardware model) [pendulum]");
  sub->add_option("--reference", args->reference, "paper | multisine [plant's]");
  sub->add_flag("--json", args->json, "Print one JSON object instead of a table");
  sub->callback([args, action] {
    *action = [args]() {
      const auto [config, options] = Build(*args);
      const SimulationResult r = Simulate(config, options);
      // The input was validated in Build(); a failure here is the solver's (step limit,
      // unresolved chattering, a CVODE error): a result with its time and reason, exit 1.
      if (args->json) {
        PrintJson(SimulationJson(config, options, r));
      } else {
        PrintTable(config, options, r);
      }
      return r.status == SimulationStatus::kFailed ? 1 : 0;
    };
  });
}

}  // namespace obsverify::cli
