#include "studies/spectrum.h"

#include <fftw3.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <mutex>
#include <new>
#include <stdexcept>
#include <type_traits>

namespace obsverify {
namespace {

// FFTW's planner is not thread-safe; execution of distinct plans is.
std::mutex& PlannerMutex() {
  static std::mutex m;
  return m;
}

struct FftwFree {
  void operator()(void* p) const { fftw_free(p); }
};
struct PlanDestroy {
  void operator()(fftw_plan p) const {
    std::lock_guard<std::mutex> lock(PlannerMutex());
    fftw_destroy_plan(p);
  }
};

}  // namespace

std::vector<FrequencyBand> PaperBands(double dt) {
  const double fn = 0.5 / dt;
  return {{"below_5hz", 0.0, 5.0}, {"20_100hz", 20.0, 100.0}, {"near_nyquist", 0.8 * fn, fn}};
}

SpectrumBands BandEnergies(std::span<const double> samples, double dt,
                           std::span<const FrequencyBand> bands) {
  SpectrumBands out;
  const std::size_t n = samples.size();
  out.nyquist_hz = 0.5 / dt;
  out.resolution_hz = n > 0 ? 1.0 / (static_cast<double>(n) * dt) : 0.0;
  for (const FrequencyBand& b : bands) out.bands.push_back({b, 0.0, 0.0});
  if (n == 0) return out;

  const std::size_t nbins = n / 2 + 1;
  std::unique_ptr<double, FftwFree> in(static_cast<double*>(fftw_malloc(sizeof(double) * n)));
  std::unique_ptr<fftw_complex, FftwFree> spec(
      static_cast<fftw_complex*>(fftw_malloc(sizeof(fftw_complex) * nbins)));
  if (!in || !spec) throw std::bad_alloc();
  std::unique_ptr<std::remove_pointer_t<fftw_plan>, PlanDestroy> plan;
  {
    std::lock_guard<std::mutex> lock(PlannerMutex());
    plan.reset(fftw_plan_dft_r2c_1d(static_cast<int>(n), in.get(), spec.get(), FFTW_ESTIMATE));
  }
  if (!plan) throw std::runtime_error("FFTW could not plan a transform of this length");
  std::copy(samples.begin(), samples.end(), in.get());
  fftw_execute(plan.get());

  const double scale = dt / static_cast<double>(n);
  for (std::size_t k = 0; k < nbins; ++k) {
    const double re = spec.get()[k][0], im = spec.get()[k][1];
    // Bins 0 and (even n) n/2 have no mirrored partner.
    const bool single = k == 0 || (n % 2 == 0 && k == n / 2);
    const double e = scale * (re * re + im * im) * (single ? 1.0 : 2.0);
    out.total += e;
    const double f = static_cast<double>(k) * out.resolution_hz;
    for (BandEnergy& b : out.bands) {
      const bool top = b.band.hi_hz >= out.nyquist_hz ? f <= b.band.hi_hz : f < b.band.hi_hz;
      if (f >= b.band.lo_hz && top) b.energy += e;
    }
  }
  for (BandEnergy& b : out.bands) b.fraction = out.total > 0 ? b.energy / out.total : 0.0;
  return out;
}

}  // namespace obsverify
