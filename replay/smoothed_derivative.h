// Offline smoothed derivatives of a regularly sampled signal (Savitzky–Golay): at each sample a
// least-squares polynomial of the given degree over the 2m+1 surrounding samples, differentiated
// at that sample. Near the ends the window is shifted inside the record (one-sided fit), so the
// output has the input's length. Non-causal by design: it is the yardstick the online velocity
// estimates are compared with, and the velocity identification integrates against.
//
// For a sinusoid of frequency w the degree-3 derivative is biased by O((w m dt)^4); on white
// measurement noise of deviation s its noise is sqrt(75/8) s / (dt m^1.5) ~ 3 s / (dt m^1.5)
// for m >> 1, against s sqrt(2) / dt for a plain difference (at 500 Hz, m = 25 and the paper's
// encoder quantum, s = 2.2e-4 rad: 2.7e-3 rad/s against 0.15 rad/s).
#pragma once

#include <span>
#include <vector>

namespace obsverify {

struct SmoothingOptions {
  double half_width = 0.05;  // s, m = round(half_width / dt) samples each side
  int degree = 3;
};

// order 1 (first derivative) or 2. Precondition: dt > 0, x.size() >= 2.
std::vector<double> SmoothedDerivative(std::span<const double> x, double dt,
                                       const SmoothingOptions& options = {}, int order = 1);

}  // namespace obsverify
