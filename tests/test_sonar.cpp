// The acoustic sonar model against analytic geometry: incidence limit, corner
// retroreflection, blanking and maximum range, occlusion, two-wall ghosts.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "scenario/scenario.hpp"
#include "sectornav/sim/acoustic_sonar.hpp"
#include "sectornav/sim/sim_robot.hpp"

namespace sectornav::sim {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

Map square_room(double side) {
  return Map({{0, 0}, {side, 0}, {side, side}, {0, side}}, {});
}

SonarDef sonar(int rays, double half_deg = 15, double incidence_deg = 15) {
  SonarDef s = SonarDef::limits(0.1, 3.0, incidence_deg * kDeg);
  s.fan_rays = rays;
  s.beam_half_angle_rad = half_deg * kDeg;
  return s;
}

// Facing the right wall of a 4 m room from its middle, turned by a from the
// wall's normal: a single ray echoes exactly up to max_incidence; a fan of
// half-width h echoes up to max_incidence + h.
TEST(Sonar, IncidenceLimitOfASingleRayAndOfTheFan) {
  const SonarScene scene(square_room(4.0), {});
  for (double a_deg = 0; a_deg <= 40.0; a_deg += 1.0) {
    const double a = a_deg * kDeg;
    const Vec2 p{2.5, 2.0};
    const Echo one = AcousticSonar(sonar(1)).ideal(scene, p, a);
    if (a_deg <= 14.0) {
      ASSERT_TRUE(one.range_m) << a_deg;
      EXPECT_NEAR(*one.range_m, 1.5 / std::cos(a), 1e-9) << a_deg;
      EXPECT_EQ(one.truth.source, EchoSource::Wall);
      EXPECT_EQ(one.truth.feature_id, 1);  // the right wall: edge 1 of the boundary
    } else if (a_deg >= 16.0) {
      EXPECT_FALSE(one.range_m && one.truth.source == EchoSource::Wall && one.truth.feature_id == 1)
          << a_deg;
    }
    const Echo fan = AcousticSonar(sonar(31, 15)).ideal(scene, p, a);
    const bool heard = fan.range_m && fan.truth.feature_id == 1;
    if (a_deg <= 29.0) {
      EXPECT_TRUE(heard) << a_deg;
      // The nearest echoing ray of the fan is the one nearest to the normal.
      const double best = std::max(0.0, a - 15 * kDeg);
      EXPECT_NEAR(*fan.range_m, 1.5 / std::cos(best), 0.02) << a_deg;
    }
    if (a_deg >= 31.0) {
      EXPECT_FALSE(heard) << a_deg;
    }
  }
}

// The whole robot: an AmigoBot whose front-right transducer (15 deg) squarely
// faces a wall hears it; turned 20 deg further with a one-ray beam, it does not.
TEST(Sonar, SimulatedRobotFacingAWall) {
  Scenario sc = parse_scenario(R"(units: m
map: {boundary: [[0,0],[4,0],[4,4],[0,4]]}
robot: {start: [2, 2, 0], goal: [1, 1]}
sonar: {min_range: 0.1, max_range: 3, max_incidence: 15, fan_rays: 1, dropout: 0,
        range_noise: 0, range_noise_fraction: 0}
)",
                               "wall.yaml");
  SimRobot robot(sim_robot_def(sc));
  for (const double extra_deg : {0.0, 10.0, 14.0, 16.0, 20.0, 40.0}) {
    // Transducer 2 points 15 deg left of the heading; aim it along +x, then turn.
    robot.place({2.0, 2.0, (-15.0 + extra_deg) * kDeg});
    const Echo e = robot.world().fire(2, true);
    const bool heard = e.range_m && e.truth.feature_id == 1;
    EXPECT_EQ(heard, extra_deg <= 15.0) << extra_deg;
  }
}

