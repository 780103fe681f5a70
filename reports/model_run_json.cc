#include "reports/model_run_json.h"

#include <cmath>
#include <string>

#include "reports/parameter_json.h"
#include "reports/result_json.h"
#include "solvers/solver_registry.h"

namespace obsverify::reports {
namespace {

nlohmann::json Number(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(); }

}  // namespace

nlohmann::json ModelRunJson(const ModelConfig& c, const SimulationOptions& o,
                            const ModelRunResult& r) {
  const Model& m = c.model();
  nlohmann::json j;
  j["model"] = m.name;
  j["parameters"] = ParametersJson(c);
  j["solver"] = o.solver;
  const SolverInfo* info = FindSolver(o.solver);
  if (info != nullptr && info->uses_tolerances) {
    j["rtol"] = o.rtol;
    j["atol"] = o.atol;
  }
  j["dt"] = Number(o.dt);
  j["T"] = o.T;
  j["from"] = o.t_from;
  j["status"] = std::string(StatusName(r.status));
  j["message"] = r.message;
  if (!r.note.empty()) j["note"] = r.note;
  nlohmann::json metrics = nlohmann::json::object();
  for (std::size_t i = 0; i < m.metrics.size(); ++i)
    metrics[std::string(m.metrics[i].name)] = Number(i < r.metrics.size() ? r.metrics[i] : NAN);
  j["metrics"] = metrics;
  if (m.invariant) {
    j["invariant"] = m.invariant->text;
    j["on_invariant"] = r.ok() && r.on_invariant;
    j["departed_at"] = Number(r.departed_at);
  }
  j["t_end"] = r.t_end;
  j["diverged_at"] = Number(r.diverged_at);
  AddStatisticsJson(r.stats, &j);
  return j;
}

}  // namespace obsverify::reports
