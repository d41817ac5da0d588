// Map::clearance on maps large enough for its wall grid: the same double as
// the linear scan over every wall (the definition), at random points inside,
// on and outside the map.
#include <gtest/gtest.h>

#include <random>

#include "random_maps.hpp"
#include "sectornav/core/map.hpp"

namespace sectornav {
namespace {

double brute_force_clearance(const Map& m, Vec2 p) {
  double d = 1e300;
  for (const Ring& r : m.rings()) d = std::min(d, distance_to_ring(r, p));
  return d;
}

TEST(MapClearance, TheWallGridGivesTheLinearScansValueExactly) {
  for (const std::uint64_t seed : {1, 2, 3}) {
    // 300 boundary vertices and up to 30 obstacles: above the grid's threshold.
    const Map m = testing::random_map(seed, 300, 30, 40.0);
    std::size_t walls = 0;
    for (const Ring& r : m.rings()) walls += r.size();
    ASSERT_GE(walls, 300u);
    const Box2 b = m.bounds();
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(-0.1, 1.1);  // some points outside the box
    for (int i = 0; i < 4000; ++i) {
      const Vec2 p{b.min.x + u(rng) * (b.max.x - b.min.x), b.min.y + u(rng) * (b.max.y - b.min.y)};
      ASSERT_EQ(m.clearance(p), brute_force_clearance(m, p))
          << "seed " << seed << " at " << p.x << ", " << p.y;
    }
    // On the walls themselves: zero, as the scan says.
    for (const Ring& r : m.rings())
      for (const Vec2 v : r) ASSERT_EQ(m.clearance(v), brute_force_clearance(m, v));
  }
}

// Map::in_free_space on the same maps: the rings' crossing test over the
// wall grid's row gives the definition's answer — inside the boundary,
// outside every obstacle, off the walls — at random points, at the
// vertices' heights (where crossings are decided by the half-open rule)
// and on the walls.
TEST(MapClearance, FreeSpaceByTheWallGridIsTheRingsTest) {
  const auto brute_force = [](const Map& m, Vec2 p) {
    if (!inside_ring(m.rings().front(), p)) return false;
    for (std::size_t k = 1; k < m.rings().size(); ++k)
      if (inside_ring(m.rings()[k], p)) return false;
    return brute_force_clearance(m, p) > 0.0;
  };
  for (const std::uint64_t seed : {1, 2, 3}) {
    const Map m = testing::random_map(seed, 300, 30, 40.0);
    const Box2 b = m.bounds();
    std::mt19937_64 rng(seed + 10);
    std::uniform_real_distribution<double> u(-0.1, 1.1);
    int inside = 0;
    for (int i = 0; i < 20000; ++i) {
      const Vec2 p{b.min.x + u(rng) * (b.max.x - b.min.x), b.min.y + u(rng) * (b.max.y - b.min.y)};
      const bool expected = brute_force(m, p);
      inside += expected;
      ASSERT_EQ(m.in_free_space(p), expected) << "seed " << seed << " at " << p.x << ", " << p.y;
    }
    EXPECT_GT(inside, 2000) << "seed " << seed;
    for (const Ring& r : m.rings())
      for (const Vec2 v : r) {
        for (const double dx : {-0.37, 0.0, 0.41}) {
          const Vec2 p{v.x + dx, v.y};  // a vertex's height: the ray passes through it
          ASSERT_EQ(m.in_free_space(p), brute_force(m, p)) << "seed " << seed;
        }
      }
  }
}

}  // namespace
}  // namespace sectornav
