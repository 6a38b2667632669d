// Counter-based randomness: pure functions of their counters, with the right distributions.
#include <gtest/gtest.h>

#include <cmath>

#include "core/random.hpp"

namespace radar4d {
namespace {

TEST(CounterRng, IsAPureFunctionOfItsCounters) {
  const CounterRng a(7, 3, RandomStream::kSpeckle), b(7, 3, RandomStream::kSpeckle);
  EXPECT_EQ(a.bits(12345, 2), b.bits(12345, 2));
  EXPECT_NE(a.bits(12345, 2), CounterRng(7, 4, RandomStream::kSpeckle).bits(12345, 2));
  EXPECT_NE(a.bits(12345, 2), CounterRng(8, 3, RandomStream::kSpeckle).bits(12345, 2));
  EXPECT_NE(a.bits(12345, 2), CounterRng(7, 3, RandomStream::kRayJitter).bits(12345, 2));
  EXPECT_NE(a.bits(12345, 2), a.bits(12346, 2));
  // Pinned values: a change here changes every output of the product.
  EXPECT_EQ(mix64(0), 0xe220a8397b1dcdafULL);
  EXPECT_EQ(mix64(1), 0x910a2dec89025cc1ULL);
}

TEST(CounterRng, DistributionsHaveTheirMoments) {
  const CounterRng rng(1, 2, RandomStream::kMeasurementNoise);
  const int n = 200000;
  double u = 0, z = 0, z2 = 0, e = 0, p = 0;
  double u_min = 1, u_max = 0;
  for (int i = 0; i < n; ++i) {
    const double x = rng.uniform(static_cast<std::uint64_t>(i));
    u += x;
    u_min = std::min(u_min, x);
    u_max = std::max(u_max, x);
    const double g = rng.normal(static_cast<std::uint64_t>(i), 1);
    z += g;
    z2 += g * g;
    e += rng.exponential(static_cast<std::uint64_t>(i), 5);
    if (i < 20000) p += static_cast<double>(rng.poisson(3.5, static_cast<std::uint64_t>(i) + 1000000));
  }
  EXPECT_NEAR(u / n, 0.5, 0.003);
  EXPECT_GT(u_min, 0.0);
  EXPECT_LT(u_max, 1.0);
  EXPECT_NEAR(z / n, 0.0, 0.01);
  EXPECT_NEAR(z2 / n, 1.0, 0.01);
  EXPECT_NEAR(e / n, 1.0, 0.01);
  EXPECT_NEAR(p / 20000, 3.5, 0.06);
  EXPECT_EQ(rng.poisson(0.0, 1), 0u);
}

}  // namespace
}  // namespace radar4d
