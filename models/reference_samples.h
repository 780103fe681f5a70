// A reference evaluated once on a fixed-step grid t_k = k h, k = 0..n, and shared (read-only)
// by every run on that grid: the reference depends on t alone, so the members of an ensemble,
// the points of a sweep and the repeated runs of a study need it only once
// (solvers/loop/reference_sample_cache.h hands the tables out).
//
// Lossless and compact. Every entry is exactly the sample Reference::At() returned at t_k. Where
// a sample is (0.3, +-0, +-0) (the paper's reference once exp(-2t^3) is +0, models/reference.h)
// the two zeros are stored as their sign bits, 2 bits a sample instead of 24 bytes; a zero is
// determined by its sign bit, so nothing is rounded. Before the last sample of another form
// every sample is stored in full.
//
// Find(t) answers only for t bit-identical to the grid's own t_k = double(k) * h (the way every
// fixed-step solver forms its times, solvers/integrators/fixed_step_simulator.h); any other t (a
// stage of a Runge–Kutta step, an adaptive solver's time) is not found and the caller evaluates.
#pragma once

#include <bit>
#include <cmath>
#include <cstdint>
#include <optional>
#include <utility>
#include <vector>

#include "models/reference_sample.h"

namespace obsverify {

class Reference;

class ReferenceSamples {
 public:
  // The value the compact tail stands for (Reference::At's xd where exp(-2t^3) = +0).
  static constexpr double kTailXd = 0.3;

  ReferenceSamples(double h, long n, std::vector<ReferenceSample> head,
                   std::vector<std::uint64_t> tail_signs)
      : h_(h), inv_h_(1.0 / h), n_(n), head_(std::move(head)), tail_signs_(std::move(tail_signs)) {}

  // reference.Evaluate(k h) for k = 0..n; nullopt unless h > 0 and n >= 0.
  static std::optional<ReferenceSamples> Build(const Reference& reference, double h, long n);

  double h() const { return h_; }
  long n() const { return n_; }
  long head_size() const { return static_cast<long>(head_.size()); }
  // Memory held by the table.
  std::size_t Bytes() const {
    return sizeof(*this) + head_.capacity() * sizeof(ReferenceSample) +
           tail_signs_.capacity() * sizeof(std::uint64_t);
  }

  bool Find(double t, ReferenceSample* r) const {
    // k is a guess; the bit comparison is the test (t * (1/h) is within an ulp of k on the grid).
    const double kf = t * inv_h_ + 0.5;
    if (!(kf >= 0.0) || !(kf < static_cast<double>(n_) + 1.0)) return false;
    const long k = static_cast<long>(kf);
    if (std::bit_cast<std::uint64_t>(static_cast<double>(k) * h_) !=
        std::bit_cast<std::uint64_t>(t)) {
      return false;
    }
    const long head = static_cast<long>(head_.size());
    if (k < head) {
      *r = head_[static_cast<std::size_t>(k)];
      return true;
    }
    const long i = 2 * (k - head);
    const std::uint64_t word = tail_signs_[static_cast<std::size_t>(i >> 6)];
    r->xd = kTailXd;
    r->xd_dot = (word >> (i & 63)) & 1 ? -0.0 : 0.0;
    r->xd_ddot = (word >> ((i & 63) + 1)) & 1 ? -0.0 : 0.0;
    return true;
  }

 private:
  double h_, inv_h_;
  long n_;
  std::vector<ReferenceSample> head_;      // k = 0 .. head_size() - 1
  std::vector<std::uint64_t> tail_signs_;  // k >= head_size(): 2 sign bits each
};

}  // namespace obsverify
