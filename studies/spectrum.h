// Energy of a sampled signal in frequency bands (the paper's spectrum figure: control energy
// below 5 Hz, in 20–100 Hz and near the Nyquist frequency), from one real FFT (FFTW).
//
// With X_k the DFT of the N samples x_n (no window, no mean removed: the energy is the
// signal's), Parseval gives  sum_n x_n^2 dt = (dt/N) sum_k |X_k|^2.  Each one-sided bin
// k = 0..N/2 at f_k = k / (N dt) carries (dt/N) |X_k|^2, doubled for 0 < k < N/2 (the mirrored
// negative frequency), so the bins add up to the total energy exactly. A band [lo, hi) holds
// the bins with lo <= f_k < hi; a band whose hi reaches the Nyquist frequency includes it.
#pragma once

#include <span>
#include <string>
#include <vector>

namespace obsverify {

struct FrequencyBand {
  std::string name;
  double lo_hz = 0;
  double hi_hz = 0;
};

struct BandEnergy {
  FrequencyBand band;
  double energy = 0;    // units of x^2 * s
  double fraction = 0;  // energy / total (0 when the signal is all zero)
};

struct SpectrumBands {
  double total = 0;  // sum x^2 dt
  double nyquist_hz = 0;
  double resolution_hz = 0;  // 1 / (N dt)
  std::vector<BandEnergy> bands;
};

// The paper's bands for a sampling period dt: "below_5hz" [0, 5), "20_100hz" [20, 100) and
// "near_nyquist" [0.8 f_N, f_N] with f_N = 1 / (2 dt) (200–250 Hz at 500 Hz).
std::vector<FrequencyBand> PaperBands(double dt);

// Precondition: dt > 0. An empty signal gives zero energies.
SpectrumBands BandEnergies(std::span<const double> samples, double dt,
                           std::span<const FrequencyBand> bands);

}  // namespace obsverify
