#include "cli/mpi_session.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <climits>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <stdexcept>
#include <thread>

#include "cli/cli_util.h"
#include "studies/byte_codec.h"

#if OBSVERIFY_HAVE_MPI
#define OMPI_SKIP_MPICXX 1
#define MPICH_SKIP_MPICXX 1
#include <mpi.h>
#endif

namespace obsverify::cli {

bool DistributesCommand(std::string_view subcommand) {
  // A command joins this list once its loops are DistributedFor (docs/mpi.md §4).
  constexpr std::array<std::string_view, 4> kDistributed = {"study", "verify", "roundoff", "map"};
  return std::find(kDistributed.begin(), kDistributed.end(), subcommand) != kDistributed.end();
}

#if !OBSVERIFY_HAVE_MPI

MpiSession::MpiSession(int*, char***) {}
MpiSession::~MpiSession() = default;
bool MpiSession::Begin(bool) { return true; }
std::vector<std::string> MpiSession::Exchange(long, const RankShare&) {
  throw std::logic_error("MpiSession::Exchange in a build without MPI");
}
int MpiSession::Finish(int status) { return status; }

#else

namespace {

// Messages: rank k -> 0 on kTagUp, 0 -> k on kTagDown. Between two ranks messages of one tag
// arrive in order, and a rank starts round r + 1 only after rank 0 answered round r, so the
// round number in each header is a check, not a routing key.
constexpr int kTagUp = 1, kTagDown = 2;
// Seconds ranks 2, 3, ... wait beyond rank 1 for rank 0's answer.
constexpr double kOtherRanksGrace = 10;
enum class Kind : std::uint64_t { kShare = 1, kFailed, kFinal, kAll, kStop };

// An MPI launcher sets these in every rank's environment: OpenMPI (OMPI_COMM_WORLD_SIZE), any
// PMIx launcher (PMIX_RANK: OpenMPI 5, srun --mpi=pmix) and PMI-1/2 launchers (PMI_RANK,
// PMI_SIZE: MPICH's hydra, srun --mpi=pmi2).
bool StartedByLauncher() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"})
    if (std::getenv(v) != nullptr) return true;
  return false;
}

int EnvRank(const char* name) {
  const char* v = std::getenv(name);
  if (v == nullptr || *v == '\0') return -1;
  char* end = nullptr;
  const long r = std::strtol(v, &end, 10);
  return *end == '\0' && r >= 0 && r <= INT_MAX ? static_cast<int>(r) : -1;
}

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

// Polling with a short sleep rather than a blocking wait: a rank that waits for the others
// takes no core from their threads (ranks often share a machine), and can keep a deadline.
class Poll {
 public:
  void Wait() {
    std::this_thread::sleep_for(std::chrono::microseconds(pause_us_));
    pause_us_ = std::min(pause_us_ * 2, 5000);
  }
  void Reset() { pause_us_ = 50; }

 private:
  int pause_us_ = 50;
};

std::string Header(Kind kind, unsigned long round, long n) {
  ByteWriter w;
  w.Enum(kind);
  w.U64(round);
  w.I64(n);
  return w.Take();
}

struct Message {
  Kind kind{};
  unsigned long round = 0;
  long n = 0;
  std::string body;  // kShare, kFailed, kAll: a string; kFinal, kStop: a status, then a string
  long status = 0;
};

Message Parse(const std::string& bytes) {
  ByteReader r(bytes);
  Message m;
  m.kind = r.Enum<Kind>();
  m.round = r.U64();
  m.n = r.I64();
  if (m.kind == Kind::kFinal || m.kind == Kind::kStop) m.status = r.I64();
  if (m.kind != Kind::kStop) m.body = r.Str();
  r.ExpectEnd();
  return m;
}

std::string Stop(unsigned long round, int status) {
  ByteWriter w;
  w.I64(status);
  return Header(Kind::kStop, round, 0) + w.Take();
}

}  // namespace

