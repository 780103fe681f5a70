#include "studies/control_spectrum.h"

#include <fftw3.h>

#include <algorithm>
#include <complex>
#include <mutex>

namespace obsverify {

std::vector<FrequencyBand> PaperBands(double h) {
  const double fn = 0.5 / h;
  return {{"< 5 Hz", 0, 5},
          {"5-20 Hz", 5, 20},
          {"20-100 Hz", 20, 100},
          {"100 Hz - 0.8 f_N", 100, 0.8 * fn},
          {"near Nyquist (0.8-1 f_N)", 0.8 * fn, fn * (1 + 1e-12)}};
}

Spectrum PowerSpectrum(std::span<const double> u, double h,
                       const std::vector<FrequencyBand>& bands) {
  const int n = static_cast<int>(u.size());
  const int m = n / 2 + 1;
  std::vector<double> in(u.begin(), u.end());
  std::vector<std::complex<double>> out(m);
  {
    // FFTW's planner is not thread-safe; execution is.
    static std::mutex planner;
    fftw_plan plan;
    {
      std::lock_guard lock(planner);
      plan = fftw_plan_dft_r2c_1d(n, in.data(), reinterpret_cast<fftw_complex*>(out.data()),
                                  FFTW_ESTIMATE);
    }
    fftw_execute(plan);
    std::lock_guard lock(planner);
    fftw_destroy_plan(plan);
  }
  Spectrum s;
  s.frequency.resize(m);
  s.power.resize(m);
  double total = 0;
  for (int k = 0; k < m; ++k) {
    const bool unpaired = k == 0 || (n % 2 == 0 && k == m - 1);
    s.frequency[k] = k / (n * h);
    s.power[k] = std::norm(out[k]) * (unpaired ? 1.0 : 2.0);
    total += s.power[k];
  }
  for (double& p : s.power) p = total > 0 ? p / total : 0;
  for (const FrequencyBand& b : bands) {
    double e = 0;
    for (int k = 0; k < m; ++k)
      if (s.frequency[k] >= b.lo && s.frequency[k] < b.hi) e += s.power[k];
    s.band_fraction.push_back(e);
  }
  return s;
}

}  // namespace obsverify
