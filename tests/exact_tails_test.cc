// The saturated tails of tanh and log cosh (models/exact_tails.h) answered without libm are bit
// for bit the full evaluation: at the thresholds, over the tails on a dense log-spaced grid and
// at random points, for both signs, and at the infinities and NaN.
#include "models/exact_tails.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

namespace obsverify {
namespace {

std::uint64_t Bits(double v) { return std::bit_cast<std::uint64_t>(v); }

// The evaluation models/ii_observer.h used before the shortcut.
double FullLogCosh(double z) {
  const double a = std::abs(z);
  return a + std::log1p(std::exp(-2.0 * a)) - 0.69314718055994530942;
}

// Points of [from, to]: the ends and their neighbours, a log-spaced grid of n points, and n
// uniform random points of [from, 4 from].
std::vector<double> TailPoints(double from, double to, int n) {
  std::vector<double> xs = {
      from, std::nextafter(from, 0.0),          std::nextafter(from, to),
      to,   std::numeric_limits<double>::max(), std::numeric_limits<double>::infinity()};
  for (int k = 0; k < n; ++k) xs.push_back(from * std::pow(to / from, static_cast<double>(k) / n));
  std::mt19937_64 rng(20261215);
  std::uniform_real_distribution<double> u(from, 4 * from);
  for (int k = 0; k < n; ++k) xs.push_back(u(rng));
  return xs;
}

TEST(ExactTails, TanhIsStdTanhBitForBit) {
  long shortcut = 0;
  for (double x : TailPoints(kTanhTail, 1e300, 200000)) {
    for (double s : {x, -x}) {
      EXPECT_EQ(Bits(Tanh(s)), Bits(std::tanh(s))) << s;
      shortcut += std::abs(s) >= kTanhTail;
    }
  }
  EXPECT_GT(shortcut, 800000);  // the tail was taken
  // Below the threshold it is std::tanh itself; 22's lower neighbour still calls it.
  for (double x : {0.0, -0.0, 1e-300, 0.5, 19.0, 21.999, std::nextafter(kTanhTail, 0.0)})
    EXPECT_EQ(Bits(Tanh(x)), Bits(std::tanh(x))) << x;
  EXPECT_TRUE(std::isnan(Tanh(std::numeric_limits<double>::quiet_NaN())));
  EXPECT_EQ(Tanh(-std::numeric_limits<double>::infinity()), -1.0);
}

TEST(ExactTails, LogCoshIsTheFullFormulaBitForBit) {
  long shortcut = 0;
  for (double x : TailPoints(kLogCoshTail, 1e300, 200000)) {
    for (double s : {x, -x}) {
      EXPECT_EQ(Bits(LogCosh(s)), Bits(FullLogCosh(s))) << s;
      shortcut += std::abs(s) >= kLogCoshTail;
    }
  }
  EXPECT_GT(shortcut, 800000);
  for (double x : {0.0, 1e-10, 0.7, 5.0, 19.5, std::nextafter(kLogCoshTail, 0.0)})
    EXPECT_EQ(Bits(LogCosh(x)), Bits(FullLogCosh(x))) << x;
  EXPECT_TRUE(std::isnan(LogCosh(std::numeric_limits<double>::quiet_NaN())));
  // The tail is a property of the rounding, not of the threshold: at 15, half an ulp of a is
  // 8.9e-16 and exp(-30) = 9.4e-14, so a + log1p(exp(-2a)) is not a.
  const double a = 15.0;
  EXPECT_NE(Bits(a + std::log1p(std::exp(-2.0 * a))), Bits(a));
}

}  // namespace
}  // namespace obsverify
