// Runs independent jobs 0..n-1 over a few threads. Each job writes only its own slot of the
// output (by index), and no job reads another's: the results are therefore bit-identical for
// any thread count, including 1.
#pragma once

#include <algorithm>
#include <atomic>
#include <functional>
#include <stdexcept>
#include <thread>
#include <vector>

namespace obsverify {

// Thrown by ParallelFor when its `stop` flag was set before every job had started: the caller
// asked to cancel (Ctrl-C in the Python module). The jobs that ran are complete, the others
// never started, and no worker is left running.
class Cancelled : public std::runtime_error {
 public:
  Cancelled() : std::runtime_error("cancelled") {}
};

// threads <= 0 means std::thread::hardware_concurrency().
inline int ResolveThreads(int threads) {
  if (threads > 0) return threads;
  return std::max(1u, std::thread::hardware_concurrency());
}

// on_done(k) is called (from worker threads, serialised by the caller if it needs to be) after
// each completed job, with the number of jobs completed so far; use it for progress only.
// `stop`, when given, is read before each job: once it is true no job starts, the running ones
// finish, and ParallelFor throws Cancelled if any job was left. It changes no job's result.
inline void ParallelFor(long n, int threads, const std::function<void(long)>& job,
                        const std::function<void(long)>& on_done = {},
                        const std::atomic<bool>* stop = nullptr) {
  const int t = static_cast<int>(std::min<long>(ResolveThreads(threads), std::max(1L, n)));
  std::atomic<long> next{0}, done{0};
  auto worker = [&] {
    while (stop == nullptr || !stop->load(std::memory_order_relaxed)) {
      const long i = next++;
      if (i >= n) return;
      job(i);
      const long d = ++done;
      if (on_done) on_done(d);
    }
  };
  if (t == 1) {
    worker();
  } else {
    std::vector<std::jthread> pool;
    pool.reserve(t - 1);
    for (int i = 1; i < t; ++i) pool.emplace_back(worker);
    worker();
  }  // the pool has joined
  if (done.load() < n) throw Cancelled();
}

}  // namespace obsverify
