#include "studies/distributed_for.h"

#include <atomic>
#include <chrono>
#include <exception>
#include <mutex>

namespace obsverify {
namespace {

JobExchange* g_exchange = nullptr;
// Rounds in progress (a job of a round may start a loop of its own: that one stays local).
std::atomic<int> g_rounds{0};

struct RoundScope {
  RoundScope() { ++g_rounds; }
  ~RoundScope() { --g_rounds; }
  RoundScope(const RoundScope&) = delete;
  RoundScope& operator=(const RoundScope&) = delete;
};

// Jobs rank, rank + size, rank + 2 size, ... below n.
long JobsOf(long n, int rank, int size) { return rank < n ? (n - rank + size - 1) / size : 0; }

}  // namespace

void InstallJobExchange(JobExchange* exchange) { g_exchange = exchange; }

JobExchange* ActiveJobExchange() { return g_rounds.load() > 0 ? nullptr : g_exchange; }

bool WritesOutput() { return g_exchange == nullptr || g_exchange->rank() == 0; }

std::vector<std::string> DistributeJobs(JobExchange& exchange, long n, int threads,
                                        const std::function<void(long, ByteWriter&)>& encode) {
  const int rank = exchange.rank(), size = exchange.size();
  const long mine = JobsOf(n, rank, size);
  std::vector<std::string> local(static_cast<std::size_t>(mine));
  std::mutex failure_mutex;
  long failed_job = -1;
  std::string failure;
  const auto start = std::chrono::steady_clock::now();
  {
    RoundScope round;
    ParallelFor(mine, threads, [&](long k) {
      const long i = rank + k * size;
      try {
        ByteWriter w;
        encode(i, w);
        local[k] = w.Take();
      } catch (const std::exception& e) {
        // The first failing job by index: the same message whatever the thread timing.
        std::lock_guard lock(failure_mutex);
        if (failed_job < 0 || i < failed_job) {
          failed_job = i;
          failure = e.what();
        }
      } catch (...) {
        std::lock_guard lock(failure_mutex);
        if (failed_job < 0 || i < failed_job) {
          failed_job = i;
          failure = "a job threw an exception that is not a std::exception";
        }
      }
    });
  }
  RankShare share;
  share.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (failed_job >= 0) {
    share.ok = false;
    share.message = failure;
  } else {
    ByteWriter w;
    for (const std::string& s : local) w.Str(s);
    share.bytes = w.Take();
  }
  local.clear();
  const std::vector<std::string> shares = exchange.Exchange(n, share);
  if (static_cast<int>(shares.size()) != size)
    throw ByteCodecError("distributed loop: " + std::to_string(shares.size()) + " shares for " +
                         std::to_string(size) + " ranks");
  std::vector<std::string> out(static_cast<std::size_t>(n));
  for (int r = 0; r < size; ++r) {
    ByteReader reader(shares[r]);
    for (long k = 0; k < JobsOf(n, r, size); ++k) out[r + k * size] = reader.Str();
    reader.ExpectEnd();
  }
  return out;
}

}  // namespace obsverify