MpiSession::MpiSession(int* argc, char*** argv) {
  if (!StartedByLauncher()) return;
  int provided = 0;
  // Only the main thread calls MPI; the worker threads of a rank never do.
  MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided);
  active_ = true;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
  if (const char* t = std::getenv("OBSVERIFY_MPI_TIMEOUT"); t != nullptr) {
    // The command line's number syntax (docs/cli.md §1): no spaces, no hex, no inf.
    const bool number = NumberSyntaxError(t).empty();
    timeout_ = number ? ParseNumber("OBSVERIFY_MPI_TIMEOUT", t) : 0;
    if (!number || !(timeout_ > 0) || timeout_ > 1e9) {
      timeout_error_ =
          std::string("OBSVERIFY_MPI_TIMEOUT = '") + t + "': must be a number of seconds > 0";
      timeout_ = 0;
    }
  }
  fail_rank_ = EnvRank("OBSVERIFY_MPI_TEST_FAIL_RANK");
  hang_rank_ = EnvRank("OBSVERIFY_MPI_TEST_HANG_RANK");
  if (rank_ != 0) {
    // Rank 0 writes the output; this rank's error lines go to rank 0 (Finish).
    std::fflush(stdout);
    const int null = ::open("/dev/null", O_WRONLY);
    if (null >= 0) {
      ::dup2(null, STDOUT_FILENO);
      ::close(null);
    }
    saved_cerr_ = std::cerr.rdbuf(&captured_);
  }
}

MpiSession::~MpiSession() {
  if (saved_cerr_ != nullptr) std::cerr.rdbuf(saved_cerr_);
  if (installed_) InstallJobExchange(nullptr);
}

bool MpiSession::Begin(bool distributed) {
  if (!active_) return true;
  if (!timeout_error_.empty()) throw UsageError(timeout_error_);
  if (distributed) {
    InstallJobExchange(this);
    installed_ = true;
    return true;
  }
  idle_ = rank_ != 0;
  return !idle_;
}

double MpiSession::Timeout(double share_seconds) const {
  // Generous by default: ranks on one machine, or with unequal shares, finish at different
  // times; a share that took long may be followed by a long wait for the slowest rank.
  return timeout_ > 0 ? timeout_ : std::max(600.0, 4 * share_seconds);
}

void MpiSession::Abort(const std::string& line) {
  // Straight to the file descriptor: a rank's std::cerr is captured, and this is its last word.
  const std::string text = "obsverify: error: " + line + "\n";
  [[maybe_unused]] const ssize_t written = ::write(STDERR_FILENO, text.data(), text.size());
  MPI_Abort(MPI_COMM_WORLD, 1);
  std::_Exit(1);
}

