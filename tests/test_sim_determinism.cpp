// Determinism: the same scenario and seed give the same readings and
// trajectory bit for bit — across two runs in one process and against a
// golden hash recorded on Debian 12 (g++ 12, Box2D 2.4.1). If a deliberate
// change to the simulation alters the hash, re-record it and say so in the
// commit message.

#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>

#include "scenario/scenario.hpp"
#include "sectornav/robot/scan.hpp"
#include "sectornav/sim/sim_robot.hpp"

namespace sectornav::sim {
namespace {

class Fnv1a {
 public:
  void add(const void* data, std::size_t n) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < n; ++i) h_ = (h_ ^ p[i]) * 0x100000001b3ULL;
  }
  void add(double v) { add(&v, sizeof v); }
  void add(std::int64_t v) { add(&v, sizeof v); }
  void add(const Pose2& p) {
    add(p.x_m);
    add(p.y_m);
    add(p.heading_rad);
  }
  std::uint64_t value() const { return h_; }

 private:
  std::uint64_t h_ = 0xcbf29ce484222325ULL;
};

// A minute of driving around the lab with noise, slip and all sonars, then a
// scan; everything the robot reports and the truth go into the hash.
std::uint64_t run(std::uint64_t seed) {
  Scenario sc = load_scenario(std::string(SECTORNAV_SOURCE_DIR) + "/scenarios/paper_lab.yaml");
  sc.sim.seed = seed;
  sc.slip.slip_noise = 0.02;
  SimRobot robot(sim_robot_def(sc));
  Fnv1a h;
  auto record = [&](const std::vector<robot::SonarReading>& readings) {
    for (const robot::SonarReading& r : readings) {
      h.add(std::int64_t{r.sonar});
      h.add(r.range_m.value_or(-1.0));
      h.add(r.t_s);
      h.add(r.odometry);
      const EchoTruth truth = *robot.echoes().find(r);
      h.add(std::int64_t{static_cast<int>(truth.source)});
      h.add(std::int64_t{truth.feature_id});
    }
  };
  const double commands[][2] = {{0.3, 0.0}, {0.2, 0.8}, {0.0, -1.5}, {0.5, 0.2}, {0.1, -0.6}};
  for (int k = 0; k < 60; ++k) {
    const auto& c = commands[k % 5];
    robot.command_velocity(c[0], c[1]);
    robot.wait_until(robot.now() + 1.0);
    h.add(robot.true_pose());
    h.add(robot.odometry().pose);
    record(robot.take_sonar());
  }
  robot.stop();
  const robot::Scan scan = robot::scan(robot);
  for (const robot::ScanReading& r : scan.readings) record({r.reading});
  h.add(robot.true_pose());
  return h.value();
}

TEST(SimDeterminism, SameSeedSameRunBitForBit) {
  EXPECT_EQ(run(7), run(7));
  EXPECT_NE(run(7), run(8));
}

// A regression pin, not a proof of correctness: recorded after the robot's
// shell was inset by Box2D's contact skins (the robot used to stop 2 cm short
// of walls). A change of this value means the simulation changed: say why in
// the commit that updates it. SameSeedSameRunBitForBit tests determinism
// itself; that the simulation is right is tested against analytic values in
// test_drive.cpp (odometry, UMBmark errors, slip) and test_sonar.cpp (echo
// ranges and incidence), and against the sectors in test_sim_sectors.cpp.
TEST(SimDeterminism, GoldenHash) {
  EXPECT_EQ(run(1), 0x3733f9373f50c2a7ULL) << std::hex << "hash 0x" << run(1);
}

}  // namespace
}  // namespace sectornav::sim
