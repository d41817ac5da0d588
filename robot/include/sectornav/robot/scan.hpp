#pragma once
/// \file
/// The robot-level 360-degree sonar scan of the paper: rotate in place one
/// full turn, stopping `steps` times (60 in the paper) or turning
/// continuously, and collect every reading with the odometry bearing of its
/// beam. Written against the Robot interface, so it runs on hardware too.

#include <functional>
#include <string>
#include <vector>

#include "sectornav/robot/motion.hpp"
#include "sectornav/robot/robot.hpp"

namespace sectornav::robot {

/// Scan settings.
struct ScanDef {
  int steps = 60;                       ///< Stops per turn; 0 turns continuously.
  double continuous_speed_radps = 0.5;  ///< Rotation speed of a continuous scan.
  double settle_s =
      0.05;  ///< Wait after each stop before readings count (backends without feedback delay).
  /// Listening time at each stop; 0 means one full sonar cycle of the robot
  /// (RobotDescription::sonar_cycle_s), or 0.35 s if the backend gives none.
  /// On a backend with update cycles (ARCOS) rounded up to whole cycles.
  double dwell_s = 0.0;
  /// A stepped scan keeps only readings whose bearing is known this well
  /// (SonarReading::heading_uncertainty_rad): on ARCOS a reading fired while
  /// the robot still turned is dropped instead of taking the stop's bearing.
  double max_heading_uncertainty_rad = 0.25 * 3.14159265358979323846 / 180.0;
  /// On a backend with feedback delay (ARCOS), each stop normally listens for
  /// the sonar's cycle after the SIP that shows the robot at rest and sends
  /// the next turn so that it acts as that cycle ends, overlapping the
  /// command's latency with the listening; a lost SIP then costs that
  /// stop's readings (Scan::stops_unheard). True: every stop listens until
  /// each transducer has been heard (at most three dwell times), as the
  /// first does; a lost SIP costs time instead, about the command latency
  /// at every stop.
  bool hear_every_stop = false;
  MotionDef motion;  ///< Controller of the turns between stops.
  /// Called after each stop with (stops done, stops in all), e.g. to show
  /// progress of a scan in real time.
  std::function<void(int, int)> progress;
};

/// One reading of a scan.
struct ScanReading {
  SonarReading reading;
  double bearing_rad = 0.0;  ///< Odometry bearing of the beam axis (world frame of odometry).
  Vec2 origin;               ///< Odometry position of the transducer at firing.
};

/// The result of one scan.
struct Scan {
  Pose2 start;                        ///< Odometry pose before the scan.
  Pose2 end;                          ///< Odometry pose after it.
  std::vector<ScanReading> readings;  ///< In firing order.
  bool complete = true;               ///< False when a turn stalled or timed out.
  std::string problem;                ///< Why it is incomplete.
  int dropped_moving = 0;  ///< Readings dropped because the robot turned while they were fired.
  /// Stops at which some transducer was not heard at rest (backends with
  /// feedback delay only: a lost SIP costs the readings it carried).
  int stops_unheard = 0;
};

/// Performs one scan. Readings that were waiting before it began are dropped.
Scan scan(Robot& robot, const ScanDef& def = {});

/// Bearing and origin of a reading from its odometry pose and the transducer's mount.
ScanReading locate_reading(const RobotDescription& d, const SonarReading& r);

}  // namespace sectornav::robot
