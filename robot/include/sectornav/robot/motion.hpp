#pragma once
/// \file
/// Elementary motions by odometry, written against the Robot interface only,
/// so they run on the simulator and on hardware alike: turn in place by an
/// angle, drive straight for a distance. Each ends stopped and says why it
/// ended; none can run forever.

#include <functional>
#include <limits>
#include <string>

#include "sectornav/robot/robot.hpp"

namespace sectornav::robot {

/// Controller settings of the elementary motions.
struct MotionDef {
  double control_period_s = 0.02;       ///< Time between two commands.
  double max_speed_mps = 0.4;           ///< Cruise speed when driving straight.
  double max_rot_speed_radps = 1.5;     ///< Cruise rotation speed when turning.
  double angle_tolerance_rad = 0.003;   ///< A turn ends within this of its target.
  double distance_tolerance_m = 0.003;  ///< A drive ends within this of its target.
  double heading_gain = 2.0;            ///< rad/s of correction per rad of heading error.
  double lateral_gain = 3.0;            ///< rad/s of correction per metre of lateral error.
  double timeout_factor = 3.0;  ///< A motion gives up after this times its nominal time + 2 s.
  /// Asked at every control step of a drive (not of a turn): true stops it
  /// there, status Halted (the caller's sensors found something ahead).
  std::function<bool()> halt;
};

/// How a motion ended.
struct MotionResult {
  enum class Status { Done, Stalled, TimedOut, Halted };
  Status status = Status::Done;
  Odometry end;  ///< Odometry when the robot had stopped.
  /// Under the robot's position control: when the motion was commanded, and
  /// when the robot began to move, both on the robot's clock. The start is
  /// dated back from the first odometry that shows motion (it accelerated at
  /// most at its limit, from rest), so `started_s - commanded_s` is the
  /// command's latency plus the age of odometry. NaN where unknown.
  double commanded_s = std::numeric_limits<double>::quiet_NaN();
  double started_s = std::numeric_limits<double>::quiet_NaN();
  bool ok() const { return status == Status::Done; }
  std::string describe() const;
};

/// Turns in place by `angle_rad` (counter-clockwise positive, any size) as
/// measured by odometry.
MotionResult turn_by(Robot& robot, double angle_rad, const MotionDef& def = {});

/// Drives `distance_m` forward (backward if negative) along the current
/// odometry heading, holding the line.
MotionResult drive_straight(Robot& robot, double distance_m, const MotionDef& def = {});

/// Commands a stop and waits until odometry shows the wheels at rest (or
/// `timeout_s` passes). Returns the last odometry.
Odometry stop_and_settle(Robot& robot, double timeout_s = 2.0, double period_s = 0.02);

}  // namespace sectornav::robot
