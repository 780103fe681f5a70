// Rig-log reading speed: an hour at 500 Hz (1.8M rows with t, counts, duty, ref written at full
// precision, ~100 MB) parsed from memory and read from a file, plus the writer.
//
//   build/obsverify-bench --benchmark_filter=RigLog
//
// Counters: rows, MB and rows_per_s. The target is well under a second for an hour of log.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "replay/rig_log.h"

namespace obsverify {
namespace {

// A synthetic hour: a tracking-like signal, counts of an 8384-count encoder.
RigLog Hour() {
  RigLog log;
  log.meta = RigLogMetadata::FromEntries(
      {{"sample_period", "0.002", 0}, {"counts_per_rev", "8384", 0}}, "bench");
  const long n = 3600L * 500 + 1;
  log.t.reserve(n);
  log.counts.reserve(n);
  log.duty.reserve(n);
  log.ref.reserve(n);
  for (long k = 0; k < n; ++k) {
    const double t = static_cast<double>(k) / 500.0;
    const double xd = std::sin(t) + std::sin(3 * t) / 3 + std::sin(5 * t) / 5;
    log.t.push_back(t);
    log.counts.push_back(std::lround(xd * 8384 / (2 * 3.14159265358979323846)));
    log.duty.push_back(0.4 * std::cos(t) + 0.1 * std::sin(157 * t));
    log.ref.push_back(xd);
  }
  return log;
}

const std::string& HourText() {
  static const std::string text = FormatRigLog(Hour());
  return text;
}

void SetCounters(benchmark::State& state, std::size_t rows, std::size_t bytes) {
  state.counters["rows"] = static_cast<double>(rows);
  state.counters["MB"] = static_cast<double>(bytes) / 1e6;
  state.counters["rows_per_s"] =
      benchmark::Counter(static_cast<double>(rows), benchmark::Counter::kIsIterationInvariantRate);
}

void BM_RigLogParseHour(benchmark::State& state) {
  const std::string& text = HourText();
  std::size_t rows = 0;
  for (auto _ : state) {
    const RigLog log = ParseRigLog(text, "hour");
    rows = log.size();
    benchmark::DoNotOptimize(log.duty.data());
  }
  SetCounters(state, rows, text.size());
}
BENCHMARK(BM_RigLogParseHour)->Unit(benchmark::kMillisecond)->Iterations(3);

void BM_RigLogReadHourFile(benchmark::State& state) {
  const std::string path = "/tmp/obsverify_bench_hour.csv";
  {
    std::FILE* f = std::fopen(path.c_str(), "wb");
    if (f == nullptr) {
      state.SkipWithError("cannot write the temporary log");
      return;
    }
    std::fwrite(HourText().data(), 1, HourText().size(), f);
    std::fclose(f);
  }
  std::size_t rows = 0;
  for (auto _ : state) {
    const RigLog log = ReadRigLog(path);
    rows = log.size();
    benchmark::DoNotOptimize(log.duty.data());
  }
  std::remove(path.c_str());
  SetCounters(state, rows, HourText().size());
}
BENCHMARK(BM_RigLogReadHourFile)->Unit(benchmark::kMillisecond)->Iterations(3);

void BM_RigLogFormatHour(benchmark::State& state) {
  const RigLog log = Hour();
  std::size_t bytes = 0;
  for (auto _ : state) {
    const std::string text = FormatRigLog(log);
    bytes = text.size();
    benchmark::DoNotOptimize(text.data());
  }
  SetCounters(state, log.size(), bytes);
}
BENCHMARK(BM_RigLogFormatHour)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace
}  // namespace obsverify
