#include "studies/convergence.h"

#include <algorithm>
#include <cmath>
#include <functional>

#include "models/field_message.h"
#include "solvers/loop/simulate.h"
#include "solvers/solver_registry.h"
#include "studies/parallel_for.h"

namespace obsverify {

OrderEstimate ObservedOrder(double f1, double f2, double f3, double r21, double r32) {
  OrderEstimate o;
  const double e21 = f2 - f1, e32 = f3 - f2;
  if (e21 == 0 || e32 == 0) {
    o.note = e21 == 0 && e32 == 0 ? "identical on the three grids" : "a change is exactly zero";
    return o;
  }
  const double ratio = e32 / e21;
  const double s = ratio > 0 ? 1.0 : -1.0;
  o.oscillatory = s < 0;
  double p = std::abs(std::log(std::abs(ratio))) / std::log(r21);
  // Celik's fixed point for a non-constant refinement ratio; one pass is exact when r21 = r32.
  for (int it = 0; it < 100; ++it) {
    const double q = std::log((std::pow(r21, p) - s) / (std::pow(r32, p) - s));
    const double next = std::abs(std::log(std::abs(ratio)) + q) / std::log(r21);
    if (!std::isfinite(next)) break;
    const bool done = std::abs(next - p) < 1e-12 * std::max(1.0, p);
    p = next;
    if (done) break;
  }
  if (!std::isfinite(p)) {
    o.note = "order not defined";
    return o;
  }
  o.p = p;
  if (o.oscillatory) o.note = "oscillatory convergence (changes alternate in sign)";
  return o;
}

MetricConvergence ThreeGridConvergence(double f1, double f2, double f3, double r21, double r32,
                                       double safety_factor) {
  MetricConvergence mc;
  mc.order = ObservedOrder(f1, f2, f3, r21, r32);
  if (mc.order.p && !mc.order.oscillatory && *mc.order.p > 0) {
    const double denom = std::pow(r21, *mc.order.p) - 1.0;
    mc.richardson = f1 + (f1 - f2) / denom;
    mc.gci = safety_factor * std::abs((f2 - f1) / f1) / denom;
  }
  return mc;
}

bool ValidateLadder(const std::vector<double>& dts, const std::string& solver,
                    const std::string& reference_solver, double safety_factor, std::string* error) {
  auto fail = [&](std::string m) {
    if (error) *error = std::move(m);
    return false;
  };
  if (dts.empty()) return fail(FieldMessage("ConvergenceOptions::dts", "needs at least one step"));
  const SolverInfo* info = FindSolver(solver);
  if (info == nullptr || !info->fixed_step)
    return fail(FieldMessage("SimulationOptions::solver", solver,
                             "convergence needs a fixed-step solver (euler, odeint-euler, rk4)"));
  for (std::size_t i = 0; i < dts.size(); ++i)
    for (std::size_t j = i + 1; j < dts.size(); ++j)
      if (dts[i] == dts[j])
        return fail(FieldMessage("ConvergenceOptions::dts", dts[i], "listed twice"));
  // A ladder is written coarsest first, h_1 > h_2 > ... (docs/cli.md §10): one in another
  // order is refused, not sorted silently, so the rows are the ladder as typed.
  for (std::size_t i = 1; i < dts.size(); ++i)
    if (!(dts[i] < dts[i - 1]))
      return fail(FieldMessage(
          "ConvergenceOptions::dts", dts[i],
          "the ladder must decrease strictly (after " + ShortestNumber(dts[i - 1]) + ")"));
  if (!reference_solver.empty() && FindSolver(reference_solver) == nullptr) {
    std::string names;
    for (const SolverInfo& s : Solvers()) names += std::string(s.name) + ", ";
    return fail(FieldMessage("ConvergenceOptions::reference_solver", reference_solver,
                             "unknown solver (known: " + names + "or none)"));
  }
  if (!(safety_factor >= 1))
    return fail(FieldMessage("ConvergenceOptions::safety_factor", safety_factor, "must be >= 1"));
  return true;
}

bool ValidateConvergence(const LoopConfig& config, const SimulationOptions& base,
                         const ConvergenceOptions& options, std::string* error) {
  if (!ValidateLadder(options.dts, base.solver, options.reference_solver, options.safety_factor,
                      error))
    return false;
  for (double h : options.dts) {
    SimulationOptions o = base;
    o.dt = h;
    if (!o.IsValid(error)) return false;
    if (!ResolveConfig(config, o).IsValid(error)) return false;
  }
  return true;
}

namespace {

// Runs every ladder step and, when the reference solver is built, the reference.
void RunLadder(const LoopConfig& config, const SimulationOptions& base,
               const ConvergenceOptions& options, const std::vector<double>& dts,
               ConvergenceReport* rep) {
  rep->reference.solver = options.reference_solver;
  const bool want_reference = !options.reference_solver.empty();
  if (want_reference && FindSolver(options.reference_solver) == nullptr) {
    rep->reference.note = "reference solver '" + options.reference_solver +
                          "' not available in this build; no distance to a continuous-time "
                          "reference";
  }
  const bool run_reference = want_reference && FindSolver(options.reference_solver) != nullptr;
  const long n = static_cast<long>(dts.size()) + (run_reference ? 1 : 0);
  const auto job = [&](long i) {
    SimulationOptions o = base;
    if (i < static_cast<long>(dts.size())) {
      o.dt = dts[i];
      rep->rows[i].result = Simulate(config, o);
    } else {
      o.solver = options.reference_solver;
      // The reference is the continuous-time solution in the pinned arithmetic; a realisation
      // (docs/model.md §4) is one of the Euler ladder, not of its reference.
      o.arithmetic = Arithmetic::kPlain;
      const SolverInfo* info = FindSolver(o.solver);
      // A fixed-step reference runs at a quarter of the finest ladder step.
      o.dt = info->fixed_step ? dts.back() / 4 : std::numeric_limits<double>::quiet_NaN();
      // A boundary-layer STA's width is nu h: the reference keeps the finest ladder step's
      // layer, so it integrates the same right-hand side the ladder converges to.
      LoopConfig c = config;
      if (std::isnan(c.layer_h)) c.layer_h = dts.back();
      rep->reference.result = Simulate(c, o);
    }
  };
  ParallelFor(n, options.threads, job, {}, options.stop);
  if (run_reference) {
    rep->reference.available = rep->reference.result.ok();
    rep->reference.note = rep->reference.result.message;
  }
}

// Each row's change from the coarser row, its observed order and its distance to the reference.
void CompareRows(ConvergenceReport* rep) {
  for (std::size_t i = 0; i < rep->rows.size(); ++i) {
    ConvergenceRow& row = rep->rows[i];
    if (!row.result.ok()) continue;
    for (int m = 0; m < 3; ++m) {
      const double f = MetricValue(row.result.metrics, m);
      if (i >= 1 && rep->rows[i - 1].result.ok())
        row.change[m] = f - MetricValue(rep->rows[i - 1].result.metrics, m);
      if (i >= 2 && rep->rows[i - 1].result.ok() && rep->rows[i - 2].result.ok()) {
        const OrderEstimate o =
            ObservedOrder(f, MetricValue(rep->rows[i - 1].result.metrics, m),
                          MetricValue(rep->rows[i - 2].result.metrics, m),
                          rep->rows[i - 1].h / row.h, rep->rows[i - 2].h / rep->rows[i - 1].h);
        row.order[m] = o.p;
      }
      if (rep->reference.available) {
        const double ref = MetricValue(rep->reference.result.metrics, m);
        row.reference_distance[m] = (f - ref) / std::abs(ref);
      }
    }
  }
}

// Each metric's three-grid estimate from the three finest steps.
void EstimateMetrics(double safety_factor, ConvergenceReport* rep) {
  const std::size_t k = rep->rows.size();
  for (int m = 0; m < 3; ++m) {
    MetricConvergence& mc = rep->metrics[m];
    if (k < 3) {
      mc.order.note = "needs three or more steps";
      continue;
    }
    const ConvergenceRow &r1 = rep->rows[k - 1], &r2 = rep->rows[k - 2], &r3 = rep->rows[k - 3];
    if (!(r1.result.ok() && r2.result.ok() && r3.result.ok())) {
      mc.order.note = "a run of the three finest steps did not complete";
      continue;
    }
    const double f1 = MetricValue(r1.result.metrics, m), f2 = MetricValue(r2.result.metrics, m),
                 f3 = MetricValue(r3.result.metrics, m);
    mc = ThreeGridConvergence(f1, f2, f3, r2.h / r1.h, r3.h / r2.h, safety_factor);
  }
}

}  // namespace

ConvergenceReport RunConvergence(const LoopConfig& config, const SimulationOptions& base,
                                 const ConvergenceOptions& options) {
  ConvergenceReport rep;
  rep.config = config;
  rep.options = base;
  std::vector<double> dts = options.dts;
  std::sort(dts.begin(), dts.end(), std::greater<>());
  rep.rows.resize(dts.size());
  for (std::size_t i = 0; i < dts.size(); ++i) rep.rows[i].h = dts[i];
  RunLadder(config, base, options, dts, &rep);
  CompareRows(&rep);
  EstimateMetrics(options.safety_factor, &rep);
  return rep;
}

}  // namespace obsverify
