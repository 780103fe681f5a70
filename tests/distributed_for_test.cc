// The distributed loop (studies/distributed_for.h) and its byte codecs, without MPI: ranks are
// threads of this process joined by an in-memory exchange, so the dealing of jobs, the
// assembly of the shares and the failure path are tested wherever the suite runs.
#include "studies/distributed_for.h"

#include <gtest/gtest.h>

#include <atomic>
#include <bit>
#include <cmath>
#include <condition_variable>
#include <limits>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "studies/result_codec.h"

namespace obsverify {
namespace {

// Rank r deposits its share; the last to arrive hands every rank the shares of all.
class Hub {
 public:
  explicit Hub(int size) : size_(size), deposits_(size) {}
  int size() const { return size_; }

  std::vector<std::string> Exchange(int rank, long n, const RankShare& share) {
    std::unique_lock lock(mutex_);
    deposits_[rank] = share;
    ns_.push_back(n);
    if (++arrived_ == size_) {
      failure_.clear();
      shares_.assign(size_, "");
      for (int r = 0; r < size_; ++r) {
        if (!deposits_[r].ok && failure_.empty())
          failure_ = "rank " + std::to_string(r) + ": " + deposits_[r].message;
        shares_[r] = deposits_[r].bytes;
      }
      for (long m : ns_)
        if (m != n && failure_.empty()) failure_ = "job counts differ";
      ns_.clear();
      arrived_ = 0;
      ++generation_;
      done_.notify_all();
    } else {
      const long generation = generation_;
      done_.wait(lock, [&] { return generation_ != generation; });
    }
    if (!failure_.empty()) throw DistributedStop(1, rank == 0 ? failure_ : "");
    return shares_;
  }

 private:
  const int size_;
  std::mutex mutex_;
  std::condition_variable done_;
  std::vector<RankShare> deposits_;
  std::vector<long> ns_;
  std::vector<std::string> shares_;
  std::string failure_;
  int arrived_ = 0;
  long generation_ = 0;
};

class FakeExchange : public JobExchange {
 public:
  FakeExchange(Hub* hub, int rank) : hub_(hub), rank_(rank) {}
  int rank() const override { return rank_; }
  int size() const override { return hub_->size(); }
  std::vector<std::string> Exchange(long n, const RankShare& mine) override {
    ++rounds_;
    return hub_->Exchange(rank_, n, mine);
  }
  int rounds() const { return rounds_; }

