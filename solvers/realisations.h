// solvers/realisations/: the same closed loop under other arithmetic (docs/model.md §4), and
// the departures of its members from the exact run's invariant.
//
//   Arithmetic, its names and CpuHasFma()          realisations/arithmetic.h
//   SimulateRealisation(): the operation orders     realisations/simulate_realisation.h,
//                                                   simulate_arith.cc
//   fused: the loop compiled again with FMA          realisations/simulate_fused.cc (the object
//                                                   library obsverify_fused), fused_realisation.h
//   vector: glibc's libmvec                         realisations/vector_math.h
//   kicks at a time and the departure of eo = 0     realisations/departure_runs.h,
//                                                   invariant_departure.h
#pragma once

#include "solvers/realisations/arithmetic.h"
#include "solvers/realisations/departure_runs.h"