std::vector<std::string> MpiSession::CollectFromAll(double seconds, std::string_view waiting_for) {
  std::vector<std::string> got(size_);
  std::vector<int> pending;
  for (int k = 1; k < size_; ++k) pending.push_back(k);
  const auto start = std::chrono::steady_clock::now();
  Poll poll;
  while (!pending.empty()) {
    bool any = false;
    for (auto it = pending.begin(); it != pending.end();) {
      int flag = 0;
      MPI_Status st;
      MPI_Iprobe(*it, kTagUp, MPI_COMM_WORLD, &flag, &st);
      if (!flag) {
        ++it;
        continue;
      }
      int count = 0;
      MPI_Get_count(&st, MPI_BYTE, &count);
      got[*it].resize(static_cast<std::size_t>(count));
      MPI_Recv(got[*it].data(), count, MPI_BYTE, *it, kTagUp, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      it = pending.erase(it);
      any = true;
    }
    if (any) {
      poll.Reset();
      continue;
    }
    if (Seconds(start) > seconds)
      Abort("rank " + std::to_string(pending.front()) + ": sent no " + std::string(waiting_for) +
            " within " + fmt::format("{:g}", seconds) +
            " s (OBSVERIFY_MPI_TIMEOUT); stopping every rank");
    poll.Wait();
  }
  return got;
}

void MpiSession::SendToAll(const std::string& bytes, double seconds) {
  if (bytes.size() > static_cast<std::size_t>(INT_MAX))
    Abort("rank 0: the results of one loop exceed 2 GiB, more than one MPI message holds");
  std::vector<MPI_Request> requests(size_ - 1);
  for (int k = 1; k < size_; ++k)
    MPI_Isend(bytes.data(), static_cast<int>(bytes.size()), MPI_BYTE, k, kTagDown, MPI_COMM_WORLD,
              &requests[k - 1]);
  const auto start = std::chrono::steady_clock::now();
  Poll poll;
  for (;;) {
    int done = 0;
    MPI_Testall(static_cast<int>(requests.size()), requests.data(), &done, MPI_STATUSES_IGNORE);
    if (done) return;
    if (seconds >= 0 && Seconds(start) > seconds) {
      int k = 1;
      for (; k < size_; ++k) {
        int flag = 0;
        MPI_Test(&requests[k - 1], &flag, MPI_STATUS_IGNORE);
        if (!flag) break;
      }
      Abort("rank " + std::to_string(k) + ": took no answer from rank 0 within " +
            fmt::format("{:g}", seconds) + " s (OBSVERIFY_MPI_TIMEOUT); stopping every rank");
    }
    poll.Wait();
  }
}

std::string MpiSession::SendAndAwait(const std::string& bytes, double seconds) {
  if (bytes.size() > static_cast<std::size_t>(INT_MAX))
    Abort("rank " + std::to_string(rank_) +
          ": the results of its share exceed 2 GiB, more than one MPI message holds");
  MPI_Request request;
  MPI_Isend(bytes.data(), static_cast<int>(bytes.size()), MPI_BYTE, 0, kTagUp, MPI_COMM_WORLD,
            &request);
  bool sent = false;
  std::string answer;
  bool answered = false;
  // Every rank waits for rank 0 alike: rank 1 alone reports a silent rank 0, the others give it
  // time to (their MPI_Abort would add a line each).
  if (seconds >= 0 && rank_ > 1) seconds += kOtherRanksGrace;
  const auto start = std::chrono::steady_clock::now();
  Poll poll;
  while (!(sent && answered)) {
    bool any = false;
    if (!sent) {
      int flag = 0;
      MPI_Test(&request, &flag, MPI_STATUS_IGNORE);
      sent = any = flag != 0;
    }
    if (!answered) {
      int flag = 0;
      MPI_Status st;
      MPI_Iprobe(0, kTagDown, MPI_COMM_WORLD, &flag, &st);
      if (flag) {
        int count = 0;
        MPI_Get_count(&st, MPI_BYTE, &count);
        answer.resize(static_cast<std::size_t>(count));
        MPI_Recv(answer.data(), count, MPI_BYTE, 0, kTagDown, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
        answered = any = true;
      }
    }
    if (any) {
      poll.Reset();
      continue;
    }
    if (seconds >= 0 && Seconds(start) > seconds)
      Abort("rank " + std::to_string(rank_) + ": no answer from rank 0 within " +
            fmt::format("{:g}", seconds) + " s (OBSVERIFY_MPI_TIMEOUT); stopping every rank");
    poll.Wait();
  }
  return answer;
}

std::vector<std::string> MpiSession::Exchange(long n, const RankShare& mine) {
  ++round_;
  if (hang_rank_ == rank_)
    for (;;) std::this_thread::sleep_for(std::chrono::seconds(1));  // until MPI_Abort ends it
  RankShare share = mine;
  if (fail_rank_ == rank_) {
    share.ok = false;
    share.message = "failed on purpose (test hook OBSVERIFY_MPI_TEST_FAIL_RANK)";
  }
  const double limit = Timeout(share.seconds);
  if (rank_ != 0) {
    ByteWriter w;
    w.Str(share.ok ? share.bytes : share.message);
    const Message answer = Parse(SendAndAwait(
        Header(share.ok ? Kind::kShare : Kind::kFailed, round_, n) + w.Take(), 2 * limit));
    if (answer.kind == Kind::kStop) {
      stopped_ = true;
      throw DistributedStop(static_cast<int>(answer.status), "");
    }
    if (answer.kind != Kind::kAll || answer.round != round_ || answer.n != n)
      Abort("rank " + std::to_string(rank_) + ": rank 0 answered out of step");
    std::vector<std::string> shares(size_);
    ByteReader r(answer.body);
    for (std::string& s : shares) s = r.Str();
    r.ExpectEnd();
    return shares;
  }
  // Rank 0: every other rank's share (or why it has none), then the first failure by rank.
  std::vector<std::string> shares(size_);
  std::string failure;
  int status = 1;
  if (!share.ok) failure = "rank 0: " + share.message;
  shares[0] = share.bytes;
  std::vector<std::string> got;
  if (size_ > 1) got = CollectFromAll(limit, "results");
  for (int k = 1; k < size_; ++k) {
    const Message m = Parse(got[k]);
    std::string why;
    int why_status = 1;
    if (m.kind == Kind::kFailed) {
      why = m.body;
    } else if (m.kind == Kind::kFinal) {
      why = m.status != 0 ? m.body
                          : "ended before the distributed work was done (do all ranks read "
                            "the same inputs?)";
      if (m.status != 0) why_status = static_cast<int>(m.status);
    } else if (m.kind != Kind::kShare || m.round != round_ || m.n != n) {
      why = "out of step with rank 0 (" + std::to_string(m.n) + " jobs where rank 0 has " +
            std::to_string(n) +
            "): do all ranks run the same build on the same kind of CPU with the same inputs?";
    } else {
      shares[k] = m.body;
    }
    if (failure.empty() && !why.empty()) {
      failure = "rank " + std::to_string(k) + ": " + why;
      status = why_status;
    }
  }
  if (!failure.empty()) {
    if (size_ > 1) SendToAll(Stop(round_, status), limit);
    stopped_ = true;
    throw DistributedStop(status, failure);
  }
  if (size_ > 1) {
    ByteWriter all;
    for (const std::string& s : shares) all.Str(s);
    ByteWriter body;
    body.Str(all.bytes());
    SendToAll(Header(Kind::kAll, round_, n) + body.Take(), limit);
  }
  return shares;
}

std::string MpiSession::LastErrorLine() const {
  std::string text = captured_.str();
  while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
  const auto nl = text.rfind('\n');
  if (nl != std::string::npos) text = text.substr(nl + 1);
  for (std::string_view prefix : {"obsverify: error: ", "obsverify: "})
    if (text.starts_with(prefix)) return text.substr(prefix.size());
  return text.empty() ? "failed without a message" : text;
}

int MpiSession::Finish(int status) {
  if (!active_) return status;
  if (installed_) {
    InstallJobExchange(nullptr);
    installed_ = false;
  }
  int final_status = status;
  if (!stopped_ && size_ > 1) {
    ++round_;
    const double limit = timeout_ > 0 ? timeout_ : 600;
    if (rank_ != 0) {
      ByteWriter w;
      w.I64(status);
      w.Str(status != 0 ? LastErrorLine() : "");
      const Message answer =
          Parse(SendAndAwait(Header(Kind::kFinal, round_, 0) + w.Take(), idle_ ? -1 : 2 * limit));
      final_status = static_cast<int>(answer.status);
    } else {
      const std::vector<std::string> got = CollectFromAll(limit, "exit status");
      for (int k = 1; k < size_ && final_status == 0; ++k) {
        const Message m = Parse(got[k]);
        std::string why;
        if (m.kind == Kind::kFinal && m.status != 0) {
          why = m.body;
          final_status = static_cast<int>(m.status);
        } else if (m.kind != Kind::kFinal) {
          why =
              "was still in distributed work when rank 0 had finished (do all ranks read the "
              "same inputs?)";
          final_status = 1;
        }
        if (!why.empty()) std::cerr << "obsverify: error: rank " << k << ": " << why << '\n';
      }
      SendToAll(Stop(round_, final_status), limit);
    }
  }
  std::fflush(stdout);
  MPI_Finalize();
  active_ = false;
  return final_status;
}

#endif

}  // namespace obsverify::cli
