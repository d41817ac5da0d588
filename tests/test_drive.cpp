// The drive and slip model through the simulated robot: odometry against the
// true motion on normal and slippery floors, systematic wheel errors against
// their analytic effect, and collisions.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "scenario/scenario.hpp"
#include "sectornav/robot/motion.hpp"
#include "sectornav/sim/sim_robot.hpp"

namespace sectornav::sim {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// A 20 m hall; `extra` adds or overrides sections.
Scenario hall(const std::string& extra = "") {
  return parse_scenario(R"(units: m
map: {boundary: [[0,0],[20,0],[20,6],[0,6]]}
robot: {start: [2, 3, 0], goal: [18, 3]}
sonar: {min_range: 0.1, max_range: 3, max_incidence: 15}
)" + extra,
                        "hall.yaml");
}

double odometry_distance(SimRobot& r, const Pose2& from) {
  return norm(r.odometry().pose.position() - from.position());
}

// On a normal floor without random slip, odometry follows the truth to
// within a millimetre over 4 m.
TEST(Drive, OdometryIsExactOnAGrippyFloorWithoutNoise) {
  SimRobot r(sim_robot_def(hall("slip: {slip_noise: 0}\n")));
  const Pose2 start = r.true_pose();
  r.command_velocity(0.5, 0.0);
  r.wait_until(8.0);
  r.stop();
  r.wait_until(11.0);
  const double truth = norm(r.true_pose().position() - start.position());
  EXPECT_GT(truth, 3.0);
  EXPECT_NEAR(odometry_distance(r, start), truth, 1e-3);
  EXPECT_NEAR(r.true_pose().heading_rad, 0.0, 1e-4);
}

// Full throttle on a slippery patch: the wheels spin, so odometry claims
// more distance than the robot covered; the same drive on the normal floor
// does not.
TEST(Drive, FullThrottleOnALowFrictionPatchOverestimatesDistance) {
  SimRobot icy(sim_robot_def(hall(R"(slip:
  slip_noise: 0
  floor_patches:
    - {polygon: [[0,0],[20,0],[20,6],[0,6]], friction: 0.02}
)")));
  SimRobot dry(sim_robot_def(hall("slip: {slip_noise: 0}\n")));
  for (SimRobot* r : {&icy, &dry}) {
    r->command_wheels(1.0, 1.0);
    r->wait_until(2.0);
    r->stop();
    r->wait_until(12.0);  // slides to a stop
  }
  const Pose2 start = hall().robot.start;
  const double icy_true = norm(icy.true_pose().position() - start.position());
  const double icy_odom = odometry_distance(icy, start);
  const double dry_true = norm(dry.true_pose().position() - start.position());
  EXPECT_GT(icy_odom, icy_true * 1.2) << "odometry " << icy_odom << " truth " << icy_true;
  EXPECT_NEAR(odometry_distance(dry, start), dry_true, 2e-3);
  // The slipping robot accelerated no faster than friction allows: a <= mu g.
  EXPECT_LT(icy_true, 0.5 * 0.02 * 9.81 * 2.0 * 2.0 + 0.5 * 1.0 * 1.0 / (0.02 * 9.81) + 0.05);
}

// Ed != 1: the right wheel is larger, so equal wheel speeds curve the true
// path to the left by (r_R - r_L) / r * s / b, while odometry says straight.
TEST(Drive, WheelDiameterErrorCurvesTheTruePath) {
  const double ed = 1.01;
  SimRobot r(sim_robot_def(hall("slip: {slip_noise: 0, wheel_diameter_ratio: 1.01}\n")));
  r.command_wheels(0.4, 0.4);
  r.wait_until(10.0);
  r.stop();
  r.wait_until(12.0);
  const robot::Odometry o = r.odometry();
  EXPECT_NEAR(o.pose.heading_rad, 0.0, 1e-5);  // Box2D works in single precision
  EXPECT_NEAR(o.pose.y_m, 3.0, 1e-5);
  const double s = o.pose.x_m - 2.0;  // odometry distance = mean wheel rotation * r
  const double d = r.description().wheel_base_m;
  const double expected = 2.0 * (ed - 1.0) / (ed + 1.0) * s / d;  // (r_R - r_L) / r_nominal * s / b
  EXPECT_NEAR(r.true_pose().heading_rad, expected, 0.03 * expected);
  EXPECT_GT(r.true_pose().y_m, 3.1);
}

// Eb != 1: odometry's turns are off by the wheelbase ratio.
TEST(Drive, WheelbaseErrorScalesTurns) {
  SimRobot r(sim_robot_def(hall("slip: {slip_noise: 0, wheelbase_ratio: 1.05}\n")));
  const robot::MotionResult m = robot::turn_by(r, 90 * kDeg);
  ASSERT_TRUE(m.ok());
  EXPECT_NEAR(r.odometry().pose.heading_rad, 90 * kDeg, 0.005);
  EXPECT_NEAR(r.true_pose().heading_rad, 90 * kDeg / 1.05, 0.005);
}

// Driving into a wall: the body stops at the wall, the motors stall and the
// robot reports it; the wheels do not tunnel through.
TEST(Drive, CollisionStopsTheRobotAndSetsTheStallFlag) {
  Scenario sc = hall("slip: {slip_noise: 0}\n");
  SimRobot r(sim_robot_def(sc));
  r.place({18.0, 3.0, 0.0});
  r.command_velocity(0.3, 0.0);
  bool stalled = false;
  double stalled_at = 0.0;
  while (r.now() < 20.0 && !stalled) {
    r.wait_until(r.now() + 0.05);
    if (r.odometry().stalled()) {
      stalled = true;
      stalled_at = r.now();
    }
  }
  ASSERT_TRUE(stalled);
  const Pose2 p = r.true_pose();
  // The front of the body (165 mm ahead of the axle) is at the wall.
  EXPECT_NEAR(p.x_m, 20.0 - 0.165, 0.03);
  EXPECT_LT(stalled_at, (20.0 - 0.165 - 18.0) / 0.3 + 3.0);
  // Odometry does not keep counting once the wheels are blocked.
  const double odom_x = r.odometry().pose.x_m;
  r.wait_until(r.now() + 2.0);
  EXPECT_NEAR(r.odometry().pose.x_m, odom_x, 0.01);
  EXPECT_TRUE(r.odometry().stalled());
  r.stop();
  r.wait_until(r.now() + 1.0);
  EXPECT_FALSE(r.odometry().stalled());
}

// A fast turn on a slippery floor skids sideways: the true path leaves the
// arc that odometry integrates.
TEST(Drive, FastTurnOnASlipperyFloorSkids) {
  auto run = [](const std::string& slip) {
    SimRobot r(sim_robot_def(hall(slip)));
    r.command_velocity(1.0, 3.0);
    r.wait_until(3.0);
    return norm(r.true_pose().position() - r.odometry().pose.position());
  };
  EXPECT_LT(run("slip: {slip_noise: 0}\n"), 0.01);
  EXPECT_GT(run("slip: {slip_noise: 0, friction: 0.15}\n"), 0.1);
}

}  // namespace
}  // namespace sectornav::sim
