// Regions of constant depth from scans: hand-built scans with known groups,
// and a noise-free simulated scan in a rectangular room against the walls'
// perpendicular distances and normal bearings.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "scenario/scenario.hpp"
#include "sectornav/nav/scan_features.hpp"
#include "sectornav/robot/scan.hpp"
#include "sectornav/sim/sim_robot.hpp"

namespace sectornav::nav {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

robot::Scan hand_scan(const std::vector<std::pair<double, double>>& bearing_deg_range) {
  robot::Scan s;
  for (const auto& [b, r] : bearing_deg_range) {
    robot::ScanReading x;
    x.bearing_rad = wrap_angle(b * kDeg);
    if (r > 0) x.reading.range_m = r;
    s.readings.push_back(x);
  }
  return s;
}

TEST(ScanFeatures, GroupsConstantDepthAndRejectsShortGroups) {
  // A region of 5 readings at 2 m (bearings 10..30), an isolated reading, a
  // region of 2 readings (too short), and a region across the +-180 seam.
  const auto f = extract_features(hand_scan({{10, 2.00},
                                             {15, 2.01},
                                             {20, 1.99},
                                             {25, 2.00},
                                             {30, 2.02},
                                             {60, 1.2},
                                             {90, 3.0},
                                             {95, 3.01},
                                             {170, 1.5},
                                             {175, 1.5},
                                             {180, 1.51},
                                             {-175, 1.5},
                                             {-170, 1.49},
                                             {-100, -1}}));
  ASSERT_EQ(f.size(), 2u);
  EXPECT_NEAR(f[0].range_m, 2.00, 1e-9);
  EXPECT_NEAR(f[0].bearing_rad, 20 * kDeg, 1e-9);
  EXPECT_NEAR(f[0].width_rad(), 20 * kDeg, 1e-9);
  EXPECT_EQ(f[0].readings, 5);
  EXPECT_NEAR(f[1].range_m, 1.5, 1e-9);
  EXPECT_NEAR(std::abs(wrap_angle(f[1].bearing_rad - std::numbers::pi)), 0.0, 1e-9);
  EXPECT_NEAR(f[1].width_rad(), 20 * kDeg, 1e-9);
}

// A wall 1 m away seen with a narrow beam at every bearing from -60 to +60
// degrees about its normal (the ray model): the range d / cos(theta) creeps
// by under 7 % between neighbours, so a region grown by neighbours alone
// chains over most of the wall. With constant depth every region's ranges
// stay within the tolerance of its nearest: the region at the normal holds
// the wall's distance and is at most as wide as cos(theta) >= 1 / 1.07
// allows on both sides (it starts where the previous region had to end, so
// it is not centred on the normal to better than a few readings).
TEST(ScanFeatures, AnObliqueWallDoesNotChainIntoOneRegion) {
  std::vector<std::pair<double, double>> wall;
  for (int b = -60; b <= 60; b += 3) wall.emplace_back(90 + b, 1.0 / std::cos(b * kDeg));
  const auto f = extract_features(hand_scan(wall));
  ASSERT_GE(f.size(), 2u);
  const auto nearest = std::min_element(
      f.begin(), f.end(), [](const auto& a, const auto& b) { return a.range_m < b.range_m; });
  EXPECT_LE(nearest->bearing_from_rad, 90 * kDeg);
  EXPECT_GE(nearest->bearing_to_rad, 90 * kDeg);
  EXPECT_NEAR(nearest->bearing_rad, 90 * kDeg, 6 * kDeg);
  EXPECT_NEAR(nearest->range_m, 1.0, 0.02);
  const double half = std::acos(1.0 / 1.07);  // 20.9 deg
  EXPECT_LE(nearest->width_rad(), 2 * half + 1e-9);
  for (const auto& x : f) {  // no region spans more than the tolerance
    const double lo = x.range_m;
    EXPECT_LE(x.width_rad(), 2 * std::acos(lo / (1.07 * lo + 0.03)) + 3 * kDeg);
  }
  RcdDef chained;
  chained.constant_depth = false;
  const auto c = extract_features(hand_scan(wall), chained);
  ASSERT_EQ(c.size(), 1u);
  EXPECT_GT(c[0].width_rad(), 90 * kDeg);
}

TEST(ScanFeatures, NoEchoAndRangeJumpsSplitRegions) {
  const auto f = extract_features(hand_scan({{0, 1.0},
                                             {5, 1.0},
                                             {10, 1.0},
                                             {15, -1},
                                             {20, 1.0},
                                             {25, 1.0},
                                             {30, 1.0},
                                             {35, 1.5},
                                             {40, 1.5},
                                             {45, 1.5}}));
  ASSERT_EQ(f.size(), 3u);
  EXPECT_NEAR(f[0].bearing_rad, 5 * kDeg, 1e-9);
  EXPECT_NEAR(f[1].bearing_rad, 25 * kDeg, 1e-9);
  EXPECT_NEAR(f[2].range_m, 1.5, 1e-9);
}

// Two transducers of each stop look along the same bearings from different
// places: one hears a near wall (0.6 m), the other a far corner (1.1 m). The
// readings alternate in bearing order, and each feature is one region.
TEST(ScanFeatures, InterleavedReadingsOfTwoFeaturesGiveTwoRegions) {
  std::vector<std::pair<double, double>> readings;
  for (int b = 0; b <= 30; ++b) readings.emplace_back(b, b % 2 ? 1.1 : 0.6);
  const auto f = extract_features(hand_scan(readings));
  ASSERT_EQ(f.size(), 2u);
  const MeasuredFeature& near = f[0].range_m < f[1].range_m ? f[0] : f[1];
  const MeasuredFeature& far = f[0].range_m < f[1].range_m ? f[1] : f[0];
  EXPECT_NEAR(near.range_m, 0.6, 1e-9);
  EXPECT_NEAR(far.range_m, 1.1, 1e-9);
  EXPECT_EQ(near.readings, 16);
  EXPECT_EQ(far.readings, 15);
  EXPECT_NEAR(near.bearing_rad, 15 * kDeg, 1e-9);
  EXPECT_NEAR(far.bearing_rad, 15 * kDeg, 1e-9);
}

// Near a wall, transducers on either side of the robot read it some
// centimetres apart: after a reading that does not link to the open track,
// two tracks run side by side (1.00 m and 1.06 m, each reading nearer in
// range to its own). They are one region.
TEST(ScanFeatures, SideBySideTracksOfOneFeatureMerge) {
  std::vector<std::pair<double, double>> readings{{0, 1.00}, {1, 1.09}};
  for (int b = 2; b <= 30; ++b) readings.emplace_back(b, b % 2 ? 1.06 : 1.00);
  const auto f = extract_features(hand_scan(readings));
  ASSERT_EQ(f.size(), 1u);
  EXPECT_EQ(f[0].readings, 31);
  EXPECT_NEAR(f[0].width_rad(), 30 * kDeg, 1e-9);
  EXPECT_NEAR(f[0].range_m, 1.00, 1e-9);  // the median of 16 at 1.00, 14 at 1.06, one at 1.09
}

// A region that crosses bearing 0 while another region is open beside it.
TEST(ScanFeatures, RegionsCrossTheSeamBesideOthers) {
  std::vector<std::pair<double, double>> readings;
  for (int b = -20; b <= 20; b += 2) readings.emplace_back(b, 2.0);
  for (int b = 340; b <= 350; b += 2) readings.emplace_back(b, 0.8);  // near, to one side
  const auto f = extract_features(hand_scan(readings));
  ASSERT_EQ(f.size(), 2u);
  const MeasuredFeature& wide = f[0].readings > f[1].readings ? f[0] : f[1];
  EXPECT_EQ(wide.readings, 21);
  EXPECT_NEAR(wide.bearing_rad, 0.0, 1e-9);
  EXPECT_NEAR(wide.width_rad(), 40 * kDeg, 1e-9);
}

// A noise-free scan of the AmigoBot's eight sonars in a 4 x 3 m room: every
// wall within range shows as a region at its perpendicular distance from the
// robot, centred on the wall's normal.
TEST(ScanFeatures, SimulatedScanFindsTheWallsOfARoom) {
  const Scenario sc = parse_scenario(R"(units: m
map: {boundary: [[0,0],[4,0],[4,3],[0,3]]}
robot: {start: [1.5, 1.2, 0.3], goal: [2, 2]}
sonar: {min_range: 0.1, max_range: 3, max_incidence: 15, dropout: 0, range_noise: 0,
        range_noise_fraction: 0}
slip: {slip_noise: 0}
)",
                                     "room.yaml");
  sim::SimRobot robot(sim_robot_def(sc));
  const robot::Scan scan = robot::scan(robot);
  ASSERT_TRUE(scan.complete);
  const auto f = extract_features(scan);
  struct Wall {
    double distance, bearing_deg;
  };
  for (const Wall w : {Wall{1.2, -90}, Wall{1.5, 180}, Wall{1.8, 90}, Wall{2.5, 0}}) {
    bool found = false;
    for (const MeasuredFeature& m : f)
      if (std::abs(m.range_m - w.distance) < 0.03 &&
          std::abs(wrap_angle(m.bearing_rad - w.bearing_deg * kDeg)) < 8 * kDeg)
        found = true;
    EXPECT_TRUE(found) << "wall at " << w.distance << " m, bearing " << w.bearing_deg;
  }
  // Besides the four walls: the three corners within range and ghosts (a
  // ghost from a two-wall bounce is a region of constant depth too), no more
  // than a few.
  EXPECT_LE(f.size(), 10u);
  for (const MeasuredFeature& m : f)
    std::printf("region: %.3f m at %.1f deg, %.1f deg wide, %d readings\n", m.range_m,
                m.bearing_rad / kDeg, m.width_rad() / kDeg, m.readings);
}

}  // namespace
}  // namespace sectornav::nav
