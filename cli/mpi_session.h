// The MPI side of a run (docs/mpi.md). Started by an MPI launcher (mpirun, mpiexec, srun with
// PMIx), the program initialises MPI and becomes one rank: the distributed commands (study,
// verify, roundoff, map) deal their jobs over the ranks (studies/distributed_for.h) and every
// other command runs on rank 0 alone. Rank 0 writes everything; the other ranks write nothing
// (their stdout goes to /dev/null, their error lines go to rank 0) and exit with rank 0's status.
// Started any other way, or built without MPI, MPI is never initialised and nothing changes.
#pragma once

#include <sstream>
#include <streambuf>
#include <string>
#include <string_view>
#include <vector>

#include "studies/job_exchange.h"

namespace obsverify::cli {

// The subcommands whose work is dealt over the ranks.
bool DistributesCommand(std::string_view subcommand);

class MpiSession final : public JobExchange {
 public:
  // Initialises MPI only when an MPI launcher started the process (its environment says so).
  MpiSession(int* argc, char*** argv);
  ~MpiSession() override;
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;

  bool active() const { return active_; }
  int rank() const override { return rank_; }
  int size() const override { return size_; }

  // After the command line is parsed: a distributed command installs this session as the job
  // exchange; any other runs on rank 0 alone. Returns whether this rank runs the command.
  // Throws UsageError for a malformed OBSVERIFY_MPI_TIMEOUT.
  bool Begin(bool distributed);
  std::vector<std::string> Exchange(long n, const RankShare& mine) override;
  // The end of main with this rank's exit status: rank 0 hears every rank's status (and reports
  // the first failure of another rank when it succeeded itself) and tells them its own; every
  // rank returns that final status.
  int Finish(int status);

 private:
  // Rank 0: one message from each other rank, by rank (index 0 empty); a rank that sends none
  // within `seconds` is reported and the job aborted.
  std::vector<std::string> CollectFromAll(double seconds, std::string_view waiting_for);
  void SendToAll(const std::string& bytes, double seconds);
  // Ranks other than 0: sends `bytes` to rank 0 and returns its answer (seconds < 0: no limit).
  std::string SendAndAwait(const std::string& bytes, double seconds);
  [[noreturn]] void Abort(const std::string& line);
  double Timeout(double share_seconds) const;
  std::string LastErrorLine() const;

  bool active_ = false, installed_ = false, idle_ = false, stopped_ = false;
  int rank_ = 0, size_ = 1;
  unsigned long round_ = 0;
  double timeout_ = 0;  // OBSVERIFY_MPI_TIMEOUT, s; 0: scaled default
  std::string timeout_error_;
  int fail_rank_ = -1, hang_rank_ = -1;  // test hooks (docs/mpi.md §5)
  std::stringbuf captured_;              // std::cerr of a rank other than 0
  std::streambuf* saved_cerr_ = nullptr;
};

}  // namespace obsverify::cli
