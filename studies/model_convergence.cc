#include "studies/model_convergence.h"

#include <cmath>
#include <limits>

#include "models/field_message.h"
#include "solvers/solver_registry.h"
#include "studies/parallel_for.h"

namespace obsverify {
namespace {

double At(const ModelRunResult& r, std::size_t m) {
  return r.ok() && m < r.metrics.size() ? r.metrics[m] : std::numeric_limits<double>::quiet_NaN();
}

std::optional<double> Finite(double x) {
  return std::isfinite(x) ? std::optional<double>(x) : std::nullopt;
}

void FillRows(ModelConvergenceReport* rep) {
  const std::size_t nm = rep->model->metrics.size();
  for (std::size_t i = 0; i < rep->rows.size(); ++i) {
    ModelConvergenceRow& row = rep->rows[i];
    row.change.assign(nm, std::nullopt);
    row.order.assign(nm, std::nullopt);
    row.reference_difference.assign(nm, std::nullopt);
    for (std::size_t m = 0; m < nm; ++m) {
      const double f = At(row.result, m);
      if (i >= 1) row.change[m] = Finite(f - At(rep->rows[i - 1].result, m));
      if (i >= 2) {
        const ModelConvergenceRow& r2 = rep->rows[i - 1];
        const ModelConvergenceRow& r3 = rep->rows[i - 2];
        const double f2 = At(r2.result, m), f3 = At(r3.result, m);
        if (std::isfinite(f) && std::isfinite(f2) && std::isfinite(f3))
          row.order[m] = ObservedOrder(f, f2, f3, r2.h / row.h, r3.h / r2.h).p;
      }
      if (rep->reference_available) row.reference_difference[m] = Finite(f - At(rep->reference, m));
    }
  }
}

}  // namespace

bool ValidateModelConvergence(const ModelConfig& config, const SimulationOptions& base,
                              const ModelConvergenceOptions& options, std::string* error) {
  if (!ValidateLadder(options.dts, base.solver, options.reference_solver, options.safety_factor,
                      error))
    return false;
  if (!config.IsValid(error)) return false;
  for (double h : options.dts) {
    SimulationOptions o = base;
    o.dt = h;
    if (!ModelRunFits(config, o, error)) return false;
  }
  return true;
}

ModelConvergenceReport RunModelConvergence(const ModelConfig& config, const SimulationOptions& base,
                                           const ModelConvergenceOptions& options) {
  ModelConvergenceReport rep;
  rep.model = &config.model();
  rep.config = config.Clone();
  rep.options = base;
  rep.rows.resize(options.dts.size());
  for (std::size_t i = 0; i < options.dts.size(); ++i) rep.rows[i].h = options.dts[i];
  rep.reference_solver = options.reference_solver;
  const SolverInfo* ref =
      options.reference_solver.empty() ? nullptr : FindSolver(options.reference_solver);
  const long n = static_cast<long>(rep.rows.size()) + (ref != nullptr ? 1 : 0);
  const auto job = [&](long i) {
    SimulationOptions o = base;
    if (i < static_cast<long>(rep.rows.size())) {
      o.dt = rep.rows[i].h;
      rep.rows[i].result = config.Simulate(o);
    } else {
      o.solver = options.reference_solver;
      o.dt = ref->fixed_step ? options.dts.back() / 4 : options.dts.back();
      rep.reference = config.Simulate(o);
    }
  };
  ParallelFor(n, options.threads, job, {}, nullptr);
  if (ref != nullptr) {
    rep.reference_available = rep.reference.ok();
    rep.reference_note = rep.reference.note.empty()
                             ? rep.reference.message
                             : rep.reference.message + "; " + rep.reference.note;
  }
  FillRows(&rep);
  const std::size_t nm = rep.model->metrics.size();
  rep.metrics.assign(nm, MetricConvergence{});
  const std::size_t k = rep.rows.size();
  if (k >= 3) {
    for (std::size_t m = 0; m < nm; ++m) {
      const double f1 = At(rep.rows[k - 1].result, m), f2 = At(rep.rows[k - 2].result, m),
                   f3 = At(rep.rows[k - 3].result, m);
      if (!(std::isfinite(f1) && std::isfinite(f2) && std::isfinite(f3))) continue;
      rep.metrics[m] =
          ThreeGridConvergence(f1, f2, f3, rep.rows[k - 2].h / rep.rows[k - 1].h,
                               rep.rows[k - 3].h / rep.rows[k - 2].h, options.safety_factor);
    }
  }
  return rep;
}

}  // namespace obsverify