 private:
  Hub* hub_;
  int rank_;
  int rounds_ = 0;
};

std::uint64_t Bits(double v) { return std::bit_cast<std::uint64_t>(v); }

// A result whose every field depends on i, with the doubles that a careless codec loses.
SimulationResult Synthetic(long i) {
  SimulationResult r;
  r.status = static_cast<SimulationStatus>(i % 4);
  r.message = "job " + std::to_string(i) + std::string(1, '\0') + "tail";
  r.note = i % 3 == 0 ? "" : "sta-implicit \xce\xbd";
  r.t_end = std::sin(static_cast<double>(i)) * 1e-310;  // subnormal
  r.diverged_at = std::bit_cast<double>(0x7ff8000000000000ull | static_cast<std::uint64_t>(i));
  r.metrics = {-0.0, std::numeric_limits<double>::infinity(), 1.0 / 3.0 + i};
  r.path.eo_sup = std::nextafter(1.0, 2.0) * i;
  r.path.e2_sup = -std::numeric_limits<double>::infinity();
  r.path.u_tv = std::numeric_limits<double>::denorm_min();
  r.path.on_invariant = i % 2 == 1;
  r.path.started_on_invariant = i % 3 == 1;
  r.path.departed_at = 1e-3 * static_cast<double>(i) + 0x1p-40;
  r.path.eo_departed_at = std::bit_cast<double>(0x7ff8000000000000ull | (0x100ull + i));
  r.path.time_off_invariant = -0.0;
  r.stats = {i, 2 * i, -i, 7, 1L << 40, -1};
  return r;
}

std::string Bytes(const SimulationResult& r) {
  ByteWriter w;
  Encode(w, r);
  return w.Take();
}

void ExpectSameBits(const SimulationResult& a, const SimulationResult& b) {
  EXPECT_EQ(a.status, b.status);
  EXPECT_EQ(a.message, b.message);
  EXPECT_EQ(a.note, b.note);
  for (auto [x, y] : std::initializer_list<std::pair<double, double>>{
           {a.t_end, b.t_end},
           {a.diverged_at, b.diverged_at},
           {a.metrics.ise, b.metrics.ise},
           {a.metrics.itae, b.metrics.itae},
           {a.metrics.isc, b.metrics.isc},
           {a.path.eo_sup, b.path.eo_sup},
           {a.path.e2_sup, b.path.e2_sup},
           {a.path.u_tv, b.path.u_tv},
           {a.path.departed_at, b.path.departed_at},
           {a.path.eo_departed_at, b.path.eo_departed_at},
           {a.path.time_off_invariant, b.path.time_off_invariant}})
    EXPECT_EQ(Bits(x), Bits(y));
  EXPECT_EQ(a.path.on_invariant, b.path.on_invariant);
  EXPECT_EQ(a.path.started_on_invariant, b.path.started_on_invariant);
  EXPECT_EQ(a.stats.steps, b.stats.steps);
  EXPECT_EQ(a.stats.rhs_evals, b.stats.rhs_evals);
  EXPECT_EQ(a.stats.rejected_steps, b.stats.rejected_steps);
  EXPECT_EQ(a.stats.roots, b.stats.roots);
  EXPECT_EQ(a.stats.sliding_intervals, b.stats.sliding_intervals);
  EXPECT_EQ(a.stats.jac_evals, b.stats.jac_evals);
}

TEST(ResultCodec, RoundTripKeepsEveryBit) {
  for (long i = 0; i < 9; ++i) {
    const SimulationResult a = Synthetic(i);
    const std::string bytes = Bytes(a);
    ByteReader r(bytes);
    SimulationResult b;
    Decode(r, &b);
    EXPECT_TRUE(r.AtEnd());
    ExpectSameBits(a, b);
  }
}

TEST(ResultCodec, ShortOrMalformedBytesAreRefused) {
  const std::string bytes = Bytes(Synthetic(5));
  for (std::size_t cut : {std::size_t{0}, std::size_t{3}, bytes.size() / 2, bytes.size() - 1}) {
    ByteReader r(std::string_view(bytes).substr(0, cut));
    SimulationResult b;
    EXPECT_THROW(Decode(r, &b), ByteCodecError) << cut;
  }
  const std::string longer = bytes + "x";
  ByteReader r(longer);
  SimulationResult b;
  Decode(r, &b);
  EXPECT_THROW(r.ExpectEnd(), ByteCodecError);
  ByteWriter w;
  w.I64(9);  // no such status
  ByteReader bad(w.bytes());
  EXPECT_THROW(Decode(bad, &b), ByteCodecError);
}

TEST(ResultCodec, ContainersAndFieldCount) {
  ByteWriter w;
  const std::vector<double> v{1.5, -0.0, std::nan("")};
  const std::optional<long> none, some = 42;
  Encode(w, v);
  Encode(w, none);
  Encode(w, some);
  ByteReader r(w.bytes());
  std::vector<double> v2;
  std::optional<long> a = 3, b;
  Decode(r, &v2);
  Decode(r, &a);
  Decode(r, &b);
  r.ExpectEnd();
  ASSERT_EQ(v2.size(), 3u);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(Bits(v[i]), Bits(v2[i]));
  EXPECT_FALSE(a.has_value());
  EXPECT_EQ(b, 42);
  struct Three {
    double a;
    std::string b;
    bool c;
  };
  static_assert(AggregateFieldCount<Three>() == 3);
  static_assert(AggregateFieldCount<SimulationResult>() == 8);
}

// Runs DistributedFor on `size` simulated ranks; returns each rank's results.
std::vector<std::vector<SimulationResult>> RunRanks(int size, long n, int threads,
                                                    std::vector<std::string>* stops = nullptr,
                                                    long fail_from = -1, int fail_rank = -1) {
  Hub hub(size);
  std::vector<std::vector<SimulationResult>> out(size);
  if (stops) stops->assign(size, "-");
  std::vector<std::thread> ranks;
  for (int r = 0; r < size; ++r) {
    ranks.emplace_back([&, r] {
      FakeExchange ex(&hub, r);
      try {
        DistributedFor(&ex, n, threads, out[r], [&](long i) {
          if (r == fail_rank && i >= fail_from)
            throw std::runtime_error("bad job " + std::to_string(i));
          return Synthetic(i);
        });
      } catch (const DistributedStop& e) {
        if (stops) (*stops)[r] = e.what();
      }
    });
  }
  for (std::thread& t : ranks) t.join();
  return out;
}

TEST(DistributedFor, EveryRankCountAndThreadCountGivesTheThreadedResults) {
  for (long n : {0L, 1L, 2L, 5L, 13L}) {
    std::vector<SimulationResult> threaded;
    DistributedFor(nullptr, n, 2, threaded, Synthetic);
    ASSERT_EQ(threaded.size(), static_cast<std::size_t>(n));
    for (int size : {1, 2, 3, 4, 7})
      for (int threads : {1, 2}) {
        const auto got = RunRanks(size, n, threads);
        for (int r = 0; r < size; ++r) {
          ASSERT_EQ(got[r].size(), static_cast<std::size_t>(n));
          for (long i = 0; i < n; ++i) {
            SCOPED_TRACE(testing::Message()
                         << "n " << n << " ranks " << size << " rank " << r << " job " << i);
            EXPECT_EQ(Bytes(got[r][i]), Bytes(threaded[i]));
            ExpectSameBits(got[r][i], threaded[i]);
          }
        }
      }
  }
}

TEST(ParallelFor, AStopFlagEndsTheLoopBetweenJobs) {
  // One thread: job 3 raises the flag, so job 4 never starts and the loop says so.
  std::atomic<bool> stop{false};
  std::vector<int> ran(10, 0);
  EXPECT_THROW(ParallelFor(
                   10, 1,
                   [&](long i) {
                     ran[i] = 1;
                     if (i == 3) stop = true;
                   },
                   {}, &stop),
               Cancelled);
  EXPECT_EQ(ran, (std::vector<int>{1, 1, 1, 1, 0, 0, 0, 0, 0, 0}));
  // Threads: the running jobs finish, no new one starts.
  stop = false;
  std::atomic<long> count{0};
  EXPECT_THROW(ParallelFor(
                   1000, 4,
                   [&](long i) {
                     ++count;
                     if (i == 5) stop = true;
                   },
                   {}, &stop),
               Cancelled);
  EXPECT_LT(count.load(), 1000);
  // A flag that stays down changes nothing: every job, the threaded loop's results.
  stop = false;
  std::vector<SimulationResult> plain, watched;
  DistributedFor(nullptr, 13, 2, plain, Synthetic);
  DistributedFor(nullptr, 13, 2, watched, Synthetic, {}, &stop);
  ASSERT_EQ(watched.size(), plain.size());
  for (std::size_t i = 0; i < plain.size(); ++i) ExpectSameBits(watched[i], plain[i]);
  // Raised after the last job, it is no cancellation: nothing was left.
  EXPECT_NO_THROW(ParallelFor(
      3, 1, [&](long i) { stop = i == 2; }, {}, &stop));
}

TEST(DistributedFor, JobsAreDealtRoundRobin) {
  const int size = 3;
  const long n = 10;
  Hub hub(size);
  std::vector<std::vector<double>> out(size);
  std::vector<std::thread> ranks;
  for (int r = 0; r < size; ++r)
    ranks.emplace_back([&, r] {
      FakeExchange ex(&hub, r);
      DistributedFor(&ex, n, 2, out[r], [&](long) { return static_cast<double>(r); });
    });
  for (std::thread& t : ranks) t.join();
  for (int r = 0; r < size; ++r)
    for (long i = 0; i < n; ++i) EXPECT_EQ(out[r][i], static_cast<double>(i % size));
}

TEST(DistributedFor, AJobThatThrowsStopsEveryRankAndRankZeroNamesIt) {
  std::vector<std::string> stops;
  // Four ranks: rank 1 holds jobs 1, 5, 9, 13; 5 and later throw, and 5 is reported whatever
  // thread finished first.
  RunRanks(4, 16, 2, &stops, 5, 1);
  EXPECT_EQ(stops[0], "rank 1: bad job 5");
  for (int r = 1; r < 4; ++r) EXPECT_EQ(stops[r], "") << r;
}

TEST(DistributedFor, ALoopInsideADistributedJobStaysOnItsRank) {
  Hub hub(1);
  FakeExchange ex(&hub, 0);
  InstallJobExchange(&ex);
  EXPECT_EQ(ActiveJobExchange(), &ex);
  std::vector<double> out;
  DistributedFor(4, 2, out, [](long i) {
    std::vector<double> inner;
    // Nested: no exchange, so no second round from inside a job.
    EXPECT_EQ(ActiveJobExchange(), nullptr);
    DistributedFor(3, 1, inner, [i](long k) { return static_cast<double>(i * 10 + k); });
    return inner[0] + inner[1] + inner[2];
  });
  EXPECT_EQ(ex.rounds(), 1);
  EXPECT_EQ(ActiveJobExchange(), &ex);
  EXPECT_TRUE(WritesOutput());
  InstallJobExchange(nullptr);
  EXPECT_EQ(ActiveJobExchange(), nullptr);
  ASSERT_EQ(out.size(), 4u);
  for (long i = 0; i < 4; ++i) EXPECT_EQ(out[i], 30.0 * i + 3);
}

TEST(DistributedFor, OnlyRankZeroWritesOutput) {
  Hub hub(2);
  FakeExchange zero(&hub, 0), one(&hub, 1);
  InstallJobExchange(&one);
  EXPECT_FALSE(WritesOutput());
  InstallJobExchange(&zero);
  EXPECT_TRUE(WritesOutput());
  InstallJobExchange(nullptr);
  EXPECT_TRUE(WritesOutput());
}

}  // namespace
}  // namespace obsverify
