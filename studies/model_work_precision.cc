#include "studies/model_work_precision.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "models/field_message.h"
#include "solvers/solver_registry.h"

namespace obsverify {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

bool IsFixedStep(const std::string& solver) {
  const SolverInfo* info = FindSolver(solver);
  return info != nullptr && info->fixed_step;
}

// The smallest finite step of the setups; NaN if none has one.
double SmallestStep(const std::vector<ModelWorkSetup>& setups) {
  double h = kNaN;
  for (const ModelWorkSetup& s : setups)
    if (std::isfinite(s.dt) && !(h <= s.dt)) h = s.dt;
  return h;
}

// The finest setup: the smallest step of a fixed-step one, else the smallest rtol.
const ModelWorkSetup* FinestSetup(const std::vector<ModelWorkSetup>& setups) {
  const ModelWorkSetup* best = nullptr;
  for (const ModelWorkSetup& s : setups) {
    if (best == nullptr) {
      best = &s;
      continue;
    }
    const bool fs = IsFixedStep(s.solver), fb = IsFixedStep(best->solver);
    if (fs != fb) {
      if (fs) best = &s;
    } else if (fs ? s.dt < best->dt : s.rtol < best->rtol) {
      best = &s;
    }
  }
  return best;
}

SimulationOptions ReferenceOptions(const SimulationOptions& base,
                                   const ModelWorkPrecisionOptions& options) {
  if (options.reference_solver.empty())
    return SetupOptions(base, *FinestSetup(options.setups), options.atol_per_rtol);
  ModelWorkSetup ref;
  ref.solver = options.reference_solver;
  const double h = SmallestStep(options.setups);
  if (IsFixedStep(ref.solver)) {
    ref.dt = std::isnan(options.reference_dt) ? h / 4 : options.reference_dt;
  } else {
    ref.dt = std::isnan(options.reference_dt) ? h : options.reference_dt;
    ref.rtol = options.reference_rtol;
  }
  return SetupOptions(base, ref, options.atol_per_rtol);
}

std::string SetupLabel(const SimulationOptions& o) {
  const SolverInfo* info = FindSolver(o.solver);
  const bool adaptive = info != nullptr && !info->fixed_step;
  std::string label = o.solver;
  if (adaptive) label += " at rtol = " + ShortestNumber(o.rtol);
  if (!std::isnan(o.dt))
    label += std::string(adaptive ? "," : " at") + " h = " + ShortestNumber(o.dt);
  return label;
}

// Runs `o` up to `repeats` times while the runs took less than the budget; the last result.
ModelRunResult TimedRuns(const ModelConfig& config, const SimulationOptions& o,
                         const ModelWorkPrecisionOptions& options, ModelWorkPoint* p) {
  std::vector<double> seconds;
  ModelRunResult run;
  double spent = 0;
  for (int k = 0; k < options.repeats && (k == 0 || spent < options.repeat_budget_seconds); ++k) {
    const auto t0 = std::chrono::steady_clock::now();
    run = config.Simulate(o);
    seconds.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    spent += seconds.back();
  }
  p->timed_runs = static_cast<int>(seconds.size());
  std::nth_element(seconds.begin(), seconds.begin() + seconds.size() / 2, seconds.end());
  p->median_seconds = seconds[seconds.size() / 2];
  return run;
}

}  // namespace

SimulationOptions SetupOptions(const SimulationOptions& base, const ModelWorkSetup& setup,
                               double atol_per_rtol) {
  SimulationOptions o = base;
  o.solver = setup.solver;
  o.dt = setup.dt;
  const SolverInfo* info = FindSolver(setup.solver);
  if (info != nullptr && info->uses_tolerances && !std::isnan(setup.rtol)) {
    o.rtol = setup.rtol;
    o.atol = setup.rtol * atol_per_rtol;
  }
  return o;
}

bool ValidateModelWorkPrecision(const ModelConfig& config, const SimulationOptions& base,
                                const ModelWorkPrecisionOptions& options, std::string* error) {
  auto fail = [&](std::string m) {
    *error = std::move(m);
    return false;
  };
  if (options.setups.empty())
    return fail(FieldMessage("ModelWorkPrecisionOptions::setups", "needs at least one setup"));
  // More repeats sharpen a median that two shared cores make noisy anyway; 100 is plenty.
  if (options.repeats < 1 || options.repeats > 100)
    return fail(
        FieldMessage("ModelWorkPrecisionOptions::repeats", options.repeats, "must be in [1, 100]"));
  if (!(options.repeat_budget_seconds >= 0) || !std::isfinite(options.repeat_budget_seconds))
    return fail(FieldMessage("ModelWorkPrecisionOptions::repeat_budget_seconds",
                             options.repeat_budget_seconds, "must be finite and >= 0"));
  if (!(std::isfinite(options.atol_per_rtol) && options.atol_per_rtol > 0))
    return fail(FieldMessage("ModelWorkPrecisionOptions::atol_per_rtol", options.atol_per_rtol,
                             "must be > 0"));
  if (!options.reference_solver.empty() && FindSolver(options.reference_solver) == nullptr)
    return fail(FieldMessage("ModelWorkPrecisionOptions::reference_solver",
                             options.reference_solver, "unknown solver"));
  if (!config.IsValid(error)) return false;
  for (const ModelWorkSetup& s : options.setups) {
    const SolverInfo* info = FindSolver(s.solver);
    if (info != nullptr && !info->fixed_step && !(s.rtol > 0 && s.rtol < 1))
      return fail(FieldMessage("ModelWorkPrecisionOptions::setups.rtol", s.rtol,
                               "must be in (0, 1) (solver " + s.solver + ")"));
    const SimulationOptions o = SetupOptions(base, s, options.atol_per_rtol);
    if (!ModelRunFits(config, o, error)) {
      *error = "setup " + SetupLabel(o) + ": " + *error;
      return false;
    }
  }
  const SimulationOptions ref = ReferenceOptions(base, options);
  if (!ModelRunFits(config, ref, error)) {
    *error = "the reference " + SetupLabel(ref) + ": " + *error;
    return false;
  }
  return true;
}

ModelWorkPrecisionResult RunModelWorkPrecision(const ModelConfig& config,
                                               const SimulationOptions& base,
                                               const ModelWorkPrecisionOptions& options) {
  ModelWorkPrecisionResult out;
  out.model = &config.model();
  out.config = config.Clone();
  out.base = base;
  const SimulationOptions ref = ReferenceOptions(base, options);
  out.reference = (options.reference_solver.empty() ? "the finest setup, " : "") + SetupLabel(ref);
  out.reference_result = config.Simulate(ref);
  if (!out.reference_result.ok()) return out;  // nothing to measure the errors against
  const std::vector<double>& fref = out.reference_result.metrics;
  for (const ModelWorkSetup& s : options.setups) {
    ModelWorkPoint p;
    p.setup = s;
    p.result = TimedRuns(config, SetupOptions(base, s, options.atol_per_rtol), options, &p);
    p.error.assign(out.model->metrics.size(), kNaN);
    if (p.result.ok()) {
      // Absolute: a metric may be 0 on the reference (the relay's x_end).
      for (std::size_t m = 0; m < p.error.size() && m < fref.size(); ++m)
        p.error[m] = std::abs(p.result.metrics[m] - fref[m]);
    }
    out.points.push_back(std::move(p));
  }
  return out;
}

}  // namespace obsverify
