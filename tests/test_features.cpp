// Features of a map and the exact scannability test they are judged by.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "scenario/scenario.hpp"
#include "sectornav/sectors/line_of_sight.hpp"

namespace sectornav::sectors {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

Map room_with_l_obstacle() {
  // Clockwise boundary on purpose: the map must normalise it.
  return Map({{0, 0}, {0, 10}, {10, 10}, {10, 0}},
             {{{3, 3}, {6, 3}, {6, 4}, {4, 4}, {4, 6}, {3, 6}}});
}

TEST(Features, WallsAndConcaveCorners) {
  const auto f = extract_features(room_with_l_obstacle());
  std::size_t walls = 0, corners = 0;
  for (const Feature& x : f) (x.kind == FeatureKind::Wall ? walls : corners)++;
  EXPECT_EQ(walls, 4u + 6u);
  // 4 room corners and the one reflex vertex (4, 4) of the L.
  EXPECT_EQ(corners, 5u);
  for (std::size_t i = 0; i < f.size(); ++i) EXPECT_EQ(f[i].id, i);
  bool found_l_corner = false;
  for (const Feature& x : f) {
    if (x.kind == FeatureKind::Wall) {
      // The normal points into free space: a point just off the wall's middle is free.
      const Vec2 probe = (x.a + x.b) * 0.5 + x.normal * 1e-3;
      EXPECT_TRUE(room_with_l_obstacle().in_free_space(probe)) << x.id;
      EXPECT_NEAR(norm(x.normal), 1.0, 1e-12);
    } else {
      const Vec2 probe = x.a + x.normal * 1e-3;
      EXPECT_TRUE(room_with_l_obstacle().in_free_space(probe)) << x.id;
      EXPECT_GT(cross(x.wedge_from, x.wedge_to), 0.0);  // wedge below 180 degrees
      if (x.a == Vec2{4, 4}) found_l_corner = true;
    }
  }
  EXPECT_TRUE(found_l_corner);
}

class Oracle : public ::testing::Test {
 protected:
  Map map{{{0, 0}, {20, 0}, {20, 20}, {0, 20}}, {{{9, 9}, {11, 9}, {11, 11}, {9, 11}}}};
  SonarDef sonar = SonarDef::limits(0.2, 6.0, 15 * kDeg);
  std::vector<Feature> features = extract_features(map);
  Occluders occ{map};
  ScannabilityOracle oracle{occ, sonar};
  const Feature& bottom_wall() const { return features[0]; }  // (0,0) -> (20,0)
};

TEST_F(Oracle, WallNeedsNearNormalIncidence) {
  // Near the wall's middle, a point at height 3 hears the wall's foot point.
  EXPECT_TRUE(oracle.scannable(bottom_wall(), {10, 3}));
  // Beyond max range.
  EXPECT_FALSE(oracle.scannable(bottom_wall(), {10, 6.01}));
  // Inside the blanking distance.
  EXPECT_FALSE(oracle.scannable(bottom_wall(), {10, 0.1}));
}

TEST_F(Oracle, WallOutsideItsEndNeedsTheCone) {
  // Mirror the room so that the wall ends in free space: a free-standing
  // obstacle wall, the top of the central square (9,11)-(11,11).
  const Feature* top = nullptr;
  for (const Feature& f : features)
    if (f.kind == FeatureKind::Wall && f.a.y == 11 && f.b.y == 11) top = &f;
  ASSERT_NE(top, nullptr);
  const double h = 2.0;
  const double reach = h * std::tan(15 * kDeg);  // lateral reach past the end at height h
  EXPECT_TRUE(oracle.scannable(*top, {11 + reach - 1e-6, 11 + h}));
  EXPECT_FALSE(oracle.scannable(*top, {11 + reach + 1e-6, 11 + h}));
}

TEST_F(Oracle, OcclusionByAnObstacle) {
  // The central square hides the bottom wall's middle from a point above it;
  // the cone from (10, 13) reaches only [10 - 13 tan15, 10 + 13 tan15] =
  // [6.5, 13.5], of which the square's shadow leaves [6.5, 8.3] and [11.7, 13.5]
  // visible... but 13 > max range, so test at 5.5 above a blocker instead.
  const Map m{{{0, 0}, {20, 0}, {20, 20}, {0, 20}}, {{{8, 1}, {12, 1}, {12, 2}, {8, 2}}}};
  const Occluders o(m);
  const ScannabilityOracle orc(o, sonar);
  const auto fs = extract_features(m);
  // From (10, 5.5): the cone hits the wall on [10 - 1.47, 10 + 1.47], all
  // behind the blocker's shadow.
  EXPECT_FALSE(orc.scannable(fs[0], {10, 5.5}));
  // From (13, 4), the cone [11.93, 14.07]: the part past the blocker's shadow is visible.
  EXPECT_TRUE(orc.scannable(fs[0], {13, 4}));
}

TEST_F(Oracle, CornerWedgeRangeAndSight) {
  const Feature* origin = nullptr;
  for (const Feature& f : features)
    if (f.kind == FeatureKind::Corner && f.a == Vec2{0, 0}) origin = &f;
  ASSERT_NE(origin, nullptr);
  EXPECT_TRUE(oracle.scannable(*origin, {3, 3}));
  EXPECT_FALSE(oracle.scannable(*origin, {0.1, 0.1}));  // inside min range
  EXPECT_FALSE(oracle.scannable(*origin, {5, 5}));      // 7.07 > max range
  // Hidden behind the central square: from the far corner it is out of range
  // anyway, so build a short-range case next to the square.
  const Map m{{{0, 0}, {20, 0}, {20, 20}, {0, 20}}, {{{1, 1}, {2, 1}, {2, 2}, {1, 2}}}};
  const Occluders o(m);
  const ScannabilityOracle orc(o, sonar);
  const auto fs = extract_features(m);
  const Feature* c = nullptr;
  for (const Feature& f : fs)
    if (f.kind == FeatureKind::Corner && f.a == Vec2{0, 0}) c = &f;
  EXPECT_FALSE(orc.scannable(*c, {3, 3}));  // the diagonal passes through the square
  EXPECT_TRUE(orc.scannable(*c, {3, 0.5}));
}

TEST(LineOfSight, GrazingIsAllowedEnteringIsNot) {
  const Map m{{{0, 0}, {10, 0}, {10, 10}, {0, 10}}, {{{4, 4}, {6, 4}, {6, 6}, {4, 6}}}};
  const Occluders o(m);
  EXPECT_TRUE(o.sees({1, 4}, {9, 4}));   // along the square's bottom edge
  EXPECT_FALSE(o.sees({1, 5}, {9, 5}));  // straight through it
  EXPECT_TRUE(o.sees({3, 3}, {7, 3}));   // below it
  EXPECT_FALSE(o.sees({2, 8}, {8, 2}));  // through its centre
  EXPECT_FALSE(o.sees({3, 3}, {7, 7}));  // through two corners, across the interior
  EXPECT_TRUE(o.sees({2, 6}, {4, 6}));   // ends on the vertex (4, 6)
  EXPECT_TRUE(o.sees({3, 5}, {5, 7}));   // passes exactly through (4, 6), outside
  EXPECT_FALSE(o.sees({3, 7}, {5, 5}));  // through (4, 6) into the interior
  // Leaving the boundary: a notch in the outer wall blocks the view across it.
  const Map notch{{{0, 0}, {10, 0}, {10, 10}, {6, 10}, {5, 5}, {4, 10}, {0, 10}}, {}};
  EXPECT_FALSE(Occluders(notch).sees({2, 8}, {8, 8}));
  EXPECT_TRUE(Occluders(notch).sees({2, 4}, {8, 4}));
}

}  // namespace
}  // namespace sectornav::sectors
