#include "reports/result_json.h"

#include <cmath>
#include <memory>
#include <string>

#include "reports/parameter_json.h"
#include "solvers/option_parameters.h"
#include "solvers/solver_registry.h"
#include "solvers/systems/pendulum_model.h"

namespace obsverify::reports {
namespace {

nlohmann::json Number(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(); }

}  // namespace

nlohmann::json ConfigJson(const LoopConfig& c, const SimulationOptions& o) {
  // The rows of the scheme (reports/parameter_json.h), of the loop and of the options.
  const std::unique_ptr<ModelConfig> loop = PendulumModel().make();
  LoopOf(*loop) = c;
  const std::unique_ptr<ModelConfig> options = OptionsTable().make();
  OptionsOf(*options) = o;
  nlohmann::json j = reports::ParametersJson(*loop);
  j.update(reports::ParametersJson(*options));
  // The result JSON has never carried the plant or the step limit (the studies compare its
  // bytes).
  j.erase("plant");
  j.erase("max_steps");
  // The window start keeps the study files' word.
  j["from"] = j["t_from"];
  j.erase("t_from");
  const SolverInfo* info = FindSolver(o.solver);
  if (info == nullptr || info->kind != SolverKind::kSampled) j.erase("plant_solver");
  if (info == nullptr || !info->uses_tolerances) {
    j.erase("rtol");
    j.erase("atol");
  }
  if (std::isnan(o.sup_from)) j.erase("sup_from");
  // Derived figures: the STA gains and the boundary layer's width.
  if (IsSta(c.scheme)) {
    const StaObserver obs = MakeStaObserver(c);
    j["kps"] = obs.kps();
    j["kis"] = obs.kis();
    if (c.scheme == Scheme::kStaBoundaryLayer) j["layer_width"] = c.nu * c.layer_h;
  }
  return j;
}

void AddStatisticsJson(const SolverStatistics& st, nlohmann::json* j) {
  (*j)["steps"] = st.steps;
  (*j)["rhs_evals"] = st.rhs_evals;
  (*j)["rejected_steps"] = st.rejected_steps;
  (*j)["roots"] = st.roots;
  (*j)["sliding_intervals"] = st.sliding_intervals;
  (*j)["jac_evals"] = st.jac_evals;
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
  AddStatisticsJson(r.stats, &j);
  return j;
}

}  // namespace obsverify::reports
