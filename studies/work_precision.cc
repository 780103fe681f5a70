#include "studies/work_precision.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "solvers/loop/simulate.h"
#include "solvers/solver_registry.h"

namespace obsverify {

bool WorkPrecisionOptions::IsValid(std::string* error) const {
  auto fail = [&](std::string m) {
    if (error) *error = std::move(m);
    return false;
  };
  for (const std::string& s : solvers)
    if (FindSolver(s) == nullptr) return fail("unknown solver '" + s + "'");
  // More repeats sharpen a median that two shared cores make noisy anyway; 100 is plenty.
  if (repeats < 1 || repeats > 100)
    return fail("WorkPrecisionOptions::repeats must be in [1, 100]");
  if (!(repeat_budget_seconds >= 0) || !std::isfinite(repeat_budget_seconds))
    return fail("WorkPrecisionOptions::repeat_budget_seconds must be finite and >= 0");
  for (double h : dts)
    if (!(h > 0) || GridSteps(T, h) < 1)
      return fail("every WorkPrecisionOptions::dts step must divide WorkPrecisionOptions::T");
  for (double r : rtols)
    if (!(r > 0 && r < 1)) return fail("every WorkPrecisionOptions::rtols value must be in (0, 1)");
  if (dts.empty() && rtols.empty()) return fail("empty ladder");
  LoopConfig c = config;
  if (IsSta(c.scheme) && std::isnan(c.layer_h)) c.layer_h = 1e-3;
  return c.IsValid(error);
}

namespace {

double RelativeError(double x, double ref) { return std::abs(x - ref) / std::abs(ref); }

}  // namespace

WorkPrecisionResult RunWorkPrecision(const WorkPrecisionOptions& options) {
  WorkPrecisionResult out;
  LoopConfig config = options.config;
  if (std::isnan(config.layer_h)) config.layer_h = 1e-3;

  SimulationOptions ref;
  ref.T = options.T;
  ref.solver = options.reference_solver;
  ref.rtol = options.reference_rtol;
  ref.atol = options.reference_rtol * options.atol_per_rtol;
  ref.dt = config.layer_h;  // a sampling period, for solvers that need one
  const bool fallback = FindSolver(ref.solver) == nullptr;
  if (fallback) {
    ref.solver = SolverName(SolverId::kEuler);
    ref.dt = options.fallback_reference_dt;
  }
  char label[32];
  if (fallback) {
    std::snprintf(label, sizeof label, "%g", ref.dt);
    out.reference =
        "euler at h = " + std::string(label) + " (" + options.reference_solver + " not available)";
  } else {
    std::snprintf(label, sizeof label, "%g", ref.rtol);
    out.reference = ref.solver + " at rtol = " + label;
  }
  const SimulationResult r = Simulate(config, ref);
  out.reference_status = r.status;
  out.reference_message = r.message;
  out.reference_metrics = r.metrics;
  if (!r.ok()) return out;  // nothing to measure the errors against

  std::vector<std::string> names = options.solvers;
  if (names.empty())
    for (const SolverInfo& s : Solvers()) names.emplace_back(s.name);
  for (const std::string& name : names) {
    const SolverInfo* info = FindSolver(name);
    const std::vector<double>& ladder = info->fixed_step ? options.dts : options.rtols;
    for (double value : ladder) {
      WorkPrecisionPoint p;
      p.solver = name;
      SimulationOptions o;
      o.T = options.T;
      o.solver = name;
      o.dt = config.layer_h;
      if (info->fixed_step) {
        o.dt = value;
        p.dt = value;
      } else {
        o.rtol = value;
        o.atol = value * options.atol_per_rtol;
        p.rtol = value;
      }
      std::vector<double> seconds;
      SimulationResult run;
      double spent = 0;
      for (int k = 0; k < options.repeats && (k == 0 || spent < options.repeat_budget_seconds);
           ++k) {
        const auto t0 = std::chrono::steady_clock::now();
        run = Simulate(config, o);
        seconds.push_back(
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
        spent += seconds.back();
      }
      p.timed_runs = static_cast<int>(seconds.size());
      std::nth_element(seconds.begin(), seconds.begin() + seconds.size() / 2, seconds.end());
      p.median_seconds = seconds[seconds.size() / 2];
      p.status = run.status;
      p.message = run.message;
      p.metrics = run.metrics;
      p.stats = run.stats;
      if (run.ok()) {
        p.ise_error = RelativeError(run.metrics.ise, out.reference_metrics.ise);
        p.isc_error = RelativeError(run.metrics.isc, out.reference_metrics.isc);
      }
      out.points.push_back(std::move(p));
    }
  }
  return out;
}

}  // namespace obsverify
