// Segments of constant level in a measured (noisy) duty signal: the change-point rule of
// docs/model.md §5.1, used by identification's Phase A (replay/identification.h).
//
// A rig driver logs the duty it measured, not the level it commanded: each level of a staircase
// arrives as level + noise. With u_k the samples and Δ_k = u_{k+1} - u_k:
//
//   noise:     σ̂ = 1.4826 · median_k |Δ_k - median Δ| / √2
//              (the MAD of the first differences, scaled to a standard deviation; Δ_k of white
//              noise has variance 2σ², and the rare steps of a staircase are outliers that the
//              median ignores, so σ̂ = 0 exactly on a noise-free staircase);
//   tolerance: τ = k σ̂,  k = kLevelThresholdSigmas;
//   rule:      a segment's running mean m_n = m_{n-1} + (u - m_{n-1}) / n. A new segment starts at
//              sample j when u_j and u_{j+1} both lie more than τ from m on the same side (u_j
//              alone when j is the last sample); otherwise u_j joins the segment.
//
// The second sample of the confirmation makes a lone outlier harmless: two independent samples
// beyond 5σ on one side happen with probability ~1e-13 per sample. A step is found at its first
// sample provided the levels differ by more than τ plus the noise (a staircase's levels are
// ~0.1 apart, τ ~ 0.01 at σ = 0.002). With τ = 0 the rule is exact equality: the maximal runs
// of identical samples, as a noise-free staircase holds its value.
#pragma once

#include <cstddef>
#include <vector>

namespace obsverify {

// k of τ = k σ̂ (see above).
inline constexpr double kLevelThresholdSigmas = 5;

struct LevelSegment {
  std::size_t begin = 0, end = 0;  // samples [begin, end)
  double mean = 0;                 // running mean over the segment (the level itself when exact)
};

// σ̂ from the samples [first, last) (0 when there are fewer than 2).
double DifferenceNoiseSigma(const std::vector<double>& u, std::size_t first, std::size_t last);

// The segments of [first, last) under tolerance tau >= 0, in order and covering the range.
std::vector<LevelSegment> LevelSegments(const std::vector<double>& u, std::size_t first,
                                        std::size_t last, double tau);

// Where a staircase gives way to a changing input (identification's Phase B): the first segment
// shorter than min_len samples, after a lead-in. The lead-in is the leading short segments at
// rest, |mean| <= tau (0 exactly when tau = 0), spanning fewer than min_len samples in all: the
// first sample of a driver whose first command is applied one sample late. segments.size() when
// there is no such segment.
std::size_t FirstShortAfterLeadIn(const std::vector<LevelSegment>& segments, std::size_t min_len,
                                  double tau);

}  // namespace obsverify
