// Departure sweeps (solvers/realisations/departure_runs.h, docs/model.md §4): the sign STA (1600,
// 1100), L = 20, h = 1 ms, T = 60 s, with a kick of xh2 by +1e-15 at t_d = 0, 0.1, ..., 59.9 s (600
// members), all in one benchmark run, single-threaded, so that the ratios are taken within
// the run:
//
//   build/obsverify-bench --benchmark_filter=Departure
//
//   Departure/sign_A_L20/scalar     Simulate() of each member from t = 0
//   Departure/sign_A_L20/lanes:8    the same members in lanes, SimulateLanes<8>, from t = 0
//   Departure/sign_A_L20/runner:8   DepartureRunner::Run (the nominal computed once, in the
//                                   timing; members resume from its checkpoints)
//
// Every variant gives the same results bit for bit (tests/departure_runs_test.cc).
#include <benchmark/benchmark.h>

#include <vector>

#include "solvers/loop/lane_euler_sta.h"
#include "solvers/loop/simulate.h"
#include "solvers/realisations/departure_runs.h"

namespace obsverify {
namespace {

LoopConfig Base() {
  LoopConfig c;
  c.scheme = Scheme::kStaSign;
  c.gains = {1600, 1100};
  c.L = 20;
  return c;
}

SimulationOptions Options() {
  SimulationOptions o;
  o.solver = "euler";
  o.dt = 1e-3;
  o.T = 60;
  return o;
}

std::vector<TimedKick> Kicks() {
  std::vector<TimedKick> kicks;
  for (int i = 0; i < 600; ++i) {
    TimedKick k;
    k.t = 0.1 * i;
    k.state = 3;
    k.size = 1e-15;
    kicks.push_back(k);
  }
  return kicks;
}

std::vector<LoopConfig> Members() {
  std::vector<LoopConfig> out;
  for (const TimedKick& k : Kicks()) {
    LoopConfig c = Base();
    c.kick = k;
    out.push_back(c);
  }
  return out;
}

void BM_DepartureScalar(benchmark::State& state) {
  const std::vector<LoopConfig> members = Members();
  const SimulationOptions o = Options();
  for (auto _ : state)
    for (const LoopConfig& c : members) benchmark::DoNotOptimize(Simulate(c, o));
  state.SetItemsProcessed(state.iterations() * static_cast<long>(members.size()));
}

void BM_DepartureLanes(benchmark::State& state) {
  const std::vector<LoopConfig> members = Members();
  const SimulationOptions o = Options();
  for (auto _ : state)
    for (std::size_t i = 0; i < members.size(); i += 8) {
      const std::size_t n = std::min<std::size_t>(8, members.size() - i);
      benchmark::DoNotOptimize(SimulateLanes<8>(std::span(members).subspan(i, n), o));
    }
  state.SetItemsProcessed(state.iterations() * static_cast<long>(members.size()));
}

void BM_DepartureRunner(benchmark::State& state) {
  const std::vector<TimedKick> kicks = Kicks();
  const SimulationOptions o = Options();
  long steps = 0;
  for (auto _ : state) {
    const DepartureRunner runner(Base(), o);
    benchmark::DoNotOptimize(runner.Run(kicks, 8));
    steps = runner.StepsRun();
  }
  state.counters["batch_steps"] = static_cast<double>(steps);
  state.SetItemsProcessed(state.iterations() * static_cast<long>(kicks.size()));
}

BENCHMARK(BM_DepartureScalar)->Name("Departure/sign_A_L20/scalar")->Unit(benchmark::kMillisecond);
BENCHMARK(BM_DepartureLanes)->Name("Departure/sign_A_L20/lanes:8")->Unit(benchmark::kMillisecond);
BENCHMARK(BM_DepartureRunner)->Name("Departure/sign_A_L20/runner:8")->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace obsverify
