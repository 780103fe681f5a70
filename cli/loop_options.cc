#include "cli/loop_options.h"

#include <cmath>

#include "cli/cli_util.h"
#include "models/field_message.h"
#include "solvers/simulate.h"
#include "solvers/solver_registry.h"

namespace obsverify::cli {
namespace {

// The fields of LoopConfig and SimulationOptions a loop option sets (models/field_message.h).
constexpr FieldFlag kLoopFlags[] = {
    {"SimulationOptions::solver", "--solver"},
    {"SimulationOptions::dt", "--dt"},
    {"SimulationOptions::T", "--T"},
    {"SimulationOptions::t_from", "--from"},
    {"SimulationOptions::rtol", "--rtol"},
    {"SimulationOptions::atol", "--atol"},
    {"SimulationOptions::plant_solver", "--plant-solver"},
    {"SimulationOptions::max_steps", "--max-steps"},
    {"LoopConfig::gains.kp", "--kp"},
    {"LoopConfig::gains.kv", "--kv"},
    {"LoopConfig::L", "--L"},
    {"LoopConfig::nu", "--nu"},
    {"LoopConfig::layer_h", "--dt"},
    {"LoopConfig::xh2_0", "--xh2-0"},
    {"LoopConfig::eo_0", "--eo-0"},
    {"LoopConfig::prior", "--prior"},
    {"LoopConfig::thh_0", "--thh-0"},
    {"LoopConfig::k1", "--k1"},
    {"LoopConfig::gamma", "--gamma"},
};

// A ladder command (converge) sets the step through --dts.
constexpr FieldFlag kLadderFlags[] = {
    {"SimulationOptions::dt", "--dts step"},
    {"LoopConfig::layer_h", "--dts step"},
    {"ConvergenceOptions::dts", "--dts"},
    {"ConvergenceOptions::reference_solver", "--reference-solver"},
};

LoopConfig ParseLoopConfig(const LoopArgs& a) {
  LoopConfig c;
  const auto scheme = ParseScheme(a.scheme);
  if (!scheme)
    throw UsageError("--scheme: unknown scheme '" + a.scheme +
                     "' (ii, sta-sign, sta-bl, sta-implicit)");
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
      throw UsageError("unknown reference trajectory '" + a.reference + "' (paper, multisine)");
    c.reference = *ref;
  }
  c.gains = {a.kp, a.kv};
  c.xh2_0 = a.xh2_0;
  return c;
}

// Observer options: the scheme's own are applied, the others' noted as ignored. An ignored
// list is parsed all the same: a malformed value is an error whatever the scheme.
void ApplyObserverOptions(const LoopArgs& a, LoopConfig* c, Notes* notes) {
  const auto prior = a.prior ? std::optional(ParseList<2>("--prior", *a.prior)) : std::nullopt;
  const auto thh_0 = a.thh_0 ? std::optional(ParseList<2>("--thh-0", *a.thh_0)) : std::nullopt;
  const auto gamma = a.gamma ? std::optional(ParseList<2>("--gamma", *a.gamma)) : std::nullopt;
  if (IsSta(c->scheme)) {
    if (!a.L) throw UsageError("--L is required for --scheme " + a.scheme);
    c->L = *a.L;
    if (a.nu) {
      if (c->scheme != Scheme::kStaBoundaryLayer)
        notes->push_back("--nu is used by --scheme sta-bl only");
      c->nu = *a.nu;
    }
    if (prior) c->prior = *prior;
    if (a.eo_0) c->eo_0 = *a.eo_0;
    if (a.thh_0) notes->push_back("--thh-0 is used by --scheme ii only");
    if (a.k1) notes->push_back("--k1 is used by --scheme ii only");
    if (a.gamma) notes->push_back("--gamma is used by --scheme ii only");
    return;
  }
  if (a.L) notes->push_back("--L is used by the STA schemes only");
  if (a.nu) notes->push_back("--nu is used by --scheme sta-bl only");
  if (a.prior)
    notes->push_back("--prior is used by the STA schemes only (the I&I start is --thh-0)");
  if (a.eo_0) notes->push_back("--eo-0 is used by the STA schemes only");
  if (thh_0) c->thh_0 = *thh_0;
  if (a.k1) c->k1 = *a.k1;
  if (gamma) c->gamma = *gamma;
}

SimulationOptions ParseSimulationOptions(const LoopArgs& a, Notes* notes) {
  SimulationOptions o;
  o.solver = a.solver;
  if (a.dt) o.dt = *a.dt;
  o.T = a.T;
  o.t_from = a.from;
  if (a.rtol) o.rtol = *a.rtol;
  if (a.atol) o.atol = *a.atol;
  if (a.plant_solver) {
    if (ParseSolver(a.solver) != SolverId::kSampled)
      notes->push_back("--plant-solver is used by --solver sampled only");
    o.plant_solver = *a.plant_solver;
  }
  if (a.max_steps) o.max_steps = *a.max_steps;
  const auto arith = ParseArithmetic(a.arith);
  if (!arith)
    throw UsageError("--arith: unknown arithmetic '" + a.arith + "' (" + ArithmeticNames() + ")");
  o.arithmetic = *arith;
  if (const SolverInfo* info = FindSolver(a.solver); info != nullptr && !info->uses_tolerances) {
    if (a.rtol || a.atol)
      notes->push_back("--rtol/--atol are used by the adaptive solvers and sampled only");
  }
  return o;
}

}  // namespace

