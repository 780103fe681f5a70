// Throughput of the bit-identical exact path (docs/model.md §2), in one run.
//
//   build/obsverify-bench --benchmark_filter='Throughput|ReferenceTable'
//
// Throughput/<scheme>: each iteration runs the same sweep of kSweep configurations two ways,
// interleaved, timing each with the thread's CPU clock: Simulate() one run at a time (the
// process's reference-table cache warm, as for an ensemble's or a sweep's second and later
// runs), and the batches a map or a sweep runs in (studies/member_batches.h: BatchJobs and
// RunJobBatch, 8 lanes where the lane kernel applies, else one by one). The counter `ratio` is
// the one-by-one CPU time over the batches' (per core, since both run on this thread);
// `runs_per_s_*` are the rates. Every figure must agree bit for bit.
// ReferenceTable/h: the memory one table takes against the time it saves per run, beside the
// formula evaluated with and without the skip of exp(-2t^3) = +0 (models/reference.h).
#include <benchmark/benchmark.h>
#include <fmt/format.h>

#include <array>
#include <bit>
#include <ctime>
#include <string>
#include <vector>

#include "bench/keep.h"
#include "models/loop_config.h"
#include "models/reference_samples.h"
#include "solvers/loop/reference_sample_cache.h"
#include "solvers/loop/simulate.h"
#include "studies/member_batches.h"

namespace obsverify {
namespace {

double ThreadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

constexpr int kSweep = 8;

std::vector<LoopConfig> Sweep(Scheme scheme) {
  std::vector<LoopConfig> cs;
  for (int i = 0; i < kSweep; ++i) {
    LoopConfig c;
    c.scheme = scheme;
    c.L = 15;
    c.gains.kp = 1600 + 100 * i;
    cs.push_back(c);
  }
  return cs;
}

void BM_Throughput(benchmark::State& state, Scheme scheme, double h) {
  const std::vector<LoopConfig> sweep = Sweep(scheme);
  SimulationOptions o;
  o.dt = h;
  o.T = 60;
  std::vector<SimulationJob> jobs;
  for (const LoopConfig& c : sweep) jobs.push_back({c, o});
  const std::vector<MemberBatch> batches = BatchJobs(jobs);
  double single_cpu = 0, batched_cpu = 0;
  long runs = 0;
  bool identical = true;
  const auto same = [](const SimulationResult& a, const SimulationResult& b) {
    return a.ok() && b.ok() &&
           std::bit_cast<std::uint64_t>(a.metrics.isc) ==
               std::bit_cast<std::uint64_t>(b.metrics.isc) &&
           std::bit_cast<std::uint64_t>(a.metrics.ise) ==
               std::bit_cast<std::uint64_t>(b.metrics.ise) &&
           std::bit_cast<std::uint64_t>(a.path.u_tv) == std::bit_cast<std::uint64_t>(b.path.u_tv);
  };
  for (auto _ : state) {
    std::vector<SimulationResult> b;
    for (const LoopConfig& c : sweep) {
      const double t1 = ThreadCpuSeconds();
      b.push_back(Simulate(c, o));
      single_cpu += ThreadCpuSeconds() - t1;
      ++runs;
    }
    const double t3 = ThreadCpuSeconds();
    std::vector<SimulationResult> c(jobs.size());
    for (const MemberBatch& batch : batches) {
      std::vector<SimulationResult> r = RunJobBatch(jobs, batch);
      for (std::size_t i = 0; i < r.size(); ++i) c[batch.members[i]] = std::move(r[i]);
    }
    batched_cpu += ThreadCpuSeconds() - t3;
    for (std::size_t i = 0; i < jobs.size(); ++i) identical = identical && same(b[i], c[i]);
  }
  if (!identical) state.SkipWithError("the paths differ in a figure");
  state.counters["ratio"] = single_cpu / batched_cpu;
  state.counters["runs_per_s_single"] = runs / single_cpu;
  state.counters["runs_per_s_batched"] = runs / batched_cpu;
  state.counters["ns_per_step_single"] = 1e9 * single_cpu / (runs * (o.T / h));
}

// The formula without the skip of exp(-2t^3) = +0 (the multisine has none).
ReferenceSample Unskipped(ReferenceKind kind, double t) {
  return kind == ReferenceKind::kPaper ? reference_internal::PaperReference<false>(t)
                                       : reference_internal::MultisineReference(t);
}

// One table: its bytes (and those of the same samples stored in full), the time to build it
// and the time the formula takes for the same points (what one run recomputes).
void BM_ReferenceTable(benchmark::State& state, ReferenceKind kind, double h) {
  const long n = GridSteps(60.0, h);
  double build_cpu = 0, eval_cpu = 0, skip_cpu = 0, lookup_cpu = 0;
  std::size_t bytes = 0;
  long head = 0;
  for (auto _ : state) {
    const double t0 = ThreadCpuSeconds();
    const auto table = ReferenceSamples::Build(Reference(kind), h, n);
    const double t1 = ThreadCpuSeconds();
    double sum = 0;
    for (long k = 0; k <= n; ++k) sum += Unskipped(kind, static_cast<double>(k) * h).xd_dot;
    const double t2 = ThreadCpuSeconds();
    const Reference skipping(kind);
    for (long k = 0; k <= n; ++k) sum += skipping.Evaluate(static_cast<double>(k) * h).xd_dot;
    const double t3 = ThreadCpuSeconds();
    const Reference tabled(kind, &*table);
    for (long k = 0; k <= n; ++k) sum += tabled.At(static_cast<double>(k) * h).xd_dot;
    const double t4 = ThreadCpuSeconds();
    Keep(sum);
    build_cpu += t1 - t0;
    eval_cpu += t2 - t1;
    skip_cpu += t3 - t2;
    lookup_cpu += t4 - t3;
    bytes = table->Bytes();
    head = table->head_size();
  }
  const double it = static_cast<double>(state.iterations());
  state.counters["table_MB"] = static_cast<double>(bytes) / 1e6;
  state.counters["full_MB"] = static_cast<double>(n + 1) * sizeof(ReferenceSample) / 1e6;
  state.counters["head_points"] = static_cast<double>(head);
  state.counters["build_ms"] = 1e3 * build_cpu / it;
  state.counters["unskipped_eval_ms"] = 1e3 * eval_cpu / it;
  state.counters["skip_eval_ms"] = 1e3 * skip_cpu / it;
  state.counters["lookup_ms"] = 1e3 * lookup_cpu / it;
}

const bool kRegistered = [] {
  for (Scheme scheme :
       {Scheme::kIi, Scheme::kStaSign, Scheme::kStaBoundaryLayer, Scheme::kStaImplicit}) {
    for (double h : {1e-4, 1e-5}) {
      benchmark::RegisterBenchmark(
          fmt::format("Throughput/{}/h={:g}", SchemeName(scheme), h).c_str(), BM_Throughput, scheme,
          h)
          ->Unit(benchmark::kMillisecond)
          ->Iterations(h < 1e-4 ? 1 : 3);
    }
  }
  for (ReferenceKind kind : {ReferenceKind::kPaper, ReferenceKind::kMultisine}) {
    for (double h : {1e-3, 1e-4, 1e-5}) {
      benchmark::RegisterBenchmark(
          fmt::format("ReferenceTable/{}/h={:g}", ReferenceKindName(kind), h).c_str(),
          BM_ReferenceTable, kind, h)
          ->Unit(benchmark::kMillisecond)
          ->Iterations(2);
    }
  }
  return true;
}();

}  // namespace
}  // namespace obsverify
