// core's ray cast against a brute-force march along the ray, and lengths as
// the pictures, the command line and the report print them.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "sectornav/core/length_text.hpp"
#include "sectornav/core/ray_cast.hpp"

namespace sectornav {
namespace {

// The first point along the ray (steps of 0.1 mm) where the side of some edge
// changes sign within the edge's extent: a crossing, found without algebra.
std::optional<double> marched(const std::vector<Ring>& rings, Vec2 from, Vec2 dir, double max_m) {
  constexpr double step = 1e-4;
  for (double t = step; t <= max_m; t += step) {
    const Vec2 a = from + dir * (t - step), b = from + dir * t;
    for (const Ring& r : rings)
      for (std::size_t i = 0; i < r.size(); ++i)
        if (segments_intersect(a, b, r[i], r[(i + 1) % r.size()])) return t;
  }
  return std::nullopt;
}

TEST(RayCast, AgreesWithAMarchAlongTheRay) {
  const std::vector<Ring> rings{{{0, 0}, {4, 0}, {4, 3}, {0, 3}},
                                {{1, 1}, {2, 1}, {2, 2}, {1.2, 1.6}},
                                {{2.8, 0.5}, {3.5, 0.9}, {3.1, 2.2}}};
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> x(0.05, 3.95), y(0.05, 2.95),
      a(-std::numbers::pi, std::numbers::pi);
  int hits = 0, misses = 0;
  for (int k = 0; k < 300; ++k) {
    const Vec2 from{x(rng), y(rng)};
    const double h = a(rng);
    const Vec2 dir{std::cos(h), std::sin(h)};
    const double max_m = k % 3 == 0 ? 0.6 : 6.0;  // some rays too short for any edge
    const auto got = ray_cast(rings, from, dir, max_m);
    const auto want = marched(rings, from, dir, max_m);
    ASSERT_EQ(got.has_value(), want.has_value()) << k;
    if (got) {
      EXPECT_NEAR(*got, *want, 2e-4) << k;
      ++hits;
    } else {
      ++misses;
    }
  }
  EXPECT_GT(hits, 150);
  EXPECT_GT(misses, 10);
  // From a point on an edge, the distance is 0.
  EXPECT_NEAR(*ray_cast(rings, {2, 0}, {0, 1}, 1.0), 0.0, 1e-12);
}

TEST(LengthText, EachUnitWithThePrecisionItNeeds) {
  EXPECT_EQ(format_length(0.0042, LengthUnit::Metre), "0.004 m");
  EXPECT_EQ(format_length(0.0042, LengthUnit::Centimetre), "0.4 cm");
  EXPECT_EQ(format_length(0.0042, LengthUnit::Millimetre), "4 mm");
  EXPECT_EQ(format_length(0.0762, LengthUnit::Inch), "3.00 inch");
  EXPECT_EQ(format_length(0.3048, LengthUnit::Foot), "1.000 ft");
  EXPECT_EQ(format_length(1.5, LengthUnit::Metre, -1), "1.50 m");
  EXPECT_EQ(format_length(1.5, LengthUnit::Millimetre, -1), "1500 mm");  // never below 0 decimals
  EXPECT_EQ(format_point({0.762, 6.096}, LengthUnit::Inch), "(30.0, 240.0)");
  EXPECT_EQ(format_point({3.6941, 0.718}, LengthUnit::Metre), "(3.69, 0.72)");
}

}  // namespace
}  // namespace sectornav
