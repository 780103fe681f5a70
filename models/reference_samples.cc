#include "models/reference_samples.h"

#include <bit>
#include <cmath>

#include "models/reference.h"

namespace obsverify {

std::optional<ReferenceSamples> ReferenceSamples::Build(const Reference& reference, double h,
                                                        long n) {
  if (!(h > 0) || n < 0) return std::nullopt;
  // A sample of the form (kTailXd, +-0, +-0) (xd compared bit for bit) is held as its two sign
  // bits; a zero of either sign is one of two values, so the sign bit is the whole of it. The
  // head ends after the last sample of another form: such a sample turns the bits pending
  // before it back into full samples.
  auto in_tail_form = [](const ReferenceSample& r) {
    return std::bit_cast<std::uint64_t>(r.xd) == std::bit_cast<std::uint64_t>(kTailXd) &&
           r.xd_dot == 0.0 && r.xd_ddot == 0.0;
  };
  // Reserved up front, so the number of allocations does not depend on n (the paper's head
  // ends by kPaperExpZero; tests/solver_allocation_test.cc).
  const long points = n + 1;
  const double full_bound = std::ceil(reference_internal::kPaperExpZero / h) + 2.0;
  std::vector<ReferenceSample> head;
  head.reserve(static_cast<std::size_t>(reference.kind() == ReferenceKind::kPaper &&
                                                full_bound < static_cast<double>(points)
                                            ? static_cast<long>(full_bound)
                                            : points));
  std::vector<std::uint64_t> signs;
  signs.reserve(static_cast<std::size_t>((2 * points + 63) / 64));
  long pending = 0;
  auto bit = [&](long i) { return (signs[static_cast<std::size_t>(i >> 6)] >> (i & 63)) & 1; };
  for (long k = 0; k <= n; ++k) {
    const ReferenceSample r = reference.Evaluate(static_cast<double>(k) * h);
    if (in_tail_form(r)) {
      const long i = 2 * pending;
      if ((i >> 6) >= static_cast<long>(signs.size())) signs.push_back(0);
      signs.back() |= (static_cast<std::uint64_t>(std::signbit(r.xd_dot)) << (i & 63)) |
                      (static_cast<std::uint64_t>(std::signbit(r.xd_ddot)) << ((i & 63) + 1));
      ++pending;
      continue;
    }
    for (long j = 0; j < pending; ++j) {
      head.push_back({kTailXd, bit(2 * j) ? -0.0 : 0.0, bit(2 * j + 1) ? -0.0 : 0.0});
    }
    pending = 0;
    signs.clear();
    head.push_back(r);
  }
  head.shrink_to_fit();
  signs.shrink_to_fit();
  return ReferenceSamples(h, n, std::move(head), std::move(signs));
}

}  // namespace obsverify
