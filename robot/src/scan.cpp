#include "sectornav/robot/scan.hpp"

#include <algorithm>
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

void collect(Robot& robot, Scan& out, double since_s, double max_uncertainty_rad) {
  const RobotDescription& d = robot.description();
  for (const SonarReading& r : robot.take_sonar()) {
    if (r.t_s < since_s) continue;
    if (r.heading_uncertainty_rad > max_uncertainty_rad) {
      ++out.dropped_moving;
      continue;
    }
    out.readings.push_back(locate_reading(d, r));
  }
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
      collect(robot, result, -1e300, 1e300);
    }
    result.end = stop_and_settle(robot, 2.0, def.motion.control_period_s).pose;
    collect(robot, result, -1e300, 1e300);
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
    // A reading that arrives now may have been fired up to the feedback
    // delay earlier; the robot stood still then if its bearing is certain
    // (readings from before this stop were taken away above).
    const double since = listen_from - robot.feedback_delay_s();
    const std::size_t first = result.readings.size();
    collect(robot, result, since, def.max_heading_uncertainty_rad);
    if (robot.feedback_delay_s() > 0.0) {
      // Readings that arrive late come in batches (a SIP each on ARCOS): one
      // batch lost would leave the stop unheard. Listen on until every
      // transducer has been heard here, for at most two more dwell times.
      const double until = listen_from + 3.0 * dwell;
      auto all_heard = [&] {
        std::vector<bool> heard(d.sonars.size(), false);
        for (std::size_t i = first; i < result.readings.size(); ++i)
          heard[static_cast<std::size_t>(result.readings[i].reading.sonar)] = true;
        return std::all_of(heard.begin(), heard.end(), [](bool h) { return h; });
      };
      while (!all_heard() && robot.now() < until) {
        robot.wait_until(std::min(until, robot.now() + def.motion.control_period_s));
        collect(robot, result, since, def.max_heading_uncertainty_rad);
      }
    }
    const MotionResult turn = turn_by(robot, step, def.motion);
    if (def.progress) def.progress(k + 1, def.steps);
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