std::string InLoopFlagWords(const std::string& message, bool ladder) {
  std::string out = message;
  if (ladder) out = InFlagWords(std::move(out), kLadderFlags);
  return InFlagWords(std::move(out), kLoopFlags);
}

std::pair<LoopConfig, SimulationOptions> BuildLoop(const LoopArgs& a, Notes* notes,
                                                   bool require_step) {
  LoopConfig c = ParseLoopConfig(a);
  ApplyObserverOptions(a, &c, notes);
  const SimulationOptions o = ParseSimulationOptions(a, notes);
  // The vector realisation is the STA lane kernel's (solvers/lane_euler_sta.h).
  if (o.arithmetic == Arithmetic::kVector && !IsSta(c.scheme))
    throw UsageError(
        "--arith vector is defined for the STA schemes (sta-sign, sta-bl, "
        "sta-implicit), not for --scheme " +
        std::string(SchemeName(c.scheme)));
  // Without a step of its own, the command validates the whole configuration once per step
  // it runs (the grid and the boundary-layer width depend on the step).
  if (!require_step && std::isnan(o.dt)) return {c, o};
  std::string error;
  if (!o.IsValid(&error)) throw UsageError(InLoopFlagWords(error));
  const LoopConfig resolved = ResolveConfig(c, o);
  if (!resolved.IsValid(&error)) throw UsageError(InLoopFlagWords(error));
  return {resolved, o};
}

double TrajectoryEvery(const std::optional<double>& every, bool trajectory, Notes* notes) {
  if (!every) return 0.0;
  if (!trajectory) {
    notes->push_back("--every is used with --trajectory only");
    return 0.0;
  }
  // Not finite, the recording would wait for a sample time it never reaches.
  if (!(std::isfinite(*every) && *every > 0))
    throw UsageError("--every must be > 0 (seconds between trajectory rows)");
  return *every;
}

void AddLoopOptions(CLI::App* sub, LoopArgs* args, bool with_dt) {
  // The defaults in the help are the structs' own.
  const LoopConfig c;
  const SimulationOptions o;
  sub->add_option("--scheme", args->scheme, "Observer: ii | sta-sign | sta-bl | sta-implicit")
      ->required();
  sub->add_option("--kp", args->kp, "Proportional gain of the tracking law")->required();
  sub->add_option("--kv", args->kv, "Derivative gain of the tracking law")->required();
  if (with_dt)
    sub->add_option("--dt", args->dt,
                    "Step h in seconds (fixed-step solvers; sets the b.l. width)");
  sub->add_option("--L", args->L, "STA gain bound: kps = 1.5 sqrt(L), kis = 1.1 L");
  sub->add_option("--nu", args->nu,
                  "Boundary-layer factor: sigma = tanh(eo / (nu h))" + HelpDefault(c.nu));
  sub->add_option("--T", args->T, "Horizon in seconds" + HelpDefault(o.T));
  sub->add_option("--from", args->from, "Metric window start in seconds" + HelpDefault(o.t_from));
  sub->add_option("--xh2-0", args->xh2_0,
                  "Initial velocity estimate xh2(0)" + HelpDefault(c.xh2_0));
  sub->add_option("--eo-0", args->eo_0,
                  "STA initial output error xh1(0) - x1(0)" + HelpDefault(c.eo_0));
  sub->add_option("--prior", args->prior, "STA friction prior a,b [th1,th2]");
  sub->add_option("--thh-0", args->thh_0,
                  "I&I initial parameter estimate a,b" + HelpDefault(c.thh_0));
  sub->add_option("--k1", args->k1, "I&I gain k1" + HelpDefault(c.k1));
  sub->add_option("--gamma", args->gamma, "I&I adaptation gains g1,g2" + HelpDefault(c.gamma));
  std::string solver_names;
  for (const SolverInfo& info : Solvers()) {
    if (!solver_names.empty()) solver_names += " | ";
    solver_names += info.name;
  }
  sub->add_option("--solver", args->solver, "Integrator: " + solver_names + " [" + o.solver + "]");
  sub->add_option("--plant-solver", args->plant_solver,
                  "Plant integrator of --solver sampled: cvode-bdf | cvode-adams | dopri5 | "
                  "cash-karp54 [" +
                      o.plant_solver + "]");
  sub->add_option("--rtol", args->rtol,
                  "Relative tolerance (adaptive solvers, sampled plant)" + HelpDefault(o.rtol));
  sub->add_option("--atol", args->atol,
                  "Absolute tolerance (adaptive solvers, sampled plant)" + HelpDefault(o.atol));
  sub->add_option("--max-steps", args->max_steps,
                  "Step limit of the adaptive solvers: status failed when reached" +
                      HelpDefault(static_cast<double>(o.max_steps)));
  sub->add_option("--plant", args->plant, "pendulum (paper) | rig (hardware model) [pendulum]");
  sub->add_option("--reference", args->reference,
                  "Reference trajectory: paper | multisine [plant's]");
  sub->add_option("--arith", args->arith,
                  "Arithmetic realisation (docs/model.md §4): plain | fused | order-b | order-c; "
                  "other than plain with --solver euler only [plain]");
}

}  // namespace obsverify::cli
