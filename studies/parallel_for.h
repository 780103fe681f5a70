// Runs independent jobs 0..n-1 over a few threads. Each job writes only its own slot of the
// output (by index), and no job reads another's: the results are therefore bit-identical for
// any thread count, including 1.
#pragma once

#include <algorithm>
#include <atomic>
#include <functional>
#include <thread>
#include <vector>

namespace obsverify {

// threads <= 0 means std::thread::hardware_concurrency(). on_done(k) is called (from worker
// threads, serialised by the caller if it needs to be) after each completed job, with the
// number of jobs completed so far; use it for progress only.
inline int ResolveThreads(int threads) {
  if (threads > 0) return threads;
  return std::max(1u, std::thread::hardware_concurrency());
}

inline void ParallelFor(long n, int threads, const std::function<void(long)>& job,
                        const std::function<void(long)>& on_done = {}) {
  const int t = static_cast<int>(std::min<long>(ResolveThreads(threads), std::max(1L, n)));
  std::atomic<long> next{0}, done{0};
  auto worker = [&] {
    for (long i = next++; i < n; i = next++) {
      job(i);
      const long d = ++done;
      if (on_done) on_done(d);
    }
  };
  if (t == 1) {
    worker();
    return;
  }
  std::vector<std::jthread> pool;
  pool.reserve(t - 1);
  for (int i = 1; i < t; ++i) pool.emplace_back(worker);
  worker();
}

}  // namespace obsverify
