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

}  // namespace
}  // namespace sectornav
