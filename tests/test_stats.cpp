// Normal and chi-square quantiles against tabulated values (Abramowitz and
// Stegun, tables 26.1 and 26.8), at the probabilities gates use and between;
// the angle wrap's fast path against the remainder it stands for.

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <numbers>
#include <random>
#include <vector>

#include "sectornav/core/geometry.hpp"
#include "sectornav/core/stats.hpp"

namespace sectornav {
namespace {

TEST(Stats, NormalQuantileMatchesTheTable) {
  const struct {
    double p, z;
  } table[] = {{0.5, 0.0},
               {0.8413447461, 1.0},
               {0.9, 1.2815515655},
               {0.95, 1.6448536270},
               {0.975, 1.9599639845},
               {0.99, 2.3263478740},
               {0.995, 2.5758293035},
               {0.999, 3.0902323062},
               {0.9999, 3.7190164855},
               {0.01, -2.3263478740},
               {1e-6, -4.7534243088}};
  for (const auto& t : table) EXPECT_NEAR(normal_quantile(t.p), t.z, 1e-8) << "p = " << t.p;
}

TEST(Stats, ChiSquareQuantileMatchesTheTable) {
  const struct {
    int dof;
    double p, x;
  } table[] = {{1, 0.95, 3.841459}, {1, 0.99, 6.634897},   {1, 0.999, 10.827566},
               {2, 0.95, 5.991465}, {2, 0.99, 9.210340},   {2, 0.999, 13.815511},
               {3, 0.95, 7.814728}, {3, 0.99, 11.344867},  {3, 0.999, 16.266236},
               {5, 0.9, 9.236357},  {10, 0.95, 18.307038}, {20, 0.99, 37.566235}};
  for (const auto& t : table) {
    EXPECT_NEAR(chi2_quantile(t.dof, t.p) / t.x, 1.0, 1e-6) << t.dof << " dof, p = " << t.p;
  }
  // 0.95 is its own gate, not 0.99's (the old tabulated z gave both 2.326).
  EXPECT_LT(chi2_quantile(2, 0.95), chi2_quantile(2, 0.99) - 3.0);
  EXPECT_EQ(chi2_quantile(0, 0.99), 0.0);
  EXPECT_THROW(chi2_quantile(2, 1.0), std::invalid_argument);
}

// Sample quantiles against values NumPy's default (linear, Hyndman and Fan's
// definition 7) gives for the same samples, worked by hand here.
TEST(Stats, SampleQuantileInterpolatesBetweenOrderStatistics) {
  EXPECT_DOUBLE_EQ(median({3.0, 1.0, 2.0}), 2.0);
  EXPECT_DOUBLE_EQ(median({4.0, 1.0, 3.0, 2.0}), 2.5);  // the mean of the middle two
  std::vector<double> one_to_twenty;
  for (int i = 1; i <= 20; ++i) one_to_twenty.push_back(i);
  // Position 0.95 * 19 = 18.05: 19 + 0.05 * (20 - 19).
  EXPECT_DOUBLE_EQ(sample_quantile(one_to_twenty, 0.95), 19.05);
  EXPECT_DOUBLE_EQ(sample_quantile(one_to_twenty, 0.25), 5.75);
  EXPECT_DOUBLE_EQ(sample_quantile(one_to_twenty, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(sample_quantile(one_to_twenty, 1.0), 20.0);
  EXPECT_DOUBLE_EQ(sample_quantile({7.0}, 0.95), 7.0);
  EXPECT_TRUE(std::isnan(sample_quantile({}, 0.5)));
}

// wrap_angle skips the library's remainder within a turn of (-pi, pi]: its
// answer must be the remainder's bit for bit, at the ends of the ranges
// (pi, -pi, 2 pi and their neighbours) and at random angles of a few turns.
TEST(WrapAngle, IsTheRemainderBitForBit) {
  const auto bits = [](double x) {
    std::uint64_t u;
    std::memcpy(&u, &x, sizeof u);
    return u;
  };
  constexpr double pi = std::numbers::pi;
  std::vector<double> angles;
  for (const double edge : {0.0, pi, -pi, 2 * pi, -2 * pi, 3 * pi, -3 * pi})
    for (double a = edge, b = edge, i = 0; i < 4; ++i) {
      angles.push_back(a);
      angles.push_back(b);
      a = std::nextafter(a, 1e9);
      b = std::nextafter(b, -1e9);
    }
  std::mt19937_64 gen(7);
  std::uniform_real_distribution<double> turns(-8 * pi, 8 * pi);
  for (int i = 0; i < 200000; ++i) angles.push_back(turns(gen));
  for (const double a : angles) {
    const double w = wrap_angle(a);
    ASSERT_EQ(bits(w), bits(wrap_angle_slow(a))) << a;
    ASSERT_GT(w, -pi) << a;
    ASSERT_LE(w, pi) << a;
  }
}

}  // namespace
}  // namespace sectornav
