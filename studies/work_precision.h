// Work–precision study (in the manner of DiffEqDevTools' work–precision diagrams): every
// solver over a ladder of step sizes (fixed-step) or tolerances (adaptive) on one closed
// loop, error of each metric against a tight reference, median wall time and RHS evaluations.
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "models/loop_config.h"
#include "solvers/simulation_options.h"
#include "solvers/simulation_result.h"

namespace obsverify {

struct WorkPrecisionOptions {
  LoopConfig config;  // its layer_h is held fixed, so every solver integrates the same ODE
  double T = 60;
  std::vector<std::string> solvers;  // empty: every registered solver
  std::vector<double> dts{1e-3, 5e-4, 2.5e-4, 1.25e-4, 6.25e-5};
  std::vector<double> rtols{1e-4, 1e-5, 1e-6, 1e-7, 1e-8};
  double atol_per_rtol = 1e-2;  // atol = rtol * this
  int repeats = 3;              // timing: median over up to this many runs of a point
  // A point is run again only while its runs so far took less than this (s): the figures of a
  // run are deterministic, only its time is noisy, and one run of a second or more is timed to
  // well within the noise of a shared machine (a Google Benchmark-style minimum time).
  double repeat_budget_seconds = 1.0;
  std::string reference_solver = "cvode-bdf";
  double reference_rtol = 1e-11;
  // When the reference solver is not available: Euler at this step (documented fallback).
  double fallback_reference_dt = 1e-5;
  bool IsValid(std::string* error) const;
};

struct WorkPrecisionPoint {
  std::string solver;
  double dt = 0;    // fixed-step solvers (and the sampling period of `sampled`)
  double rtol = 0;  // adaptive solvers
  SimulationStatus status = SimulationStatus::kNotRun;
  std::string message;
  Metrics metrics;
  // |ISE - ISE_ref| / ISE_ref; NaN for a run that did not finish ok.
  double ise_error = std::numeric_limits<double>::quiet_NaN();
  int timed_runs = 0;  // how many runs the median is over (repeats, repeat_budget_seconds)
  double isc_error = std::numeric_limits<double>::quiet_NaN();
  double median_seconds = 0;
  SolverStatistics stats;
};

struct WorkPrecisionResult {
  std::string reference;  // how the reference was computed
  // The reference run's outcome: unless ok, its metrics are no reference, no point is run and
  // the result is failed with reference_message as the reason.
  SimulationStatus reference_status = SimulationStatus::kNotRun;
  std::string reference_message;
  Metrics reference_metrics;
  std::vector<WorkPrecisionPoint> points;
};

// Runs sequentially: timings of concurrent runs on a shared two-core machine would be noise.
WorkPrecisionResult RunWorkPrecision(const WorkPrecisionOptions& options);

}  // namespace obsverify
