// Signal tools of the rig studies: FFT band energies (Parseval, tones landing in their band)
// and the smoothed (Savitzky–Golay) derivative.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "replay/smoothed_derivative.h"
#include "studies/spectrum.h"

namespace obsverify {
namespace {

constexpr double kPi = std::numbers::pi;

std::vector<double> Tone(std::size_t n, double dt, double hz, double amplitude) {
  std::vector<double> x(n);
  for (std::size_t k = 0; k < n; ++k) x[k] = amplitude * std::sin(2 * kPi * hz * k * dt + 0.3);
  return x;
}

TEST(SpectrumTest, ParsevalTotalIsTheSignalEnergy) {
  std::mt19937_64 rng(1);
  std::normal_distribution<double> N(0.1, 1.0);
  for (std::size_t n : {1000u, 1001u, 4096u}) {
    std::vector<double> x(n);
    double e = 0;
    for (double& v : x) {
      v = N(rng);
      e += v * v * 0.002;
    }
    const SpectrumBands s = BandEnergies(x, 0.002, PaperBands(0.002));
    EXPECT_NEAR(s.total, e, 1e-10 * e) << n;
    // A band covering everything holds everything.
    const std::vector<FrequencyBand> all{{"all", 0, 250}};
    EXPECT_NEAR(BandEnergies(x, 0.002, all).bands[0].fraction, 1.0, 1e-12) << n;
  }
}

TEST(SpectrumTest, TonesLandInTheirBands) {
  const double dt = 0.002;
  const std::size_t n = 5000;  // 10 s: 0.1 Hz bins, so these tones sit on bins
  const auto bands = PaperBands(dt);
  ASSERT_EQ(bands[2].lo_hz, 200);
  ASSERT_EQ(bands[2].hi_hz, 250);
  const std::vector<std::pair<double, int>> tones{{1.3, 0},  {4.9, 0}, {20, 1},
                                                  {64.5, 1}, {200, 2}, {231.7, 2}};
  for (auto [hz, band] : tones) {
    const SpectrumBands s = BandEnergies(Tone(n, dt, hz, 0.7), dt, bands);
    for (int i = 0; i < 3; ++i)
      EXPECT_NEAR(s.bands[i].fraction, i == band ? 1.0 : 0.0, 1e-9) << hz << " Hz, band " << i;
  }
  // Two tones: the fractions are their energy shares a^2 / (a^2 + b^2).
  std::vector<double> x = Tone(n, dt, 2, 3.0), y = Tone(n, dt, 50, 1.0);
  for (std::size_t k = 0; k < n; ++k) x[k] += y[k];
  const SpectrumBands s = BandEnergies(x, dt, bands);
  EXPECT_NEAR(s.bands[0].fraction, 0.9, 1e-9);
  EXPECT_NEAR(s.bands[1].fraction, 0.1, 1e-9);
}

TEST(SpectrumTest, NyquistBinBelongsToTheTopBand) {
  std::vector<double> x(1000);
  for (std::size_t k = 0; k < x.size(); ++k) x[k] = (k % 2 == 0) ? 1.0 : -1.0;  // f = 250 Hz
  const SpectrumBands s = BandEnergies(x, 0.002, PaperBands(0.002));
  EXPECT_NEAR(s.bands[2].fraction, 1.0, 1e-12);
  EXPECT_EQ(BandEnergies({}, 0.002, PaperBands(0.002)).total, 0.0);
}

TEST(SmoothedDerivativeTest, ExactOnCubicsIncludingTheEnds) {
  const double dt = 0.002;
  std::vector<double> x(301);
  for (std::size_t k = 0; k < x.size(); ++k) {
    const double t = k * dt;
    x[k] = 1 - 2 * t + 3 * t * t - 4 * t * t * t;
  }
  const std::vector<double> d1 = SmoothedDerivative(x, dt, {0.05, 3}, 1);
  const std::vector<double> d2 = SmoothedDerivative(x, dt, {0.05, 3}, 2);
  for (std::size_t k = 0; k < x.size(); ++k) {
    const double t = k * dt;
    EXPECT_NEAR(d1[k], -2 + 6 * t - 12 * t * t, 1e-8) << k;
    EXPECT_NEAR(d2[k], 6 - 24 * t, 1e-5) << k;
  }
}

TEST(SmoothedDerivativeTest, SinusoidBiasIsFourthOrder) {
  // Degree 3 over +-50 ms at 5 rad/s: relative bias O((w m dt)^4) = O(4e-3); measured here
  // against 1e-3 of the amplitude in the interior.
  const double dt = 0.002, w = 5;
  std::vector<double> x(2000);
  for (std::size_t k = 0; k < x.size(); ++k) x[k] = std::sin(w * k * dt);
  const std::vector<double> d = SmoothedDerivative(x, dt, {0.05, 3}, 1);
  double worst = 0;
  for (std::size_t k = 25; k + 25 < x.size(); ++k)
    worst = std::max(worst, std::abs(d[k] - w * std::cos(w * k * dt)));
  EXPECT_LT(worst, 1e-3 * w);
}

}  // namespace
}  // namespace obsverify
