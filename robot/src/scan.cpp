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
  // A backend whose readings arrive late (ARCOS: with the next SIP) marks
  // those fired while the robot turned as uncertain; every other reading has
  // the bearing of the stop where it was fired, whenever it arrives. There a
  // stop listens until each transducer has been heard at it (a lost SIP
  // costs a little more listening, not the stop), for at most three dwell
  // times. The in-process simulator listens for one dwell time after
  // settling, as the paper's robot did.
  const bool late = robot.feedback_delay_s() > 0.0;
  if (late) robot.take_sonar();
  for (int k = 0; k < def.steps; ++k) {
    if (late) {
      const double here = robot.odometry().pose.heading_rad;
      const double until = robot.now() + 3.0 * dwell;
      std::vector<bool> heard(d.sonars.size(), false);
      while (true) {
        const std::size_t first = result.readings.size();
        collect(robot, result, -1e300, def.max_heading_uncertainty_rad);
        for (std::size_t i = first; i < result.readings.size(); ++i) {
          const SonarReading& r = result.readings[i].reading;
          if (std::abs(wrap_angle(r.odometry.heading_rad - here)) < 0.25 * step)
            heard[static_cast<std::size_t>(r.sonar)] = true;
        }
        if (std::all_of(heard.begin(), heard.end(), [](bool h) { return h; })) break;
        if (robot.now() >= until) break;
        robot.wait_until(std::min(until, robot.now() + def.motion.control_period_s));
      }
    } else {
      // Listen: readings fired after the robot has settled at this stop.
      robot.wait_until(robot.now() + def.settle_s);
      robot.take_sonar();
      const double listen_from = robot.now();
      robot.wait_until(listen_from + dwell);
      collect(robot, result, listen_from, def.max_heading_uncertainty_rad);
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
  if (late) {
    // Readings still on their way from the last stop.
    robot.wait_until(robot.now() + robot.feedback_delay_s());
    collect(robot, result, -1e300, def.max_heading_uncertainty_rad);
  }
  result.end = robot.odometry().pose;
  return result;
}

}  // namespace sectornav::robot