// A transducer on the bisector of a 90-degree corner sees both walls at 45
// degrees (no direct echo) and hears the corner at its exact distance.
TEST(Sonar, ConcaveCornerIsARetroreflector) {
  const Map room = square_room(4.0);
  const SonarScene scene(room, {});
  const AcousticSonar s(sonar(9));
  for (const double d : {0.5, 1.0, 2.0}) {
    const Vec2 p = Vec2{4, 4} - Vec2{1, 1} * (d / std::sqrt(2.0));
    const Echo e = s.ideal(scene, p, 45 * kDeg);
    ASSERT_TRUE(e.range_m) << d;
    EXPECT_NEAR(*e.range_m, d, 1e-9);
    EXPECT_EQ(e.truth.source, EchoSource::Corner);
    EXPECT_EQ(e.truth.feature_id, 4 + 2);  // walls 0-3, then corners of vertices 0..3
  }
  // A convex corner (of an obstacle, seen diagonally) is no retroreflector.
  const Map with_box({{0, 0}, {6, 0}, {6, 6}, {0, 6}}, {{{3, 3}, {4, 3}, {4, 4}, {3, 4}}});
  const SonarScene box_scene(with_box, {});
  const Echo e = s.ideal(box_scene, {2.0, 2.0}, 45 * kDeg);
  EXPECT_FALSE(e.range_m && e.truth.source == EchoSource::Corner);
}

// Echoes from nearer than min_range are lost in the blanking interval; none
// come from beyond max_range.
TEST(Sonar, BlankingAndMaximumRange) {
  const SonarScene scene(square_room(4.0), {});
  const AcousticSonar s(sonar(1));
  for (double d = 0.02; d < 3.9; d += 0.02) {
    const Echo e = s.ideal(scene, {4.0 - d, 2.0}, 0.0);
    if (d < 0.1 - 1e-9 || d > 3.0 + 1e-9) {
      EXPECT_FALSE(e.range_m) << d;
    } else if (d > 0.1 + 1e-9 && d < 3.0 - 1e-9) {
      ASSERT_TRUE(e.range_m && std::abs(*e.range_m - d) < 1e-9) << d;
    }
  }
}

// An obstacle between the transducer and a wall hides the wall; an unknown
// round obstacle echoes at its surface and hides what is behind it.
TEST(Sonar, OcclusionByKnownAndUnknownObstacles) {
  const Map room({{0, 0}, {6, 0}, {6, 4}, {0, 4}}, {{{2, 1.5}, {2.5, 1.5}, {2.5, 2.5}, {2, 2.5}}});
  const AcousticSonar s(sonar(1, 15, 15));
  {
    const SonarScene scene(room, {});
    const Echo e = s.ideal(scene, {1.0, 2.0}, 0.0);
    ASSERT_TRUE(e.range_m);
    EXPECT_NEAR(*e.range_m, 1.0, 1e-9);  // the obstacle's face, not the far wall
    EXPECT_EQ(e.truth.source, EchoSource::Wall);
    EXPECT_GE(e.truth.feature_id, 4);  // an obstacle wall
    // The corner (6, 4) is hidden from behind the obstacle's shadow...
    const Echo hidden = AcousticSonar(sonar(1, 2)).ideal(scene, {1.0, 0.9}, bearing({5.0, 3.1}));
    EXPECT_FALSE(hidden.range_m && hidden.truth.source == EchoSource::Corner);
  }
  sim::WorldDef world;
  sim::UnknownObstacle can;
  can.shape = sim::UnknownObstacle::Shape::Circle;
  can.center = {4.0, 1.0};
  can.radius_m = 0.2;
  world.unknown_obstacles.push_back(can);
  const SonarScene scene(Map({{0, 0}, {6, 0}, {6, 4}, {0, 4}}, {}), world);
  const Echo e = s.ideal(scene, {4.0, 2.5}, -90 * kDeg);
  ASSERT_TRUE(e.range_m);
  EXPECT_NEAR(*e.range_m, 1.3, 1e-9);
  EXPECT_EQ(e.truth.source, EchoSource::UnknownObstacle);
  EXPECT_EQ(e.truth.feature_id, -1);
}

