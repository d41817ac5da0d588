#include "sectornav/robot/scan.hpp"

#include <cmath>
#include <numbers>

namespace sectornav::robot {

ScanReading locate_reading(const RobotDescription& d, const SonarReading& r) {
  ScanReading s;
  s.reading = r;
  const Pose2 mount = compose(r.odometry, d.sonars.at(static_cast<std::size_t>(r.sonar)));
  s.bearing_rad = mount.heading_rad;
  s.origin = mount.position();
  return s;
}

namespace {

void collect(Robot& robot, std::vector<ScanReading>& out, double since_s) {
  const RobotDescription& d = robot.description();
  for (const SonarReading& r : robot.take_sonar())
    if (r.t_s >= since_s) out.push_back(locate_reading(d, r));
}

}  // namespace

Scan scan(Robot& robot, const ScanDef& def) {
  const RobotDescription& d = robot.description();
  constexpr double kTurn = 2.0 * std::numbers::pi;
  Scan result;
  result.start = stop_and_settle(robot, 2.0, def.motion.control_period_s).pose;
  robot.take_sonar();  // readings from before the scan do not belong to it

  if (def.steps <= 0) {
    // Continuous: turn at constant speed until odometry has turned one full
    // turn, keeping every reading on the way.
    const double w = std::min(def.continuous_speed_radps, d.max_rot_speed_radps);
    const double deadline = robot.now() + 3.0 * kTurn / w + 5.0;
    double previous = result.start.heading_rad, turned = 0.0;
    while (turned < kTurn) {
      const Odometry o = robot.odometry();
      turned += wrap_angle(o.pose.heading_rad - previous);
      previous = o.pose.heading_rad;
      if (o.stalled() || robot.now() > deadline) {
        result.complete = false;
        result.problem = o.stalled() ? "stalled while turning" : "timed out while turning";
        break;
      }
      robot.command_velocity(0.0, w);
      robot.wait_until(robot.now() + def.motion.control_period_s);
      collect(robot, result.readings, -1e300);
    }
    result.end = stop_and_settle(robot, 2.0, def.motion.control_period_s).pose;
    collect(robot, result.readings, -1e300);
    return result;
  }

  const double dwell = def.dwell_s > 0.0       ? def.dwell_s
                       : d.sonar_cycle_s > 0.0 ? d.sonar_cycle_s
                                               : 0.35;
  const double step = kTurn / def.steps;
  for (int k = 0; k < def.steps; ++k) {
    // Listen: readings fired after the robot has settled at this stop.
    robot.wait_until(robot.now() + def.settle_s);
    robot.take_sonar();
    const double listen_from = robot.now();
    robot.wait_until(listen_from + dwell);
    collect(robot, result.readings, listen_from);
    const MotionResult turn = turn_by(robot, step, def.motion);
    if (!turn.ok()) {
      result.complete = false;
      result.problem = "turn " + std::to_string(k + 1) + " of " + std::to_string(def.steps) + " " +
                       turn.describe();
      break;
    }
  }
  result.end = robot.odometry().pose;
  return result;
}

}  // namespace sectornav::robot
