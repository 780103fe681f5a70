// Energy of a sampled control signal by frequency band (the paper's spectrum figure:
// "99.1% below 5 Hz", "7.8% in 20-100 Hz", "3.6% near the Nyquist frequency"). One FFT of the
// whole window (FFTW, real input); the one-sided power |U_k|^2 (doubled except at DC and
// Nyquist) is summed per band and divided by the total, so by Parseval the fractions are
// fractions of int u^2 dt over the window, DC included.
//
// NOTE: the rig-log work (issue 5) brings studies/spectrum.*; when it lands this file becomes a
// thin call into it, so that there is one spectrum in the project.
#pragma once

#include <span>
#include <string>
#include <vector>

namespace obsverify {

struct FrequencyBand {
  std::string label;
  double lo = 0, hi = 0;  // Hz, [lo, hi)
};

// The paper's bands for a sampling step h: < 5 Hz, 5-20, 20-100, 100 Hz to 0.8 f_N, and
// "near Nyquist" taken as the top fifth [0.8 f_N, f_N] (the paper does not define it).
std::vector<FrequencyBand> PaperBands(double h);

struct Spectrum {
  std::vector<double> frequency;  // Hz, k / (n h)
  std::vector<double> power;      // one-sided |U_k|^2, normalised to sum 1
  std::vector<double> band_fraction;
};

// Precondition: u.size() >= 2, h > 0.
Spectrum PowerSpectrum(std::span<const double> u, double h,
                       const std::vector<FrequencyBand>& bands);

}  // namespace obsverify
