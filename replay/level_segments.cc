#include "replay/level_segments.h"

#include <algorithm>
#include <cmath>

namespace obsverify {
namespace {

// The median of v (reordered), the upper one of the middle two for an even count: a
// deterministic order statistic.
double Median(std::vector<double>& v) {
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

}  // namespace

double DifferenceNoiseSigma(const std::vector<double>& u, std::size_t first, std::size_t last) {
  if (last <= first + 1) return 0;
  std::vector<double> d;
  d.reserve(last - first - 1);
  for (std::size_t k = first; k + 1 < last; ++k) d.push_back(u[k + 1] - u[k]);
  const double center = Median(d);
  for (double& x : d) x = std::abs(x - center);
  // 1.4826 = 1 / Phi^-1(3/4): MAD to standard deviation for a normal distribution.
  return 1.4826 * Median(d) / std::sqrt(2.0);
}

std::vector<LevelSegment> LevelSegments(const std::vector<double>& u, std::size_t first,
                                        std::size_t last, double tau) {
  std::vector<LevelSegment> out;
  if (last <= first) return out;
  // The side of m that x lies on beyond tau: +1, -1, or 0 inside the band.
  auto side = [tau](double x, double m) { return x - m > tau ? 1 : (m - x > tau ? -1 : 0); };
  LevelSegment s{first, first + 1, u[first]};
  for (std::size_t j = first + 1; j < last; ++j) {
    const int sj = side(u[j], s.mean);
    const bool change = sj != 0 && (j + 1 == last || side(u[j + 1], s.mean) == sj);
    if (change) {
      out.push_back(s);
      s = {j, j + 1, u[j]};
      continue;
    }
    s.end = j + 1;
    // Welford's update: exact (m stays u) while the samples equal the mean.
    s.mean += (u[j] - s.mean) / static_cast<double>(s.end - s.begin);
  }
  out.push_back(s);
  return out;
}

std::size_t FirstShortAfterLeadIn(const std::vector<LevelSegment>& segments, std::size_t min_len,
                                  double tau) {
  const std::size_t n = segments.size();
  auto length = [&](std::size_t i) { return segments[i].end - segments[i].begin; };
  std::size_t i = 0, lead_in = 0;
  for (; i < n && length(i) < min_len && std::abs(segments[i].mean) <= tau; ++i)
    lead_in += length(i);
  if (lead_in >= min_len) i = 0;  // not a lead-in: a long stretch at rest is input like any other
  for (; i < n; ++i)
    if (length(i) < min_len) return i;
  return n;
}

}  // namespace obsverify
