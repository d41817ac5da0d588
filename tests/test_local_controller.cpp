// The local controller (VFH+) against geometry worked out by hand: a free
// way is taken as it is; an obstacle on the way is passed at the robot's
// radius and safety, on the side of least turning; a doorway's gap is found
// when the target lies beside it; hysteresis keeps a sector's state in the
// band between the thresholds; a robot hemmed in gets no direction. Every
// chosen direction is also checked with a brute-force clearance: the
// straight line along it keeps the robot's disc off every point.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "sectornav/nav/local_controller.hpp"

namespace sectornav::nav {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kRadius = 0.15;

// Least distance from the points to the ray from o along `direction`, up to `reach`.
double ray_clearance(Vec2 o, double direction, const std::vector<VfhPoint>& points, double reach) {
  const Vec2 d{std::cos(direction), std::sin(direction)};
  double best = 1e300;
  for (const VfhPoint& q : points) {
    const double along = std::clamp(dot(q.p - o, d), 0.0, reach);
    best = std::min(best, norm(q.p - (o + d * along)));
  }
  return best;
}

// Points every 2 cm along the segment [a, b].
void wall(std::vector<VfhPoint>& out, Vec2 a, Vec2 b) {
  const int n = static_cast<int>(std::ceil(norm(b - a) / 0.02));
  for (int k = 0; k <= n; ++k) out.push_back({a + (b - a) * (static_cast<double>(k) / n), 1.0});
}

TEST(VfhPlus, AFreeWayIsTakenAsItIs) {
  VfhPlus vfh(kRadius);
  const auto c = vfh.choose({0, 0, 0.3}, 0.4, {});
  ASSERT_TRUE(c.has_value());
  EXPECT_TRUE(c->target_free);
  EXPECT_DOUBLE_EQ(c->direction_rad, 0.4);
  EXPECT_DOUBLE_EQ(c->density, 0.0);
  // A point behind the robot does not change that either.
  const auto d = vfh.choose({0, 0, 0.0}, 0.0, {{{-0.5, 0.0}, 1.0}});
  ASSERT_TRUE(d.has_value());
  EXPECT_TRUE(d->target_free);
  EXPECT_DOUBLE_EQ(d->direction_rad, 0.0);
}

// A box 0.5 m straight ahead: the way round passes it at the robot's radius
// and safety, turning no more than needed (a wide valley's candidate lies
// `wide`/2 sectors in from the enlarged obstacle's edge).
TEST(VfhPlus, AnObstacleOnTheWayIsPassedAtTheRobotsRadius) {
  VfhPlus vfh(kRadius);
  std::vector<VfhPoint> box;
  wall(box, {0.5, -0.1}, {0.5, 0.1});
  const auto c = vfh.choose({0, 0, 0}, 0.0, box);
  ASSERT_TRUE(c.has_value());
  EXPECT_FALSE(c->target_free);
  const double enlarged = kRadius + vfh.def().safety_m;
  const double width = 2.0 * std::numbers::pi / vfh.def().sectors;
  // The box's corners bound the blocked cone: each point blocks the
  // directions within asin(enlarged / d) of its bearing.
  double edge = 0.0;
  for (const VfhPoint& q : box)
    edge = std::max(edge, std::abs(bearing(q.p)) + std::asin(enlarged / norm(q.p)));
  EXPECT_GE(std::abs(c->direction_rad), edge - 1e-9);
  EXPECT_LE(std::abs(c->direction_rad), edge + (vfh.def().wide / 2 + 2) * width);
  EXPECT_GE(ray_clearance({0, 0}, c->direction_rad, box, 2.0), enlarged - 1e-9);
  // The same box mirrored gives the mirrored choice's side when the target
  // leans that way: the least turning wins.
  VfhPlus left(kRadius);
  const auto l = left.choose({0, 0, 0}, 3 * kDeg, box);
  ASSERT_TRUE(l.has_value());
  EXPECT_GT(l->direction_rad, 0.0);
  VfhPlus right(kRadius);
  const auto r = right.choose({0, 0, 0}, -3 * kDeg, box);
  ASSERT_TRUE(r.has_value());
  EXPECT_LT(r->direction_rad, 0.0);
}

// A wall at x = 0.8 with a 0.6 m gap about y = 0: a target through the wall
// beside the gap is blocked, and the choice goes through the gap with the
// disc clear of both jambs.
TEST(VfhPlus, TheGapOfADoorwayIsFound) {
  VfhPlus vfh(kRadius);
  std::vector<VfhPoint> points;
  wall(points, {0.8, -2.0}, {0.8, -0.3});
  wall(points, {0.8, 0.3}, {0.8, 2.0});
  const auto c = vfh.choose({0, 0, 0}, 40 * kDeg, points);
  ASSERT_TRUE(c.has_value());
  EXPECT_FALSE(c->target_free);
  const double y_at_wall = 0.8 * std::tan(c->direction_rad);
  EXPECT_LT(std::abs(y_at_wall), 0.3 - (kRadius + vfh.def().safety_m));
  EXPECT_GE(ray_clearance({0, 0}, c->direction_rad, points, 1.2),
            kRadius + vfh.def().safety_m - 1e-9);
}

// One point whose weight falls between the thresholds: blocked on the first
// look (the band is taken as blocked), free once it was seen free, and
// blocked again only above the upper threshold.
TEST(VfhPlus, HysteresisKeepsASectorsStateInTheBand) {
  VfhDef d;
  VfhPlus vfh(kRadius, d);
  // Weight 1 - (r / window)^2 = 0.4, between low 0.3 and high 0.5.
  const double in_band = d.window_m * std::sqrt(0.6);
  const double free_r = d.window_m * std::sqrt(0.8);  // weight 0.2
  const double high_r = d.window_m * std::sqrt(0.4);  // weight 0.6
  const auto at = [](double r) { return std::vector<VfhPoint>{{{r, 0.0}, 1.0}}; };
  ASSERT_TRUE(vfh.choose({0, 0, 0}, 0.0, at(in_band)).has_value());
  EXPECT_TRUE(vfh.blocked()[0]);
  EXPECT_TRUE(vfh.choose({0, 0, 0}, 0.0, at(free_r))->target_free);
  EXPECT_TRUE(vfh.choose({0, 0, 0}, 0.0, at(in_band))->target_free);
  EXPECT_FALSE(vfh.choose({0, 0, 0}, 0.0, at(high_r))->target_free);
  EXPECT_FALSE(vfh.choose({0, 0, 0}, 0.0, at(in_band))->target_free);
}

TEST(VfhPlus, ARobotHemmedInGetsNoDirection) {
  VfhPlus vfh(kRadius);
  std::vector<VfhPoint> ring;
  for (int k = 0; k < 36; ++k)
    ring.push_back({Vec2{std::cos(k * 10 * kDeg), std::sin(k * 10 * kDeg)} * 0.3, 1.0});
  EXPECT_FALSE(vfh.choose({0, 0, 0}, 0.0, ring).has_value());
  // Open the ring on one side wide enough for the disc: that side is taken.
  std::vector<VfhPoint> open;
  for (const VfhPoint& q : ring)
    if (q.p.x > -0.2) open.push_back(q);
  const auto c = vfh.choose({0, 0, 0}, 0.0, open);
  ASSERT_TRUE(c.has_value());
  EXPECT_GT(std::abs(c->direction_rad), 150 * kDeg);
}

}  // namespace
}  // namespace sectornav::nav
