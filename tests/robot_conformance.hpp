#pragma once
// One conformance suite for every Robot backend (STYLE.md, practice 5): a
// backend is instantiated through a factory and must behave as the Robot
// interface documents. Each backend's test file instantiates the suite:
//
//   INSTANTIATE_TEST_SUITE_P(Sim, RobotConformance, ::testing::Values(factory));

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <memory>
#include <numbers>

#include "sectornav/robot/motion.hpp"
#include "sectornav/robot/robot.hpp"
#include "sectornav/robot/scan.hpp"

namespace sectornav::robot::testing {

/// Makes a fresh backend, at rest in a place with at least 2 m of room.
struct BackendFactory {
  const char* name;
  std::function<std::unique_ptr<Robot>()> make;
};

inline std::ostream& operator<<(std::ostream& os, const BackendFactory& f) {
  return os << f.name;
}

class RobotConformance : public ::testing::TestWithParam<BackendFactory> {
 protected:
  void SetUp() override { robot_ = GetParam().make(); }
  Robot& robot() { return *robot_; }
  std::unique_ptr<Robot> robot_;
};

TEST_P(RobotConformance, DescriptionIsConsistent) {
  const RobotDescription& d = robot().description();
  EXPECT_FALSE(d.name.empty());
  EXPECT_GT(d.wheel_base_m, 0.0);
  EXPECT_GT(d.wheel_radius_m, 0.0);
  EXPECT_GT(d.max_speed_mps, 0.0);
  EXPECT_GT(d.max_rot_speed_radps, 0.0);
  EXPECT_GT(d.max_accel_mps2, 0.0);
  EXPECT_GT(d.max_rot_accel_radps2, 0.0);
  EXPECT_GE(d.footprint.size(), 3u);
  for (const Vec2 p : d.footprint) EXPECT_LE(norm(p), d.radius_m + 1e-9);
  for (const Pose2& s : d.sonars) EXPECT_LE(norm(s.position()), d.radius_m + 1e-9);
}

TEST_P(RobotConformance, WaitUntilReachesTheTimeAndTimeNeverGoesBack) {
  const double t0 = robot().now();
  robot().wait_until(t0 + 0.5);
  const double t1 = robot().now();
  EXPECT_GE(t1, t0 + 0.5 - 0.02);
  EXPECT_LT(t1, t0 + 0.5 + 0.2);
  robot().wait_until(t1 - 1.0);  // the past: returns at once
  EXPECT_GE(robot().now(), t1);
}

TEST_P(RobotConformance, ForwardCommandMovesOdometryStraight) {
  const Pose2 start = robot().odometry().pose;
  robot().command_velocity(0.2, 0.0);
  robot().wait_until(robot().now() + 3.0);
  const Odometry o = stop_and_settle(robot());
  const Pose2 rel = between(start, o.pose);
  // 3 s at 0.2 m/s less the ramps, give or take the deceleration.
  EXPECT_GT(rel.x_m, 0.5);
  EXPECT_LT(rel.x_m, 0.7);
  EXPECT_NEAR(rel.y_m, 0.0, 0.01);
  EXPECT_NEAR(rel.heading_rad, 0.0, 0.01);
  EXPECT_LT(std::abs(o.left_mps) + std::abs(o.right_mps), 0.01);
  EXPECT_FALSE(o.stalled());
}

TEST_P(RobotConformance, CommandsAreClippedToTheLimits) {
  const RobotDescription& d = robot().description();
  robot().command_velocity(0.0, 100.0);
  robot().wait_until(robot().now() + 3.0);
  const Odometry o = robot().odometry();
  const double w = (o.right_mps - o.left_mps) / d.wheel_base_m;
  EXPECT_LE(w, d.max_rot_speed_radps * 1.05);
  EXPECT_GE(w, d.max_rot_speed_radps * 0.8);
  robot().command_wheels(50.0, 50.0);
  robot().wait_until(robot().now() + 0.2);
  const Odometry o2 = robot().odometry();
  EXPECT_LE(o2.left_mps, d.max_speed_mps * 1.05);
  stop_and_settle(robot());
}

TEST_P(RobotConformance, SonarReadingsArriveOnceInTimeOrder) {
  const RobotDescription& d = robot().description();
  robot().take_sonar();
  const double t0 = robot().now();
  robot().wait_until(t0 + 1.0);
  const std::vector<SonarReading> r = robot().take_sonar();
  if (d.sonars.empty()) {
    EXPECT_TRUE(r.empty());
    return;
  }
  ASSERT_FALSE(r.empty());
  double last = -1e300;
  for (const SonarReading& s : r) {
    EXPECT_GE(s.sonar, 0);
    EXPECT_LT(s.sonar, static_cast<int>(d.sonars.size()));
    EXPECT_GE(s.t_s, last);
    // A reading may have been fired up to the feedback delay before it
    // arrives (ARCOS: somewhere between two SIPs).
    EXPECT_GE(s.t_s, t0 - robot().feedback_delay_s() - 1e-9);
    EXPECT_LE(s.t_s, robot().now() + 1e-9);
    if (s.range_m) {
      EXPECT_GE(*s.range_m, 0.0);
    }
    last = s.t_s;
  }
  EXPECT_TRUE(robot().take_sonar().empty());  // taken readings are gone
}

TEST_P(RobotConformance, TurnByTurnsByOdometry) {
  const double h0 = robot().odometry().pose.heading_rad;
  const MotionResult m = turn_by(robot(), std::numbers::pi / 2);
  ASSERT_TRUE(m.ok()) << m.describe();
  EXPECT_NEAR(wrap_angle(m.end.pose.heading_rad - h0), std::numbers::pi / 2, 0.015);
  const MotionResult back = turn_by(robot(), -std::numbers::pi);
  ASSERT_TRUE(back.ok());
  EXPECT_NEAR(wrap_angle(back.end.pose.heading_rad - h0), -std::numbers::pi / 2, 0.015);
}

TEST_P(RobotConformance, DriveStraightCoversTheDistance) {
  const Pose2 start = robot().odometry().pose;
  const MotionResult m = drive_straight(robot(), 0.8);
  ASSERT_TRUE(m.ok()) << m.describe();
  const Pose2 rel = between(start, m.end.pose);
  EXPECT_NEAR(rel.x_m, 0.8, 0.01);
  EXPECT_NEAR(rel.y_m, 0.0, 0.01);
}

// A drive whose halt() says so stops there, short of its distance, and
// says it was halted (a probe move's sonar guard).
TEST_P(RobotConformance, DriveStraightStopsWhenHalted) {
  const Pose2 start = robot().odometry().pose;
  MotionDef def;
  def.halt = [&] { return between(start, robot().odometry().pose).x_m >= 0.3; };
  const MotionResult m = drive_straight(robot(), 0.8, def);
  EXPECT_EQ(m.status, MotionResult::Status::Halted) << m.describe();
  EXPECT_EQ(m.describe(), "halted");
  const Pose2 rel = between(start, m.end.pose);
  EXPECT_GE(rel.x_m, 0.3);
  EXPECT_LT(rel.x_m, 0.7);
  // Stopped: the robot stays where the halt left it.
  const Pose2 after = robot().odometry().pose;
  robot().wait_until(robot().now() + 0.5);
  EXPECT_NEAR(between(after, robot().odometry().pose).x_m, 0.0, 0.005);
}

TEST_P(RobotConformance, StepScanCoversOneFullTurn) {
  const RobotDescription& d = robot().description();
  ScanDef def;
  def.steps = 12;
  const Scan s = scan(robot(), def);
  ASSERT_TRUE(s.complete) << s.problem;
  EXPECT_NEAR(wrap_angle(s.end.heading_rad - s.start.heading_rad), 0.0, 0.05);
  if (d.sonars.empty()) return;
  // Every transducer at every stop, and every 45-degree sector of bearings.
  EXPECT_GE(s.readings.size(), 12 * d.sonars.size());
  bool bins[8] = {};
  for (const ScanReading& r : s.readings) {
    const double b = wrap_angle(r.bearing_rad - s.start.heading_rad) + std::numbers::pi;
    bins[std::min(7, static_cast<int>(b / (std::numbers::pi / 4)))] = true;
  }
  for (bool b : bins) EXPECT_TRUE(b);
}

TEST_P(RobotConformance, ContinuousScanTurnsOnce) {
  ScanDef def;
  def.steps = 0;
  const Scan s = scan(robot(), def);
  ASSERT_TRUE(s.complete) << s.problem;
  EXPECT_NEAR(wrap_angle(s.end.heading_rad - s.start.heading_rad), 0.0, 0.3);
  if (!robot().description().sonars.empty()) {
    EXPECT_GT(s.readings.size(), 20u);
  }
}

}  // namespace sectornav::robot::testing
