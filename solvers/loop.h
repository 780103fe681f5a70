// solvers/loop/: the paper's closed loop (models/loop_config.h) on every solver and scheme,
// and its batched members.
//
//   Simulate(config, options)                  loop/simulate.h: validation, the realisation,
//                                              the reference table, then SimulateLoop()
//   SimulateLoop(loop, ...)                    loop/simulate_loop.h, one translation unit per
//                                              observer: simulate_ii.cc, simulate_sta.cc,
//                                              simulate_sta_implicit.cc
//   SimulateLanes<W>(configs, ...)             loop/lane_euler_sta.h: W explicit-Euler runs at
//                                              once, each bit for bit the scalar run
//   what a run does with its samples           loop/run_sample_tap.h
#pragma once

#include "solvers/loop/lane_euler_sta.h"
#include "solvers/loop/simulate.h"
