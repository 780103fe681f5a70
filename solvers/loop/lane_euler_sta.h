// Batched members (docs/model.md §2, §4): up to W runs of the explicit-Euler STA loop advanced
// together in lanes, structure of arrays, with the reference evaluated once per step for all of
// them (it depends on t only, and every lane steps the same grid t_k = k h).
//
// Each lane performs exactly the scalar loop's operations in the scalar loop's order (the model's
// own inline functions, called lane by lane; libm once per lane and call), so a lane's result is
// bit for bit Simulate() of its configuration for the realisations plain, order-b and order-c
// (tests/lanes_test.cc checks every field, path facts included). The lanes are independent:
// they may differ in any parameter (start, gains, L, plant, ...) except the scheme and the
// reference, and a lane's result does not depend on the others. The `vector` realisation is
// this kernel with the loop's transcendental functions taken from libmvec
// (solvers/realisations/vector_math.h); it changes the bits and is never the default.
#pragma once

#include <memory>
#include <span>
#include <string>
#include <vector>

#include "models/loop_config.h"
#include "solvers/integrators/trajectory.h"
#include "solvers/simulation_options.h"
#include "solvers/simulation_result.h"

namespace obsverify {

// Whether `configs` can run in lanes under `options`: the solver is euler; every config is
// sta-sign, sta-bl or sta-implicit, all of the same scheme and reference; the realisation is
// plain, order-b, order-c or vector. `why` receives the reason otherwise.
bool LanesSupport(std::span<const LoopConfig> configs, const SimulationOptions& options,
                  std::string* why);

// The lane widths instantiated (solvers/loop/lane_euler_sta.cc).
inline constexpr int kLaneWidths[] = {4, 8, 16};

// Runs every configs[i] under options, configs.size() <= W, the remaining lanes idle; result i
// is configs[i]'s. `recordings` is empty or holds one optional recording per config, fed as
// SimulateFixedStep feeds its recording. Configurations or options that fail validation give
// Simulate()'s failure. Precondition: LanesSupport(configs, options); W is 4 (the vector
// realisation only), 8 or 16.
template <int W>
std::vector<SimulationResult> SimulateLanes(std::span<const LoopConfig> configs,
                                            const SimulationOptions& options,
                                            std::span<const Recording* const> recordings = {});

extern template std::vector<SimulationResult> SimulateLanes<4>(std::span<const LoopConfig>,
                                                               const SimulationOptions&,
                                                               std::span<const Recording* const>);
extern template std::vector<SimulationResult> SimulateLanes<8>(std::span<const LoopConfig>,
                                                               const SimulationOptions&,
                                                               std::span<const Recording* const>);
extern template std::vector<SimulationResult> SimulateLanes<16>(std::span<const LoopConfig>,
                                                                const SimulationOptions&,
                                                                std::span<const Recording* const>);

// One run of the `vector` realisation (Simulate() comes here for --arith vector): the lane kernel
// with libmvec, the run in lane 0 of 4. Fails with the reason where LanesSupport() or
// vector_abi::Available() refuses.
SimulationResult SimulateVector(const LoopConfig& config, const SimulationOptions& options,
                                const Recording* recording);

// The lane side of DepartureRunner (solvers/realisations/departure_runs.h): the nominal run of
// `base` in all kDepartureLanes lanes at once, its whole lane state kept every `every` grid steps.
inline constexpr int kDepartureLanes = 8;

class LaneDepartures {
 public:
  virtual ~LaneDepartures() = default;
  // The unkicked run: lane 0 of the nominal batch, bit for bit Simulate(base, options).
  virtual const SimulationResult& nominal() const = 0;
  // Members with kicks[i], kicks.size() <= kDepartureLanes, resumed from the last checkpoint
  // at or before their earliest kick step; *steps receives the grid steps advanced.
  // Precondition: every kick is active, valid for base and options, and its step is before the
  // step count of nominal(). Thread-safe (const: a checkpoint is copied, never changed).
  virtual std::vector<SimulationResult> RunBatch(std::span<const TimedKick> kicks,
                                                 long* steps) const = 0;
};

// The nominal run of base under options, kept every `every` >= 1 steps; *steps receives its
// grid steps. Null where LanesSupport(base, options) refuses, the vector realisation is not
// available, or base or options are invalid: the caller then runs Simulate() per member.
std::unique_ptr<const LaneDepartures> MakeLaneDepartures(const LoopConfig& base,
                                                         const SimulationOptions& options,
                                                         long every, long* steps);

}  // namespace obsverify
