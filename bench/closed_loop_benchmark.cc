// Cost of the closed loop: every registered solver on every scheme, and the plain hand-written
// loop of the same equations (tests/independent/plain_closed_loop.h) as the baseline, so the
// ratio of our layers to the bare arithmetic is measured side by side in one run.
//
//   build/obsverify-bench --benchmark_filter='Euler|Plain'   # our layers' 1.3x budget
//   build/obsverify-bench --benchmark_filter='StaStep'       # implicit vs explicit sign STA
//
// Counters: steps, rhs_evals, rejected (per run), time_per_step and max_rss_kB.
#include <benchmark/benchmark.h>
#include <fmt/format.h>
#include <sys/resource.h>
#include <sys/wait.h>

#include <cstdlib>
#include <string>
#include <vector>

#include "bench/keep.h"
#include "reports/process.h"
#include "solvers/loop/simulate.h"
#include "solvers/solver_registry.h"
#include "tests/independent/plain_closed_loop.h"

namespace obsverify {
namespace {

using independent::PlainConfig;
using independent::PlainScheme;

constexpr double kFixedStep = 1e-4;  // 600k steps over 60 s

LoopConfig Config(Scheme scheme) {
  LoopConfig c;
  c.scheme = scheme;
  c.L = 15;
  return c;
}

PlainScheme ToPlain(Scheme s) {
  return s == Scheme::kIi
             ? PlainScheme::kIi
             : (s == Scheme::kStaSign ? PlainScheme::kStaSign : PlainScheme::kStaBoundaryLayer);
}

void SetCounters(benchmark::State& state, const SolverStatistics& s) {
  state.counters["steps"] = static_cast<double>(s.steps);
  state.counters["rhs_evals"] = static_cast<double>(s.rhs_evals);
  state.counters["rejected"] = static_cast<double>(s.rejected_steps);
  // Seconds per step (printed with an SI prefix, e.g. 70n = 70 ns).
  state.counters["time_per_step"] = benchmark::Counter(
      static_cast<double>(s.steps),
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

long MaxRssKb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss;
}

// The baseline: one plain for-loop of docs/model.md §1–2, no model or solver layers.
void BM_PlainLoop(benchmark::State& state, Scheme scheme, double h, double T) {
  PlainConfig c;
  c.scheme = ToPlain(scheme);
  c.h = h;
  c.T = T;
  c.L = 15;
  long steps = 0;
  for (auto _ : state) {
    const auto r = independent::RunPlain(c);
    Keep(r.ise);
    steps = r.steps;
  }
  SolverStatistics s;
  s.steps = steps;
  s.rhs_evals = steps;
  SetCounters(state, s);
}

// A whole 60 s run through LoopConfig -> Simulate -> the registered solver.
void BM_Solver(benchmark::State& state, Scheme scheme, std::string solver, double h, double T) {
  const LoopConfig c = Config(scheme);
  SimulationOptions o;
  o.solver = solver;
  o.T = T;
  if (FindSolver(solver)->fixed_step || scheme == Scheme::kStaBoundaryLayer) o.dt = h;
  SimulationResult r;
  for (auto _ : state) {
    r = Simulate(c, o);
    Keep(r.metrics.ise);
  }
  if (!r.ok()) state.SkipWithError(r.message.c_str());
  SetCounters(state, r.stats);
  state.counters["max_rss_kB"] = static_cast<double>(MaxRssKb());
}

// Panel B of Table 6: the STA at its own poles (6400, 160), L = 40, with the handicapped start
// xh2(0) = 2 and prior (0.01, 0.01): the observer leaves eo = 0.
LoopConfig PanelB(Scheme scheme) {
  LoopConfig c;
  c.scheme = scheme;
  c.gains = {6400, 160};
  c.L = 40;
  c.xh2_0 = 2;
  c.prior = std::array<double, 2>{0.01, 0.01};
  return c;
}

// The implicit STA's step (docs/model.md §1.5) against the explicit sign step, same loop,
// same Euler plant, same grid: the cost ratio per step is read off one benchmark run.
void BM_StaStep(benchmark::State& state, LoopConfig c, double h) {
  SimulationOptions o;
  o.solver = "euler";
  o.dt = h;
  SimulationResult r;
  for (auto _ : state) {
    r = Simulate(c, o);
    Keep(r.metrics.ise);
  }
  if (!r.ok()) state.SkipWithError(r.message.c_str());
  SetCounters(state, r.stats);
}

double ChildrenCpuSeconds() {
  rusage u{};
  getrusage(RUSAGE_CHILDREN, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

// The `simulate` command as a whole process (start-up, parsing, output included) for a
// 6-million-step Euler run, h = 10 us over 60 s. The iteration time is the CPU time of the
// child process (obsverify, started without a shell), so it compares with PlainLoop6M's CPU time
// column even when the shared machine is loaded.
void BM_SimulateProcess(benchmark::State& state, Scheme scheme) {
  std::vector<std::string> argv{
      OBSVERIFY_BINARY, "simulate", "--scheme", std::string(SchemeName(scheme)),
      "--kp",           "1600",     "--kv",     "1100",
      "--dt",           "1e-5",     "--json"};
  if (IsSta(scheme)) argv.insert(argv.end(), {"--L", "15"});
  for (auto _ : state) {
    const double t0 = ChildrenCpuSeconds();
    const reports::ProcessResult run = reports::RunProcess(argv);
    const double t1 = ChildrenCpuSeconds();
    if (!run.ok()) state.SkipWithError(("simulate failed: " + run.error).c_str());
    state.SetIterationTime(t1 - t0);
  }
  SolverStatistics s;
  s.steps = 6'000'000;
  SetCounters(state, s);
}

const Scheme kSchemes[] = {Scheme::kIi, Scheme::kStaSign, Scheme::kStaBoundaryLayer};

// Registered at start-up from the solver registry, so a new solver is benchmarked without
// touching this file.
const bool kRegistered = [] {
  for (Scheme scheme : kSchemes) {
    const std::string name(SchemeName(scheme));
    benchmark::RegisterBenchmark(("PlainLoop/" + name).c_str(), BM_PlainLoop, scheme, kFixedStep,
                                 60.0)
        ->Unit(benchmark::kMillisecond);
    for (const SolverInfo& s : Solvers()) {
      const double h = s.name == "sampled" ? 1e-3 : kFixedStep;
      benchmark::RegisterBenchmark(("Solver/" + std::string(s.name) + "/" + name).c_str(),
                                   BM_Solver, scheme, std::string(s.name), h, 60.0)
          ->Unit(benchmark::kMillisecond);
    }
    // 6-million-step runs: the plain loop and the whole simulate process.
    benchmark::RegisterBenchmark(("PlainLoop6M/" + name).c_str(), BM_PlainLoop, scheme, 1e-5, 60.0)
        ->Unit(benchmark::kMillisecond)
        ->Iterations(3);
    benchmark::RegisterBenchmark(("SimulateProcess6M/" + name).c_str(), BM_SimulateProcess, scheme)
        ->Unit(benchmark::kMillisecond)
        ->UseManualTime()
        ->Iterations(3);
    // Growth: cost against horizon T and against 1/h (expected linear, memory flat).
    for (double T : {7.5, 15.0, 30.0, 60.0})
      benchmark::RegisterBenchmark(fmt::format("EulerHorizon/{}/T={:g}", name, T).c_str(),
                                   BM_Solver, scheme, std::string("euler"), kFixedStep, T)
          ->Unit(benchmark::kMillisecond);
    for (double h : {4e-4, 2e-4, 1e-4, 5e-5})
      benchmark::RegisterBenchmark(fmt::format("EulerStep/{}/h={:g}", name, h).c_str(), BM_Solver,
                                   scheme, std::string("euler"), h, 60.0)
          ->Unit(benchmark::kMillisecond);
  }
  for (const char* panel : {"A", "B"})
    for (Scheme scheme : {Scheme::kStaSign, Scheme::kStaImplicit}) {
      const LoopConfig c = std::string(panel) == "A" ? Config(scheme) : PanelB(scheme);
      benchmark::RegisterBenchmark(fmt::format("StaStep/{}/{}", panel, SchemeName(scheme)).c_str(),
                                   BM_StaStep, c, kFixedStep)
          ->Unit(benchmark::kMillisecond);
    }
  return true;
}();

}  // namespace
}  // namespace obsverify

BENCHMARK_MAIN();
