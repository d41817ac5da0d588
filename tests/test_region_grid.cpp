// The region grid against the exact test it stands in front of: on random
// maps, Map::in_free_space (grid first) equals the rings' own test (inside the
// boundary, outside every obstacle, off every wall) at random points and at
// points a hair off every wall; and the grid answers most points itself.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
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

// A square cut by its diagonal and by the line x = 1 into four regions (0
// to 3), 9 outside: the borders' answer in cells they meet, against the
// regions' definition, at random points and about every vertex where two,
// three or four borders meet, down to 1e-5 m; the answer yields to the exact
// test (kMixed) on the borders and is given nearly everywhere else.
TEST(RegionGrid, TheBordersAnswerInTheirCellsAndAboutTheirVertices) {
  const Ring square{{0, 0}, {2, 0}, {2, 2}, {0, 2}};
  const auto truth = [&](Vec2 p) {
    if (!inside_ring(square, p)) return 9;
    return 2 * (p.y > p.x) + (p.x > 1.0);
  };
  const std::vector<RegionGrid::Border> borders{{{0, 0}, {1, 0}, 0, 9}, {{1, 0}, {2, 0}, 1, 9},
                                                {{2, 0}, {2, 2}, 1, 9}, {{2, 2}, {1, 2}, 3, 9},
                                                {{1, 2}, {0, 2}, 2, 9}, {{0, 2}, {0, 0}, 2, 9},
                                                {{1, 0}, {1, 1}, 0, 1}, {{1, 1}, {1, 2}, 2, 3},
                                                {{0, 0}, {1, 1}, 2, 0}, {{1, 1}, {2, 2}, 3, 1}};
  int asked = 0;
  const RegionGrid g({{-0.5, -0.5}, {2.5, 2.5}}, 0.1, 1'000'000, borders, [&](Vec2 p) {
    ++asked;
    return truth(p);
  });
  EXPECT_EQ(asked, 5);  // one exact answer per region: the grid's runs
  // The borders' distance, for the points the definition cannot be sure of.
  const auto off_borders = [&](Vec2 p) {
    double d = 1e300;
    for (const RegionGrid::Border& b : borders) d = std::min(d, distance_to_segment(p, b.a, b.b));
    return d;
  };
  int given = 0, yielded = 0;
  const auto check = [&](Vec2 p) {
    const std::int32_t got = g.locate(p);
    if (got == RegionGrid::kMixed) {
      ++yielded;
      return;
    }
    ++given;
    EXPECT_EQ(got, truth(p)) << "(" << p.x << ", " << p.y << ")";
  };
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-0.3, 2.3), turn(0.0, 2 * std::numbers::pi);
  for (int i = 0; i < 20000; ++i) check({u(rng), u(rng)});
  for (const Vec2 v :
       {Vec2{0, 0}, Vec2{1, 0}, Vec2{2, 0}, Vec2{2, 2}, Vec2{1, 2}, Vec2{0, 2}, Vec2{1, 1}})
    for (const double r : {1e-5, 1e-4, 1e-3, 0.01, 0.05, 0.12})
      for (int k = 0; k < 200; ++k) {
        const double a = turn(rng);
        const Vec2 p = v + Vec2{std::cos(a), std::sin(a)} * r;
        if (off_borders(p) > 1e-7) check(p);
      }
  EXPECT_GT(given, 25000);
  EXPECT_LT(yielded, given / 1000);
  // On a border, at a vertex, a hair off a corner (where the corner itself is
  // the nearest point), outside the grid.
  for (const Vec2 p : {Vec2{0.5, 0.0}, Vec2{1.0, 1.5}, Vec2{1.0, 1.0}, Vec2{-5e-8, 2.0 + 5e-8},
                       Vec2{0.7, 0.7}, Vec2{50.0, 1.0}})
    EXPECT_EQ(g.locate(p), RegionGrid::kMixed) << "(" << p.x << ", " << p.y << ")";
}

