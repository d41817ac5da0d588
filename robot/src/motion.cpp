#include "sectornav/robot/motion.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace sectornav::robot {

namespace {

double sign(double x) {
  return x < 0.0 ? -1.0 : 1.0;
}

// Speed towards a target `remaining` away that can still stop in time with
// half the robot's deceleration, and not so slow near the end that it stalls.
double approach_speed(double remaining, double cruise, double accel, double creep) {
  const double s = std::min(cruise, std::sqrt(2.0 * 0.5 * accel * std::abs(remaining)));
  return sign(remaining) * std::max(s, creep);
}

bool at_rest(const Odometry& o) {
  return std::abs(o.left_mps) < 0.004 && std::abs(o.right_mps) < 0.004;
}

MotionResult finish(Robot& robot, MotionResult::Status status, double period_s) {
  MotionResult r;
  r.status = status;
  r.end = stop_and_settle(robot, 2.0, period_s);
  return r;
}

// A motion under the robot's own position control (DHEAD, MOVE): command
// it, then watch odometry until the robot stands still at the goal, in
// odometry newer than the command's effect can be. If it stands still short
// of it for two updates (the firmware's resolution is a whole degree or
// millimetre, or the command was lost), command what remains. `progress` is
// how far the robot has come along the motion since the start, `rate` how
// fast it goes, `accel` the robot's limit of that rate's change.
template <class Progress, class Rate, class Command>
MotionResult firmware_motion(Robot& robot, double goal, double tolerance, double resolution,
                             double accel, double deadline, double period_s, Progress&& progress,
                             Rate&& rate, Command&& command,
                             const std::function<bool()>& halt = {}) {
  const double delay = robot.feedback_delay_s();
  double still_t = robot.odometry().t_s;  // the latest odometry before any motion
  command(goal);
  double sent_at = robot.now();
  const double commanded = sent_at;
  double started = std::numeric_limits<double>::quiet_NaN();
  double rest_t = -1e300;
  int rest_updates = 0;
  // Woken by each odometry update (a SIP), not a fixed period later.
  const double wait_s = std::max(period_s, robot.update_period_s());
  Odometry o;
  while (true) {
    robot.wait_for_update(robot.now() + wait_s);
    o = robot.odometry();
    const double done = progress(o);
    if (o.stalled()) return finish(robot, MotionResult::Status::Stalled, period_s);
    if (robot.now() > deadline) return finish(robot, MotionResult::Status::TimedOut, period_s);
    if (halt && halt()) return finish(robot, MotionResult::Status::Halted, period_s);
    if (done == 0.0) {
      still_t = o.t_s;
    } else if (std::isnan(started) && still_t > -1e300) {
      // Dated only from the update right after the last one without motion:
      // moving since then for at least what the distance needs at the
      // limit, and for twice distance over speed if it accelerated evenly.
      const double s = std::abs(done), v = std::abs(rate(o));
      const double tau = std::max(std::sqrt(2.0 * s / accel), v > 0.0 ? 2.0 * s / v : 0.0);
      if (o.t_s - still_t <= 1.5 * std::max(period_s, robot.update_period_s()))
        started = std::max(still_t, o.t_s - tau);
      still_t = -1e300;  // one chance: a lost update leaves the start unknown
    }
    // Only odometry newer than the command's effect can say it has ended.
    if (!at_rest(o) || o.t_s < sent_at + delay) {
      rest_updates = 0;
      continue;
    }
    if (o.t_s != rest_t) {
      rest_t = o.t_s;
      ++rest_updates;
    }
    // At rest at the goal: done. At rest elsewhere for a second update (not
    // just a standstill between two directions): command what remains.
    const double remaining = goal - done;
    if (std::abs(remaining) <= tolerance || std::abs(remaining) < 0.5 * resolution) break;
    if (rest_updates < 2) continue;
    command(remaining);
    sent_at = robot.now();
    rest_updates = 0;
  }
  MotionResult r;
  r.end = o;
  r.commanded_s = commanded;
  r.started_s = started;
  return r;
}

}  // namespace

std::string MotionResult::describe() const {
  switch (status) {
    case Status::Done:
      return "done";
    case Status::Stalled:
      return "stalled";
    case Status::TimedOut:
      return "timed out";
    case Status::Halted:
      return "halted";
  }
  return "?";
}

Odometry stop_and_settle(Robot& robot, double timeout_s, double period_s) {
  robot.stop();
  const double deadline = robot.now() + timeout_s;
  Odometry o = robot.odometry();
  while (!at_rest(o) && robot.now() < deadline) {
    robot.wait_until(robot.now() + period_s);
    o = robot.odometry();
  }
  return o;
}

