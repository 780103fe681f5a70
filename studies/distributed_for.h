// ParallelFor (studies/parallel_for.h) over the ranks of an MPI run as well as the threads of
// each rank. Jobs 0..n-1 are dealt round-robin (job i to rank i mod ranks), each rank runs its
// jobs on its threads and encodes each result (studies/byte_codec.h); the bytes of all ranks
// are gathered at rank 0 and sent back to every rank, and every rank decodes all n results
// into out[0..n-1]. Every rank thus holds the same results, bit for bit equal to a threaded
// run's, and goes on through the same code; only rank 0 writes (WritesOutput()).
//
// Without an installed exchange (studies/job_exchange.h: a run not started by mpirun, a build
// without MPI, a loop nested in a distributed job) it is exactly
//   ParallelFor(n, threads, [&](long i) { out[i] = job(i); }, on_done).
//
// T needs Encode(ByteWriter&, const T&) and Decode(ByteReader&, T*), found by argument-
// dependent lookup (studies/result_codec.h has the solvers' result types). A new distributed
// loop (a map's points, say) calls DistributedFor with its point result type and codec, and
// its command joins the distributed ones in cli/main.cc (docs/mpi.md §4).
#pragma once

#include <atomic>
#include <functional>
#include <string>
#include <vector>

#include "studies/byte_codec.h"
#include "studies/job_exchange.h"
#include "studies/parallel_for.h"

namespace obsverify {

// The rank side of DistributedFor without the types: runs this rank's jobs (encode(i, w) for
// each, on `threads` threads), exchanges the shares and returns the bytes of all n jobs, by
// job. A job that throws makes the rank's share a failure with its message; the round then
// throws DistributedStop on every rank.
std::vector<std::string> DistributeJobs(JobExchange& exchange, long n, int threads,
                                        const std::function<void(long, ByteWriter&)>& encode);

// `stop` is ParallelFor's, for a run without an exchange (the ranks of an MPI run are stopped
// by their launcher).
template <class T, class Job>
void DistributedFor(JobExchange* exchange, long n, int threads, std::vector<T>& out, const Job& job,
                    const std::function<void(long)>& on_done = {},
                    const std::atomic<bool>* stop = nullptr) {
  out.resize(static_cast<std::size_t>(n));
  if (exchange == nullptr) {
    ParallelFor(
        n, threads, [&](long i) { out[i] = job(i); }, on_done, stop);
    return;
  }
  const std::vector<std::string> bytes =
      DistributeJobs(*exchange, n, threads, [&](long i, ByteWriter& w) { Encode(w, job(i)); });
  for (long i = 0; i < n; ++i) {
    ByteReader r(bytes[i]);
    Decode(r, &out[i]);
    r.ExpectEnd();
  }
}

// The same with the installed exchange (none: threads only).
template <class T, class Job>
void DistributedFor(long n, int threads, std::vector<T>& out, const Job& job,
                    const std::function<void(long)>& on_done = {},
                    const std::atomic<bool>* stop = nullptr) {
  DistributedFor(ActiveJobExchange(), n, threads, out, job, on_done, stop);
}

}  // namespace obsverify
