// The reference samples of a fixed-step grid (models/reference_samples.h), computed once per
// (reference, h, number of steps) and shared by every run on that grid: the members of an
// ensemble, the points of a sweep, a ladder's repeated rungs. The window [t_from, T] does not
// enter: the table covers the whole grid 0..n and a run reads the points it needs.
//
// Thread-safe: concurrent runs asking for the same grid wait for one build; the tables are
// immutable and handed out as shared_ptr, so a run keeps its table alive even after the cache
// dropped it. The cache holds at most budget_bytes of tables (least recently used dropped
// first); a grid whose table alone exceeds the budget is not tabulated (Get() returns null and
// the run evaluates the reference as it goes). Results do not depend on what the cache holds:
// a table is bit-identical to the evaluation it replaces.
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <tuple>

#include "models/reference.h"
#include "models/reference_samples.h"

namespace obsverify {

class ReferenceSampleCache {
 public:
  static constexpr std::size_t kDefaultBudget = std::size_t{256} << 20;

  explicit ReferenceSampleCache(std::size_t budget_bytes = kDefaultBudget)
      : budget_(budget_bytes) {}

  // The process's cache, used by Simulate() (solvers/loop/simulate.cc).
  static ReferenceSampleCache& Shared();

  // When a grid's table is built. A table costs about 1.5 evaluations of the reference to build
  // and a fifth of one to read (bench/throughput_benchmark.cc, ReferenceTable), so it pays only
  // from the second run on the grid: Simulate() asks with kOnSecondRequest, and the first run
  // of a grid evaluates the reference as it goes (the same bits).
  enum class Build { kOnFirstRequest, kOnSecondRequest };

  // The table of kind on t_k = k h, k = 0..n; null where it would exceed the budget, or on the
  // first request of the grid with kOnSecondRequest.
  std::shared_ptr<const ReferenceSamples> Get(ReferenceKind kind, double h, long n,
                                              Build build = Build::kOnFirstRequest);

  // An upper bound of the table's size, known before it is built.
  static std::size_t PredictedBytes(ReferenceKind kind, double h, long n);

  struct Counters {
    long builds = 0, hits = 0, refused = 0;
    long deferred = 0;      // first requests answered null by kOnSecondRequest
    std::size_t bytes = 0;  // held by the cache now
  };
  Counters counters() const;
  void Clear();
  // A new budget (0: no tables; for tests and benchmarks), dropping tables beyond it.
  void SetBudget(std::size_t budget_bytes);

 private:
  using Key = std::tuple<int, std::uint64_t, long>;
  struct Entry {
    std::once_flag once;
    std::shared_ptr<const ReferenceSamples> table;
    std::size_t bytes = 0;
    long requests = 0;
    std::uint64_t last_use = 0;
  };
  void Evict(const Key& keep);

  std::size_t budget_;  // guarded by mu_
  mutable std::mutex mu_;
  std::map<Key, std::shared_ptr<Entry>> entries_;
  std::uint64_t clock_ = 0;
  Counters counters_;
};

// The shared table of an Euler run's grid t_k = k h, k = 0..GridSteps(T, h), as every such run
// asks for it (Simulate() for plain, the lanes): from the grid's second request on
// (Build::kOnSecondRequest), null before that or beyond the budget.
std::shared_ptr<const ReferenceSamples> EulerGridSamples(ReferenceKind kind, double h, double T);

}  // namespace obsverify
