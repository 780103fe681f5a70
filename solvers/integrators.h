// solvers/integrators/: every solver of the registry (solvers/solver_registry.h) on ANY system
// that satisfies the concepts of its family (integrators/system_concepts.h). Nothing in this
// folder knows the paper's loop: a model of the registry (solvers/systems.h) and the closed loop
// (solvers/loop.h) both reach the solvers through SimulateSystem().
//
//   SimulateSystem(system, options, integrand, rec)   integrators/simulate_system.h
//     fixed step: euler, rk4, odeint-euler             fixed_step_simulator.h, system_step.h
//     adaptive: dopri5, cash-karp54, rosenbrock4       odeint_adaptive_simulator.h
//     cvode-bdf, cvode-adams (roots, Filippov sliding) cvode_simulator.h, cvode_session.h
//     sampled (plant and controller split)             sampled_simulator.h
//   the metrics of a run: (M32) on the grid, exact quadratures, path metrics
//                                                      trapezoid_metrics.h, metric_quadrature.h,
//                                                      path_metrics.h
//   a reusable step of any system                      system_advancer.h
#pragma once

#include "solvers/integrators/run_outcome.h"
#include "solvers/integrators/simulate_system.h"
#include "solvers/integrators/system_concepts.h"
#include "solvers/integrators/trajectory.h"
