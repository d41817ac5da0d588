// The region grid against the exact test it stands in front of: on random
// maps, Map::in_free_space (grid first) equals the rings' own test (inside the
// boundary, outside every obstacle, off every wall) at random points and at
// points a hair off every wall; and the grid answers most points itself.
#include <gtest/gtest.h>

#include <random>

#include "random_maps.hpp"
#include "sectornav/core/map.hpp"
#include "sectornav/core/region_grid.hpp"

namespace sectornav {
namespace {

bool free_by_rings(const Map& m, Vec2 p) {
  if (!inside_ring(m.boundary(), p)) return false;
  for (std::size_t k = 0; k < m.obstacle_count(); ++k)
    if (inside_ring(m.obstacle(k), p)) return false;
  double d = 1e300;
  for (const Ring& r : m.rings()) d = std::min(d, distance_to_ring(r, p));
  return d > 0.0;
}

TEST(RegionGrid, FreeSpaceIsTheRingsAnswerEverywhere) {
  for (const std::uint64_t seed : {1, 2, 3, 4}) {
    const Map m = testing::random_map(seed, 40 + 60 * seed, 10, 12.0);
    const Box2 b = m.bounds();
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(-0.05, 1.05);
    for (int i = 0; i < 20000; ++i) {
      const Vec2 p{b.min.x + u(rng) * (b.max.x - b.min.x), b.min.y + u(rng) * (b.max.y - b.min.y)};
      ASSERT_EQ(m.in_free_space(p), free_by_rings(m, p))
          << "seed " << seed << " (" << p.x << ", " << p.y << ")";
    }
    // A hair (1e-6 m) to either side of every wall, at three places along it.
    for (const Ring& r : m.rings())
      for (std::size_t i = 0; i < r.size(); ++i) {
        const Vec2 a = r[i], c = r[(i + 1) % r.size()];
        const Vec2 n = Vec2{-(c - a).y, (c - a).x} * (1e-6 / norm(c - a));
        for (const double t : {0.1, 0.5, 0.9})
          for (const double side : {1.0, -1.0}) {
            const Vec2 p = a + (c - a) * t + n * side;
            ASSERT_EQ(m.in_free_space(p), free_by_rings(m, p)) << "seed " << seed;
          }
      }
  }
}

// A ring and the grid over it: every cell the grid labels holds points of
// that label only (sampled densely), the walls' cells are left mixed, and
// most of the plane is answered by the grid.
TEST(RegionGrid, LabelledCellsHoldOneRegionAndWallsStayMixed) {
  const Ring square{{0, 0}, {2, 0}, {2, 2}, {0, 2}};
  std::vector<std::pair<Vec2, Vec2>> walls;
  for (std::size_t i = 0; i < square.size(); ++i)
    walls.emplace_back(square[i], square[(i + 1) % square.size()]);
  int asked = 0;
  const RegionGrid g({{-1, -1}, {3, 3}}, 0.1, 1'000'000, walls, [&](Vec2 p) {
    ++asked;
    return inside_ring(square, p) ? 1 : 0;
  });
  EXPECT_EQ(asked, 2);  // one run inside, one outside
  for (double y = -0.2; y <= 2.2; y += 0.013)
    for (double x = -0.2; x <= 2.2; x += 0.017) {
      const std::int32_t at = g.at({x, y});
      if (at == RegionGrid::kMixed) continue;
      EXPECT_EQ(at, inside_ring(square, {x, y}) ? 1 : 0) << "(" << x << ", " << y << ")";
    }
  for (const Vec2 p : {Vec2{0, 1}, Vec2{2, 0.5}, Vec2{1, 2}, Vec2{0, 0}, Vec2{1.05, 0.0}})
    EXPECT_EQ(g.at(p), RegionGrid::kMixed);
  EXPECT_EQ(g.at({1.0, 1.0}), 1);
  EXPECT_EQ(g.at({-0.5, 1.0}), 0);
  EXPECT_EQ(g.at({50.0, 1.0}), RegionGrid::kMixed);  // outside the grid
  EXPECT_LT(g.mixed(), g.size() / 4);
}

}  // namespace
}  // namespace sectornav
