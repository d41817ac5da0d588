// The sonar obstacle layer against hand-made readings in a known room: what
// the map explains gives no evidence, what it cannot gives evidence where the
// object is, echoes clear, evidence decays, contacts stay; the cone's map
// range against a brute-force fan of rays. And the roadmap's way around
// blocked spots: the grid search finds one where the roadmap has none, and
// its "no way" agrees with the flooded geometry.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "free_space_connectivity.hpp"
#include "sectornav/nav/obstacle_layer.hpp"
#include "sectornav/nav/roadmap.hpp"
#include "sectornav/robot/description.hpp"
#include "sectornav/sectors/sector_map.hpp"

namespace sectornav::nav {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

const Map& room() {
  static const Map m({{0, 0}, {6, 0}, {6, 4}, {0, 4}}, {});
  return m;
}

// A sonar with the AmigoBot's 15-degree beam (the cone of a reading) and
// range enough for the room: the layer's own max_range_m is the limit.
SonarDef sonar() {
  return SonarDef::limits(0.1, 5.0, 15 * kDeg);
}

// A reading from `from` along `axis` that ends at `range`.
bool read(ObstacleLayer& l, Vec2 from, double axis, double range, double t) {
  return l.add_reading({from.x, from.y, axis}, range, t, 0.0);
}

// What stands in a beam: a contact's cells, against the cone by hand — in it
// along the axis and near its edge, not beyond the range, not beside the
// cone, and gone once its evidence has decayed below the level asked.
TEST(ObstacleLayer, EvidenceInAConeIsWhatStandsInTheBeam) {
  ObstacleLayer l(room(), sonar());
  const double half = 15 * kDeg;
  EXPECT_FALSE(l.evidence_in_cone({1, 2}, 0.0, half, 3.0, 0.0, 0.1));
  l.add_contact({3, 2}, 0.1, 0.0);  // the cells within 0.1 m, all within 3 degrees of the axis
  EXPECT_TRUE(l.evidence_in_cone({1, 2}, 0.0, half, 2.5, 0.0, 0.1));
  EXPECT_FALSE(l.evidence_in_cone({1, 2}, 0.0, half, 1.8, 0.0, 0.1));        // short of it
  EXPECT_TRUE(l.evidence_in_cone({1, 2}, 13 * kDeg, half, 2.5, 0.0, 0.1));   // near the edge
  EXPECT_FALSE(l.evidence_in_cone({1, 2}, 20 * kDeg, half, 2.5, 0.0, 0.1));  // beside the cone
  EXPECT_FALSE(l.evidence_in_cone({1, 2}, std::numbers::pi, half, 2.5, 0.0, 0.1));  // behind
  // A contact's evidence halves every contact_half_life_s: far later it is
  // below any level asked for.
  const double later = 20.0 * l.def().contact_half_life_s;
  EXPECT_FALSE(l.evidence_in_cone({1, 2}, 0.0, half, 2.5, later, 0.1));
}

TEST(ObstacleLayer, AWallTheMapHasGivesNoEvidence) {
  ObstacleLayer l(room(), sonar());
  // The wall at x = 6 is 2 m from (4, 2): explained.
  for (int i = 0; i < 20; ++i) EXPECT_FALSE(read(l, {4, 2}, 0.0, 2.0, 0.1 * i));
  EXPECT_TRUE(l.confirmed(2.0).empty());
  EXPECT_EQ(l.unexplained(), 0);
}

// An object at (3, 2): readings from three places meet on it; the cells
// there are confirmed, and every confirmed cell lies near it.
TEST(ObstacleLayer, ArcsFromSeveralPlacesMeetOnTheObject) {
  ObstacleLayer l(room(), sonar());
  const Vec2 object{3.0, 2.0};
  double t = 0.0;
  for (const Vec2 from : {Vec2{1.5, 2.0}, Vec2{1.7, 1.3}, Vec2{1.7, 2.7}})
    for (int i = 0; i < 3; ++i) {
      const double axis = bearing(object - from);
      EXPECT_TRUE(read(l, from, axis, norm(object - from), t += 0.1));
    }
  const auto cells = l.confirmed(t);
  ASSERT_FALSE(cells.empty());
  for (const ObstacleCell& c : cells) EXPECT_LT(norm(c.center - object), 0.15);
  EXPECT_LT(l.nearest_confirmed(object, t, 0.5), 0.1);
}

TEST(ObstacleLayer, EvidenceDecaysAndEchoesClearIt) {
  ObstacleLayerDef d;
  d.max_range_m = 5.0;  // the wall at x = 6 is 4.5 m away
  ObstacleLayer l(room(), sonar(), d);
  for (int i = 0; i < 6; ++i) read(l, {1.5, 2.0}, 0.0, 1.5, 0.1 * i);
  ASSERT_FALSE(l.confirmed(0.6).empty());
  // Three half-lives later it no longer blocks.
  EXPECT_TRUE(l.confirmed(0.6 + 3 * d.half_life_s).empty());
  // Or at once: echoes from farther along the same line (the object left).
  ObstacleLayer m(room(), sonar(), d);
  for (int i = 0; i < 6; ++i) read(m, {1.5, 2.0}, 0.0, 1.5, 0.1 * i);
  for (int i = 0; i < 20; ++i) read(m, {1.5, 2.0}, 0.0, 4.5, 1.0 + 0.1 * i);
  EXPECT_TRUE(m.confirmed(3.0).empty());
}

TEST(ObstacleLayer, ContactsStayWhenEchoesPassThrough) {
  ObstacleLayerDef d;
  d.max_range_m = 5.0;
  ObstacleLayer l(room(), sonar(), d);
  // The same echoes clear sonar evidence at that place...
  ObstacleLayer m(room(), sonar(), d);
  for (int i = 0; i < 6; ++i) read(m, {1.5, 2.0}, 0.0, 1.5, 0.1 * i);
  for (int i = 0; i < 40; ++i) read(m, {1.5, 2.0}, 0.0, 4.5, 1.0 + 0.1 * i);
  EXPECT_TRUE(m.confirmed(5.0).empty());
  // ...but not a contact.
  l.add_contact({3.0, 2.0}, 0.05, 0.0);
  ASSERT_FALSE(l.confirmed(0.0).empty());
  for (int i = 0; i < 40; ++i) read(l, {1.5, 2.0}, 0.0, 4.5, 0.1 * i);
  EXPECT_FALSE(l.confirmed(4.0).empty());
  EXPECT_TRUE(l.confirmed(4.0 + 3 * d.contact_half_life_s).empty());
}

// What the robot watched and no longer heard is forgotten, within the
// radius only; what echoes still support stays, and so do contacts.
TEST(ObstacleLayer, WhatNoEchoSupportsAnyMoreIsForgotten) {
  ObstacleLayer l(room(), sonar());
  // A person's trail at (3, 2), last heard at t = 1; a box at (3, 3) heard
  // until t = 10; a contact at (3, 1); another trail far off at (5.5, 3.5).
  ASSERT_TRUE(l.add_region({2, 2}, 0.0, 1.0, 1.0, 0.0));
  ASSERT_TRUE(l.add_region({2, 3}, 0.0, 1.0, 10.0, 0.0));
  ASSERT_TRUE(l.add_region({5.5, 2.5}, 90 * kDeg, 1.0, 1.0, 0.0));
  l.add_contact({3, 1}, 0.05, 1.0);
  l.forget_unsupported({2.5, 2.5}, 2.0, 5.0, 10.0);
  EXPECT_TRUE(std::isinf(l.nearest_confirmed({3, 2}, 10.0, 0.2)));
  EXPECT_LT(l.nearest_confirmed({3, 3}, 10.0, 0.2), 0.1);
  EXPECT_LT(l.nearest_confirmed({3, 1}, 10.0, 0.2), 0.1);
  EXPECT_LT(l.nearest_confirmed({5.5, 3.5}, 10.0, 0.2), 0.1);
  // confirmed_within agrees with a filter of confirmed().
  std::size_t near = 0;
  for (const ObstacleCell& c : l.confirmed(10.0)) near += norm(c.center - Vec2{2.5, 2.5}) <= 1.0;
  EXPECT_EQ(l.confirmed_within({2.5, 2.5}, 10.0, 1.0).size(), near);
  EXPECT_GT(near, 0u);
}

// A region of constant depth the map cannot explain is one object at its
// centre bearing; one the map explains is nothing.
// A reading from a robot standing at `from` since `still`.
bool read_still(ObstacleLayer& l, Vec2 from, double axis, double range, double t, double still) {
  return l.add_reading({from.x, from.y, axis}, range, t, 0.0, true, still);
}

// Something stood at (3, 2) in front of a robot standing at (1.5, 2) and
// walked away: the echoes from the same place that now pass it make its cells
// traffic; the traffic is remembered for traffic_memory_s, and is nowhere else.
TEST(ObstacleLayer, WhatWasSeenToMoveOnIsTraffic) {
  ObstacleLayerDef d;
  d.max_range_m = 5.0;  // the wall at x = 6 is 4.5 m away
  ObstacleLayer l(room(), sonar(), d);
  const Vec2 from{1.5, 2.0};
  for (int i = 0; i < 6; ++i) read_still(l, from, 0.0, 1.5, 0.1 * i, 0.0);
  ASSERT_LT(l.nearest_confirmed({3.0, 2.0}, 0.6, 0.2), 0.1);
  EXPECT_FALSE(std::isfinite(l.nearest_traffic({3.0, 2.0}, 0.6, 1.0)));
  for (int i = 0; i < 20; ++i) read_still(l, from, 0.0, 4.5, 1.0 + 0.1 * i, 0.0);
  EXPECT_TRUE(l.confirmed(3.0).empty());
  EXPECT_LT(l.nearest_traffic({3.0, 2.0}, 3.0, 0.3), 0.1);
  // Only where it stood: not at the robot, not beside the beam.
  EXPECT_FALSE(std::isfinite(l.nearest_traffic(from, 3.0, 0.5)));
  EXPECT_FALSE(std::isfinite(l.nearest_traffic({3.0, 3.0}, 3.0, 0.5)));
  EXPECT_LT(l.nearest_traffic({3.0, 2.0}, 3.0 + d.traffic_memory_s - 5.0, 0.3), 0.1);
  EXPECT_FALSE(std::isfinite(l.nearest_traffic({3.0, 2.0}, 3.0 + d.traffic_memory_s + 5.0, 0.3)));
}

// The same evidence carved away by echoes from a place other than where it
// was heard (the robot moved: a reading misplaced by a belief that was off)
// is no traffic.
TEST(ObstacleLayer, WhatAnotherVantagePointClearsIsNoTraffic) {
  ObstacleLayerDef d;
  d.max_range_m = 5.0;
  ObstacleLayer l(room(), sonar(), d);
  for (int i = 0; i < 6; ++i) read_still(l, {1.5, 2.0}, 0.0, 1.5, 0.1 * i, 0.0);
  ASSERT_FALSE(l.confirmed(0.6).empty());
  // The robot has stood at (1.0, 2.0) since t = 1: echoes from there pass.
  for (int i = 0; i < 20; ++i) read_still(l, {1.0, 2.0}, 0.0, 5.0, 1.0 + 0.1 * i, 1.0);
  EXPECT_TRUE(l.confirmed(3.0).empty());
  EXPECT_FALSE(std::isfinite(l.nearest_traffic({3.0, 2.0}, 3.0, 1.0)));
}

// Where something has been seen to move, one echo past a cell clears it:
// the second person through a lane stops blocking as soon as the sonar hears
// past them; elsewhere clearing takes several echoes.
TEST(ObstacleLayer, OneEchoClearsTraffic) {
  ObstacleLayerDef d;
  d.max_range_m = 5.0;
  ObstacleLayer l(room(), sonar(), d);
  const Vec2 from{1.5, 2.0};
  const auto heard = [&](double t0) {
    for (int i = 0; i < 6; ++i) read_still(l, from, 0.0, 1.5, t0 + 0.1 * i, 0.0);
  };
  heard(0.0);
  read_still(l, from, 0.0, 4.5, 1.0, 0.0);
  EXPECT_FALSE(l.confirmed(1.0).empty());  // one echo is not enough the first time
  for (int i = 1; i < 20; ++i) read_still(l, from, 0.0, 4.5, 1.0 + 0.1 * i, 0.0);
  ASSERT_TRUE(l.confirmed(3.0).empty());
  heard(4.0);
  ASSERT_FALSE(l.confirmed(4.6).empty());
  read_still(l, from, 0.0, 4.5, 5.0, 0.0);
  EXPECT_TRUE(l.confirmed(5.0).empty());
}

TEST(ObstacleLayer, ARegionOfAScanMarksOnePlace) {
  ObstacleLayer l(room(), sonar());
  EXPECT_TRUE(l.add_region({2, 2}, 30 * kDeg, 1.0, 0.0, 0.0));
  const Vec2 expect = Vec2{2, 2} + Vec2{std::cos(30 * kDeg), std::sin(30 * kDeg)};
  const auto cells = l.confirmed(0.0);
  ASSERT_FALSE(cells.empty());
  for (const ObstacleCell& c : cells) EXPECT_LE(norm(c.center - expect), l.cell_m() + 1e-9);
  EXPECT_FALSE(l.add_region({2, 2}, 180 * kDeg, 2.0, 0.0, 0.0));  // the wall at x = 0
}

// The map's nearest wall in a cone against a dense fan of rays (the exact
// value is never larger than the fan's minimum, and within its spacing).
TEST(ObstacleLayer, MapRangeInTheConeAgreesWithAFanOfRays) {
  const Map m({{0, 0}, {6, 0}, {6, 4}, {3, 4}, {3, 3}, {2, 3}, {2, 4}, {0, 4}},
              {{{4, 1}, {4.5, 1}, {4.5, 1.5}, {4, 1.5}}});
  ObstacleLayer l(m, sonar());
  for (const Vec2 o : {Vec2{1, 1}, Vec2{3.5, 2.0}, Vec2{5, 3}})
    for (int k = 0; k < 24; ++k) {
      const double axis = k * 15 * kDeg, half = 15 * kDeg;
      double fan = 1e300;
      for (int i = -2000; i <= 2000; ++i) {
        const double a = axis + half * i / 2000.0;
        const Vec2 d{std::cos(a), std::sin(a)};
        for (const Ring& ring : m.rings())
          for (std::size_t j = 0; j < ring.size(); ++j) {
            const Vec2 p = ring[j], e = ring[(j + 1) % ring.size()] - p;
            const double den = cross(d, e);
            if (std::abs(den) < 1e-12) continue;
            const double t = cross(p - o, e) / den, u = cross(p - o, d) / den;
            if (t > 0 && u >= 0 && u <= 1) fan = std::min(fan, t);
          }
      }
      const double exact = l.map_range_in_cone(o, axis, half, 100.0);
      EXPECT_LE(exact, fan + 1e-9) << o.x << "," << o.y << " axis " << k * 15;
      EXPECT_GE(exact, fan - 0.01 * fan - 1e-3) << o.x << "," << o.y << " axis " << k * 15;
    }
}

// A corridor with a row of blocked spots across most of it: the roadmap of
// the empty corridor has no edge past them, the grid search finds the gap,
// and the way found becomes roadmap nodes; with the gap closed too, the grid
// finds nothing, as the flooded geometry says.
TEST(Roadmap, TheGridFindsTheWayAroundBlockedSpotsThatTheRoadmapLacks) {
  const Map corridor({{0, 0}, {10, 0}, {10, 2}, {0, 2}}, {});
  const sectors::SectorMap sm =
      sectors::SectorMap::build(corridor, SonarDef::limits(0.15, 2.5, 15 * kDeg));
  nav::PlannerDef def;
  const double radius = robot::amigobot().radius_m;
  Roadmap rm = Roadmap::build(corridor, sm, radius, def, 3);
  std::vector<BlockedSpot> wall;
  std::vector<testing::Disc> discs;
  for (double y = 0.05; y <= 1.25; y += 0.1) {
    wall.push_back({{5.0, y}, 0.06, 0.0});
    discs.push_back({{5.0, y}, 0.06});
  }
  rm.set_blocked(wall);
  const Vec2 from{1, 1}, to{9, 1};
  const double r = rm.free_space().radius_m();
  ASSERT_TRUE(testing::free_space_connects(corridor, {}, discs, r, from, to));
  const std::size_t before = rm.nodes().size();
  const auto path = rm.plan_or_grow(from, to);
  ASSERT_TRUE(path.has_value());
  for (std::size_t i = 0; i + 1 < path->points.size(); ++i)
    EXPECT_TRUE(rm.free_space().segment_valid(path->points[i], path->points[i + 1]));
  EXPECT_GE(rm.nodes().size(), before);
  // Closed: the spots reach the upper wall.
  for (double y = 1.35; y <= 1.96; y += 0.1) {
    wall.push_back({{5.0, y}, 0.06, 0.0});
    discs.push_back({{5.0, y}, 0.06});
  }
  rm.set_blocked(wall);
  EXPECT_FALSE(rm.grid_plan(from, to).has_value());
  EXPECT_FALSE(testing::free_space_connects(corridor, {}, discs, r, from, to));
}

}  // namespace
}  // namespace sectornav::nav
