#include "reports/result_json.h"

#include <cmath>
#include <string>

#include "solvers/solver_registry.h"

namespace obsverify::reports {
namespace {

nlohmann::json Number(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(); }

}  // namespace

nlohmann::json ConfigJson(const LoopConfig& c, const SimulationOptions& o) {
  nlohmann::json j;
  j["scheme"] = std::string(SchemeName(c.scheme));
  j["kp"] = c.gains.kp;
  j["kv"] = c.gains.kv;
  j["solver"] = o.solver;
  const SolverInfo* info = FindSolver(o.solver);
  if (info != nullptr && info->kind == SolverKind::kSampled) j["plant_solver"] = o.plant_solver;
  if (info != nullptr && info->uses_tolerances) {
    j["rtol"] = o.rtol;
    j["atol"] = o.atol;
  }
  j["arithmetic"] = std::string(ArithmeticName(o.arithmetic));
  j["dt"] = Number(o.dt);
  j["T"] = o.T;
  j["from"] = o.t_from;
  if (!std::isnan(o.sup_from)) j["sup_from"] = o.sup_from;
  j["xh2_0"] = c.xh2_0;
  j["reference"] = std::string(ReferenceKindName(c.reference));
  if (IsSta(c.scheme)) {
    j["L"] = c.L;
    j["eo_0"] = c.eo_0;
    const StaObserver obs = MakeStaObserver(c);
    j["kps"] = obs.kps();
    j["kis"] = obs.kis();
    const auto prior = c.EffectivePrior();
    j["prior"] = {prior[0], prior[1]};
    if (c.scheme == Scheme::kStaBoundaryLayer) {
      j["nu"] = c.nu;
      j["layer_width"] = c.nu * c.layer_h;
    }
  } else {
    j["k1"] = c.k1;
    j["gamma"] = {c.gamma[0], c.gamma[1]};
    j["thh_0"] = {c.thh_0[0], c.thh_0[1]};
  }
  return j;
}

nlohmann::json SimulationJson(const LoopConfig& c, const SimulationOptions& o,
                              const SimulationResult& r) {
  nlohmann::json j = ConfigJson(c, o);
  j["status"] = std::string(StatusName(r.status));
  j["message"] = r.message;
  j["ise"] = Number(r.metrics.ise);
  j["itae"] = Number(r.metrics.itae);
  j["isc"] = Number(r.metrics.isc);
  j["eo_sup"] = Number(r.path.eo_sup);
  j["e2_sup"] = Number(r.path.e2_sup);
  j["u_tv"] = Number(r.path.u_tv);
  if (IsSta(c.scheme)) {
    j["invariant"] =
        r.ok() && r.path.on_invariant ? nlohmann::json("eo = 0 throughout") : nlohmann::json();
    j["started_on_invariant"] = r.path.started_on_invariant;
    j["departed_at"] = Number(r.path.departed_at);
    j["eo_departed_at"] = Number(r.path.eo_departed_at);
    j["time_off_invariant"] = Number(r.path.time_off_invariant);
  }
  if (!r.note.empty()) j["note"] = r.note;
  j["t_end"] = r.t_end;
  j["diverged_at"] = Number(r.diverged_at);
  j["steps"] = r.stats.steps;
  j["rhs_evals"] = r.stats.rhs_evals;
  j["rejected_steps"] = r.stats.rejected_steps;
  j["roots"] = r.stats.roots;
  j["sliding_intervals"] = r.stats.sliding_intervals;
  j["jac_evals"] = r.stats.jac_evals;
  return j;
}

}  // namespace obsverify::reports