// A border of no length (two end points that round to one) has no sides:
// about it the answer yields to the exact test, and elsewhere stays right.
TEST(RegionGrid, ABorderOfNoLengthLeavesItsVertexToTheExactTest) {
  const Ring square{{0, 0}, {2, 0}, {2, 2}, {0, 2}};
  std::vector<RegionGrid::Border> borders;
  for (std::size_t i = 0; i < square.size(); ++i)
    borders.push_back({square[i], square[(i + 1) % square.size()], 1, 0});
  borders.push_back({{2, 2}, {2, 2}, 7, 7});
  const RegionGrid g({{-1, -1}, {3, 3}}, 0.1, 1'000'000, borders,
                     [&](Vec2 p) { return inside_ring(square, p) ? 1 : 0; });
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> turn(0.0, 2 * std::numbers::pi);
  int yielded = 0;
  for (int k = 0; k < 500; ++k) {
    const double a = turn(rng);
    for (const double r : {1e-4, 0.01}) {
      const Vec2 p = Vec2{2, 2} + Vec2{std::cos(a), std::sin(a)} * r;
      if (std::abs(p.x - 2.0) < 1e-7 || std::abs(p.y - 2.0) < 1e-7) continue;
      const std::int32_t got = g.locate(p);
      if (got == RegionGrid::kMixed) {
        ++yielded;
        continue;
      }
      ASSERT_EQ(got, inside_ring(square, p) ? 1 : 0) << "(" << p.x << ", " << p.y << ")";
    }
  }
  // Outside the corner, where the corner itself is the nearest point (a
  // quarter of the points): elsewhere the sides answer.
  EXPECT_GT(yielded, 100);
  EXPECT_LT(yielded, 400);
  EXPECT_EQ(g.locate({1.0, 1.99}), 1);
  EXPECT_EQ(g.locate({1.0, 2.01}), 0);
}

// The free space of random maps from the rings' borders (free space on their
// left) against the rings' own test, about every vertex of every ring.
TEST(RegionGrid, TheRingsBordersGiveFreeSpaceAboutEveryVertex) {
  for (const std::uint64_t seed : {1, 2, 3}) {
    const Map m = testing::random_map(seed, 40 + 60 * seed, 10, 12.0);
    std::vector<RegionGrid::Border> borders;
    for (const Ring& r : m.rings())
      for (std::size_t i = 0; i < r.size(); ++i)
        borders.push_back({r[i], r[(i + 1) % r.size()], 1, 0});
    const RegionGrid g(m.bounds(), 0.02, 1'000'000, borders,
                       [&](Vec2 p) { return free_by_rings(m, p) ? 1 : 0; });
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> turn(0.0, 2 * std::numbers::pi);
    int given = 0, yielded = 0;
    for (const Ring& r : m.rings())
      for (const Vec2 v : r)
        for (const double d : {1e-5, 1e-3, 0.015}) {
          const double a = turn(rng);
          const Vec2 p = v + Vec2{std::cos(a), std::sin(a)} * d;
          double off = 1e300;
          for (const Ring& q : m.rings()) off = std::min(off, distance_to_ring(q, p));
          if (off < 1e-7) continue;
          const std::int32_t got = g.locate(p);
          if (got == RegionGrid::kMixed) {
            ++yielded;
            continue;
          }
          ++given;
          ASSERT_EQ(got, free_by_rings(m, p) ? 1 : 0)
              << "seed " << seed << " (" << p.x << ", " << p.y << ")";
        }
    EXPECT_GT(given, 100);
    EXPECT_LE(yielded, given / 100) << "seed " << seed;
  }
}

// A ring and the grid over it: every cell the grid labels holds points of
// that label only (sampled densely), the walls' cells are left mixed, and
// most of the plane is answered by the grid.
TEST(RegionGrid, LabelledCellsHoldOneRegionAndWallsStayMixed) {
  const Ring square{{0, 0}, {2, 0}, {2, 2}, {0, 2}};
  std::vector<RegionGrid::Border> walls;  // counter-clockwise: inside on the left
  for (std::size_t i = 0; i < square.size(); ++i)
    walls.push_back({square[i], square[(i + 1) % square.size()], 1, 0});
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