MotionResult turn_by(Robot& robot, double angle_rad, const MotionDef& def) {
  const RobotDescription& d = robot.description();
  const double w_max = std::min(def.max_rot_speed_radps, d.max_rot_speed_radps);
  const double alpha = d.max_rot_accel_radps2;
  const double nominal = std::abs(angle_rad) / w_max + 2.0 * w_max / alpha;
  const double deadline =
      robot.now() + def.timeout_factor * nominal + 2.0 + 4.0 * robot.feedback_delay_s();
  Odometry o = robot.odometry();
  double previous = o.pose.heading_rad;
  double turned = 0.0;
  if (robot.has_position_control()) {
    constexpr double kDegree = std::numbers::pi / 180.0;  // DHEAD's resolution
    auto progress = [&](const Odometry& now) {
      turned += wrap_angle(now.pose.heading_rad - previous);
      previous = now.pose.heading_rad;
      return turned;
    };
    auto rate = [&](const Odometry& now) {
      return (now.right_mps - now.left_mps) / d.wheel_base_m;
    };
    return firmware_motion(robot, angle_rad, std::max(def.angle_tolerance_rad, 0.6 * kDegree),
                           kDegree, alpha, deadline, def.control_period_s, progress, rate,
                           [&](double rest) { robot.command_turn(rest, w_max); });
  }
  while (true) {
    o = robot.odometry();
    turned += wrap_angle(o.pose.heading_rad - previous);
    previous = o.pose.heading_rad;
    if (o.stalled()) return finish(robot, MotionResult::Status::Stalled, def.control_period_s);
    if (robot.now() > deadline)
      return finish(robot, MotionResult::Status::TimedOut, def.control_period_s);
    // Odometry may be old by up to a SIP period on hardware: judge where the
    // robot will be when the next command takes effect, at its measured
    // speed. The prediction only ever brakes early; it never reverses.
    const double w_meas = (o.right_mps - o.left_mps) / d.wheel_base_m;
    const double lag = std::max(0.0, robot.now() - o.t_s) + def.control_period_s;
    const double e = angle_rad - turned;
    const double e_pred = e - w_meas * lag;
    if (std::abs(e) < def.angle_tolerance_rad) {
      robot.command_velocity(0.0, 0.0);
      if (at_rest(o)) break;
    } else if (e_pred * e <= 0.0 || std::abs(e_pred) < def.angle_tolerance_rad) {
      robot.command_velocity(0.0, 0.0);  // momentum carries it there
    } else {
      robot.command_velocity(0.0, approach_speed(e_pred, w_max, alpha, 0.03));
    }
    robot.wait_until(robot.now() + def.control_period_s);
  }
  MotionResult r;
  r.end = o;
  return r;
}

MotionResult drive_straight(Robot& robot, double distance_m, const MotionDef& def) {
  const RobotDescription& d = robot.description();
  const double v_max = std::min(def.max_speed_mps, d.max_speed_mps);
  const double a = d.max_accel_mps2;
  const double nominal = std::abs(distance_m) / v_max + 2.0 * v_max / a;
  const double deadline =
      robot.now() + def.timeout_factor * nominal + 2.0 + 4.0 * robot.feedback_delay_s();
  const Pose2 start = robot.odometry().pose;
  const Vec2 dir{std::cos(start.heading_rad), std::sin(start.heading_rad)};
  if (robot.has_position_control()) {
    auto progress = [&](const Odometry& now) {
      return dot(now.pose.position() - start.position(), dir);
    };
    auto rate = [](const Odometry& now) { return 0.5 * (now.left_mps + now.right_mps); };
    return firmware_motion(
        robot, distance_m, std::max(def.distance_tolerance_m, 0.002), 0.001, a, deadline,
        def.control_period_s, progress, rate, [&](double rest) { robot.command_move(rest, v_max); },
        def.halt);
  }
  Odometry o;
  while (true) {
    o = robot.odometry();
    if (o.stalled()) return finish(robot, MotionResult::Status::Stalled, def.control_period_s);
    if (robot.now() > deadline)
      return finish(robot, MotionResult::Status::TimedOut, def.control_period_s);
    if (def.halt && def.halt())
      return finish(robot, MotionResult::Status::Halted, def.control_period_s);
    const Vec2 rel = o.pose.position() - start.position();
    // As in turn_by: brake early for the age of the odometry, never reverse for it.
    const double v_meas = 0.5 * (o.left_mps + o.right_mps);
    const double lag = std::max(0.0, robot.now() - o.t_s) + def.control_period_s;
    const double e = distance_m - dot(rel, dir);
    const double e_pred = e - v_meas * lag;
    if (std::abs(e) < def.distance_tolerance_m) {
      robot.command_velocity(0.0, 0.0);
      if (at_rest(o)) break;
    } else if (e_pred * e <= 0.0 || std::abs(e_pred) < def.distance_tolerance_m) {
      robot.command_velocity(0.0, 0.0);
    } else {
      const double v = approach_speed(e_pred, v_max, a, 0.01);
      const double lateral = cross(dir, rel);  // > 0: left of the line
      const double heading_error = wrap_angle(start.heading_rad - o.pose.heading_rad);
      const double w = std::clamp(
          def.heading_gain * heading_error - def.lateral_gain * lateral * sign(v), -1.0, 1.0);
      robot.command_velocity(v, w);
    }
    robot.wait_until(robot.now() + def.control_period_s);
  }
  MotionResult r;
  r.end = o;
  return r;
}

}  // namespace sectornav::robot
