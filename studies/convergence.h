// Step convergence of one configuration (docs/model.md §3): a ladder of steps h_1 > h_2 > ... >
// h_n, each metric per h, its change per refinement, the observed order, the Richardson
// extrapolate, the grid-convergence index, and the distance to a continuous-time reference.
//
// With f_1 the finest result, f_2, f_3 the next coarser ones, r21 = h2/h1, r32 = h3/h2,
// e21 = f2 - f1, e32 = f3 - f2 (Roache 1998; Celik et al. 2008, J. Fluids Eng. 130 078001):
//   observed order   p = |ln|e32/e21| + q(p)| / ln r21,
//                    q(p) = ln((r21^p - s) / (r32^p - s)),  s = sign(e32/e21)
//                    (fixed-point iteration; q = 0 for a constant ratio)
//   Richardson       f_ext = f1 + (f1 - f2) / (r21^p - 1)
//   GCI (fine grid)  GCI = Fs |e21 / f1| / (r21^p - 1),   Fs = 1.25 (three or more grids)
// s < 0 means oscillatory convergence: p is then not meaningful and is reported as such.
#pragma once

#include <array>
#include <atomic>
#include <optional>
#include <string>
#include <vector>

#include "models/loop_config.h"
#include "solvers/metric_names.h"  // kMetricNames, MetricValue
#include "solvers/simulation_options.h"
#include "solvers/simulation_result.h"

namespace obsverify {

struct ConvergenceOptions {
  std::vector<double> dts;                     // any order; sorted coarse to fine
  std::string reference_solver = "cvode-bdf";  // empty: no reference
  double safety_factor = 1.25;                 // Fs of the GCI (Roache, three or more grids)
  int threads = 0;
  // Read between the runs (the Python module's Ctrl-C); once true, RunConvergence throws
  // Cancelled (studies/parallel_for.h). Null: never cancelled.
  const std::atomic<bool>* stop = nullptr;
};

struct ConvergenceRow {
  double h = 0;
  SimulationResult result;
  std::array<std::optional<double>, 3> change;  // f(h_i) - f(h_{i-1}), from the coarser row
  std::array<std::optional<double>, 3> order;   // p from this row and the two coarser ones
  std::array<std::optional<double>, 3> reference_distance;  // (f(h) - f_ref) / |f_ref|
};

struct OrderEstimate {
  std::optional<double> p;
  bool oscillatory = false;
  std::string note;
};

struct MetricConvergence {
  OrderEstimate order;               // from the three finest grids
  std::optional<double> richardson;  // extrapolate
  std::optional<double> gci;         // relative, fine grid
};

struct ConvergenceReference {
  std::string solver;
  bool available = false;
  std::string note;  // why it is missing, or what it reported
  SimulationResult result;
};

struct ConvergenceReport {
  LoopConfig config;
  SimulationOptions options;  // dt unused
  std::vector<ConvergenceRow> rows;
  std::array<MetricConvergence, 3> metrics;
  ConvergenceReference reference;
};

// Precondition: options.dts has at least one h > 0 on the grid of T and t_from (checked by
// ValidateConvergence). Runs every h (and the reference) in parallel.
ConvergenceReport RunConvergence(const LoopConfig& config, const SimulationOptions& base,
                                 const ConvergenceOptions& options);
bool ValidateConvergence(const LoopConfig& config, const SimulationOptions& base,
                         const ConvergenceOptions& options, std::string* error);

// The checks of a step ladder that do not depend on the system: at least one step, a fixed-step
// solver, each step once and in strictly decreasing order, a known reference solver (or none),
// a safety factor >= 1. ValidateConvergence and the ladders of other models start with it.
bool ValidateLadder(const std::vector<double>& dts, const std::string& solver,
                    const std::string& reference_solver, double safety_factor, std::string* error);

// The three-grid estimates above, exposed for tests: f1 finest.
OrderEstimate ObservedOrder(double f1, double f2, double f3, double r21, double r32);

// Order, Richardson extrapolate and GCI from any three values on grids h1 < h2 < h3 (f1 on the
// finest), r21 = h2/h1, r32 = h3/h2: what RunConvergence reports per metric, for a quantity
// of any system (docs/extending.md).
MetricConvergence ThreeGridConvergence(double f1, double f2, double f3, double r21, double r32,
                                       double safety_factor = 1.25);

}  // namespace obsverify
