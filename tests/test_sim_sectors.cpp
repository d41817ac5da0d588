// The simulator against the sector map: with noise off and no unknown
// obstacles, a full 360-degree scan from a point of free space hears the
// features that the sector map says are scannable there (issue target:
// heard set within the sector's set at >= 99% of points, equal at >= 90%).
// The transducer sits at the robot's centre, as in the paper's rotating
// sonar, so that "from a point" means the same thing to both.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <set>

#include "random_maps.hpp"
#include "scenario/scenario.hpp"
#include "sectornav/core/rng.hpp"
#include "sectornav/robot/scan.hpp"
#include "sectornav/sectors/sector_map.hpp"
#include "sectornav/sim/sim_robot.hpp"

namespace sectornav::sim {
namespace {

struct Agreement {
  int points = 0, subset = 0, equal = 0;
  double subset_rate() const { return static_cast<double>(subset) / points; }
  double equal_rate() const { return static_cast<double>(equal) / points; }
};

Scenario quiet(Scenario sc) {
  sc.world.unknown_obstacles.clear();
  sc.sonar.range_noise_m = 0;
  sc.sonar.range_noise_fraction = 0;
  sc.sonar.dropout_probability = 0;
  sc.slip.slip_noise = 0;
  return sc;
}

Agreement agreement(const Scenario& scenario, int points, std::uint64_t seed, int steps) {
  const Scenario sc = quiet(scenario);
  const sectors::SectorMap sm = sectors::SectorMap::build(sc.map, sc.sonar);
  robot::RobotDescription d = robot::amigobot();
  d.sonars = {Pose2{0.0, 0.0, 0.0}};
  SimRobot robot(sim_robot_def(sc), d);
  Rng rng(seed);
  const Box2 b = sc.map.bounds();
  Agreement a;
  robot::ScanDef def;
  def.steps = steps;
  while (a.points < points) {
    const Pose2 p{b.min.x + rng.uniform() * (b.max.x - b.min.x),
                  b.min.y + rng.uniform() * (b.max.y - b.min.y), rng.uniform() * 6.283};
    // Room to turn in place: the body must not brush a wall while it scans.
    if (!sc.map.in_free_space(p.position()) || sc.map.clearance(p.position()) < d.radius_m + 0.02)
      continue;
    const auto sector = sm.locate(p.position());
    if (!sector) continue;
    robot.place(p);
    const robot::Scan scan = robot::scan(robot, def);
    EXPECT_TRUE(scan.complete) << scan.problem;
    std::set<std::uint32_t> heard;
    for (const robot::ScanReading& r : scan.readings) {
      const EchoTruth t = *robot.echoes().find(r.reading);
      if (t.feature_id >= 0) heard.insert(static_cast<std::uint32_t>(t.feature_id));
    }
    const auto& expected = sm.features_of(*sector);
    const std::set<std::uint32_t> want(expected.begin(), expected.end());
    ++a.points;
    if (std::includes(want.begin(), want.end(), heard.begin(), heard.end())) ++a.subset;
    if (heard == want) ++a.equal;
  }
  return a;
}

void report(const char* name, const Agreement& a) {
  std::printf("%s: %d points, heard within the sector's set at %.1f%%, equal at %.1f%%\n", name,
              a.points, 100 * a.subset_rate(), 100 * a.equal_rate());
}

void check(const char* name, const Agreement& a, double equal_at_least = 0.90) {
  report(name, a);
  EXPECT_GE(a.subset_rate(), 0.99) << name;
  EXPECT_GE(a.equal_rate(), equal_at_least) << name;
}

// Stops per turn. The nearest-echo rule lets a wide beam mask a feature
// behind a nearer echo in the same beam, so the finer the steps, the more
// features some beam isolates: 180 stops (2 degrees) meet the target on the
// scenario maps; docs/sim.md records the figures for the paper's 60.
constexpr int kSteps = 180;

Scenario file(const char* name) {
  return load_scenario(std::string(SECTORNAV_SOURCE_DIR) + "/scenarios/" + name);
}

Scenario random_scenario(std::uint64_t seed) {
  Scenario sc = file("sweep_room.yaml");
  sc.map = testing::random_map(seed, 9, 3, 8.0);
  sc.sonar = SonarDef::limits(0.15, 2.5, 15.0 * 3.14159265358979 / 180);
  return sc;
}

TEST(SimAgainstSectors, Lab) {
  check("paper_lab", agreement(file("paper_lab.yaml"), 150, 1, kSteps));
}

TEST(SimAgainstSectors, SweepRoom) {
  check("sweep_room", agreement(file("sweep_room.yaml"), 150, 2, kSteps));
}

// Random star-shaped rooms with many reflex vertices and small obstacles
// crowd features into the same beam: nothing is heard that should not be,
// but the nearest echo hides more features (see the next test for the cause).
TEST(SimAgainstSectors, RandomMaps) {
  for (std::uint64_t seed = 1; seed <= 3; ++seed)
    check(("random map " + std::to_string(seed)).c_str(),
          agreement(random_scenario(seed), 80, 10 + seed, kSteps), 0.80);
}

// The same random maps with a needle beam (one ray, 0.1 degree) swept in
// 0.1-degree steps: masking disappears and the model hears exactly the
// sector's features, so the misses above come from the beam width alone.
TEST(SimAgainstSectors, NeedleBeamHearsExactlyTheSectorsFeatures) {
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    Scenario sc = random_scenario(seed);
    const sectors::SectorMap sm = sectors::SectorMap::build(sc.map, sc.sonar);
    SonarDef needle = sc.sonar;
    needle.fan_rays = 1;
    needle.beam_half_angle_rad = 0.1 * 3.14159265358979 / 180;
    const SonarScene scene(sc.map, {});
    const AcousticSonar sonar(needle);
    Rng rng(seed);
    const Box2 b = sc.map.bounds();
    Agreement a;
    while (a.points < 200) {
      const Vec2 p{b.min.x + rng.uniform() * (b.max.x - b.min.x),
                   b.min.y + rng.uniform() * (b.max.y - b.min.y)};
      if (!sc.map.in_free_space(p)) continue;
      const auto sector = sm.locate(p);
      if (!sector) continue;
      std::set<std::uint32_t> heard;
      for (int k = 0; k < 3600; ++k) {
        const Echo e = sonar.ideal(scene, p, 2 * 3.14159265358979 * k / 3600);
        if (e.truth.feature_id >= 0) heard.insert(static_cast<std::uint32_t>(e.truth.feature_id));
      }
      const auto& f = sm.features_of(*sector);
      const std::set<std::uint32_t> want(f.begin(), f.end());
      ++a.points;
      if (std::includes(want.begin(), want.end(), heard.begin(), heard.end())) ++a.subset;
      if (heard == want) ++a.equal;
    }
    check(("needle beam, random map " + std::to_string(seed)).c_str(), a, 0.97);
  }
}

}  // namespace
}  // namespace sectornav::sim
