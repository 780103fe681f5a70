// How the ranks of a distributed run share their jobs' results (studies/distributed_for.h).
// The program installs one exchange when it was started by an MPI launcher (cli/mpi_session.h);
// without one, every loop runs on this process's threads exactly as before.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

namespace obsverify {

// One rank's part of a round: the encoded results of its jobs, or why they could not be run.
struct RankShare {
  bool ok = true;
  std::string bytes;    // ok: the results of this rank's jobs, as DistributeJobs lays them out
  std::string message;  // !ok: one line, why
  double seconds = 0;   // how long the share took (the default timeout scales with it)
};

// Thrown on every rank when a round cannot complete: a rank's jobs failed, a rank stopped or
// answered out of step. On the rank that reports (rank 0), what() is the one line to print,
// "rank K: ..."; elsewhere it is empty. Every rank exits with status().
class DistributedStop : public std::runtime_error {
 public:
  DistributedStop(int status, const std::string& what)
      : std::runtime_error(what), status_(status) {}
  int status() const { return status_; }

 private:
  int status_;
};

class JobExchange {
 public:
  virtual ~JobExchange() = default;
  virtual int rank() const = 0;
  virtual int size() const = 0;
  // One round, entered by every rank in the same order: this rank's share of a loop of n jobs
  // goes to rank 0, and every rank gets back the shares of all ranks, indexed by rank (the same
  // bytes on every rank). Throws DistributedStop instead when any rank's share failed.
  virtual std::vector<std::string> Exchange(long n, const RankShare& mine) = 0;
};

// The exchange DistributedFor uses; nullptr (the default): threads only. Not owned; install
// before any work starts, from the main thread.
void InstallJobExchange(JobExchange* exchange);
// The installed exchange, or nullptr inside a distributed job: a loop nested in a job runs on
// the threads of the rank that runs the job.
JobExchange* ActiveJobExchange();

// Whether this process writes the command's output: false on the ranks other than 0 of a
// distributed run. A distributed command that writes files asks this before writing.
bool WritesOutput();

}  // namespace obsverify