// A beam that strikes a 45-degree wall reflects onto a wall it meets square:
// the reading is a ghost at the length of the bounced path (2 + 3 m), longer
// than anything in the beam's direction. Without bounces it is lost.
TEST(Sonar, TwoWallBounceGivesAGhost) {
  const Map room({{0, 0}, {4, 0}, {4, 5}, {3, 5}, {0, 2}}, {});
  const SonarScene scene(room, {});
  SonarDef def = sonar(1);
  def.max_range_m = 6.0;
  const Echo e = AcousticSonar(def).ideal(scene, {1.0, 1.0}, 90 * kDeg);
  ASSERT_TRUE(e.range_m);
  EXPECT_NEAR(*e.range_m, 5.0, 1e-9);
  EXPECT_EQ(e.truth.source, EchoSource::Ghost);
  def.max_bounces = 0;
  EXPECT_FALSE(AcousticSonar(def).ideal(scene, {1.0, 1.0}, 90 * kDeg).range_m);
  def.max_bounces = 2;
  def.max_range_m = 4.9;  // the bounced path is longer than the range
  EXPECT_FALSE(AcousticSonar(def).ideal(scene, {1.0, 1.0}, 90 * kDeg).range_m);
}

// Range noise has the configured spread and dropouts the configured rate.
TEST(Sonar, NoiseAndDropoutStatistics) {
  const SonarScene scene(square_room(4.0), {});
  SonarDef def = sonar(1);
  def.range_noise_m = 0.01;
  def.range_noise_fraction = 0.02;
  def.dropout_probability = 0.1;
  const AcousticSonar s(def);
  Rng rng(7);
  const int n = 20000;
  int dropped = 0;
  double sum = 0, sum2 = 0;
  int m = 0;
  for (int i = 0; i < n; ++i) {
    const Echo e = s.fire(scene, {2.0, 2.0}, 0.0, rng);  // wall at 2 m
    if (!e.range_m) {
      ++dropped;
      continue;
    }
    sum += *e.range_m - 2.0;
    sum2 += (*e.range_m - 2.0) * (*e.range_m - 2.0);
    ++m;
  }
  EXPECT_NEAR(dropped / double(n), 0.1, 0.01);
  const double mean = sum / m, sd = std::sqrt(sum2 / m - mean * mean);
  EXPECT_NEAR(mean, 0.0, 0.002);
  EXPECT_NEAR(sd, 0.01 + 0.02 * 2.0, 0.003);
}

// The grid-accelerated cast agrees with a brute-force scan of every reflector.
TEST(Sonar, GridCastMatchesBruteForce) {
  const Scenario sc =
      load_scenario(std::string(SECTORNAV_SOURCE_DIR) + "/scenarios/paper_lab.yaml");
  const SonarScene scene(sc.map, sc.world);
  Rng rng(3);
  const Box2 b = sc.map.bounds();
  int checked = 0;
  for (int i = 0; i < 5000; ++i) {
    const Vec2 o{b.min.x + rng.uniform() * (b.max.x - b.min.x),
                 b.min.y + rng.uniform() * (b.max.y - b.min.y)};
    if (!sc.map.in_free_space(o)) continue;
    const double a = rng.uniform() * 2 * std::numbers::pi;
    const Vec2 d{std::cos(a), std::sin(a)};
    double best = 4.0;
    int best_k = -1;
    for (int k = 0; k < static_cast<int>(scene.reflectors().size()); ++k) {
      const Reflector& r = scene.reflectors()[k];
      const Vec2 e = r.b - r.a;
      const double den = cross(d, e);
      if (den == 0) continue;
      const double t = cross(r.a - o, e) / den, s = cross(r.a - o, d) / den;
      if (t > 1e-9 && t < best && s >= 0 && s <= 1) {
        best = t;
        best_k = k;
      }
    }
    for (const RoundReflector& c : scene.rounds()) {
      const Vec2 oc = o - c.center;
      const double bb = dot(oc, d), disc = bb * bb - (dot(oc, oc) - c.radius_m * c.radius_m);
      if (disc >= 0 && -bb - std::sqrt(disc) > 1e-9 && -bb - std::sqrt(disc) < best) {
        best = -bb - std::sqrt(disc);
        best_k = -1;
      }
    }
    const auto hit = scene.cast(o, d, 4.0);
    ASSERT_EQ(hit.has_value(), best < 4.0);
    if (hit) {
      EXPECT_NEAR(hit->distance_m, best, 1e-9);
      EXPECT_EQ(hit->reflector, best_k);
    }
    ++checked;
  }
  EXPECT_GT(checked, 1000);
}

}  // namespace
}  // namespace sectornav::sim
