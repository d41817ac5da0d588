#pragma once
/// \file
/// The Robot backend interface: everything a navigator may do with a robot.
/// The simulator (sim/) and the ARCOS client implement it; the navigator sees
/// nothing else, so it runs unchanged on both. All values SI, world frame of
/// the odometry (x right, y up, heading counter-clockwise).

#include <optional>
#include <stdexcept>
#include <vector>

#include "sectornav/core/geometry.hpp"
#include "sectornav/robot/description.hpp"

namespace sectornav::robot {

/// One sonar firing.
struct SonarReading {
  int sonar = 0;                  ///< Transducer index into RobotDescription::sonars.
  std::optional<double> range_m;  ///< Distance from the transducer; empty: no echo.
  double t_s = 0.0;               ///< Time of firing on the backend's clock.
  Pose2 odometry;                 ///< Odometry pose of the robot at firing.
  /// How far the robot turned in the interval within which the reading was
  /// fired: 0 when the firing time is known (the simulator); on ARCOS the
  /// turn between the two SIPs around it (`odometry` is their midpoint).
  double heading_uncertainty_rad = 0.0;
};

/// The odometry estimate and the robot's status at one instant.
struct Odometry {
  double t_s = 0.0;       ///< Backend clock.
  Pose2 pose;             ///< Integrated from the wheel encoders.
  double left_mps = 0.0;  ///< Measured wheel speeds.
  double right_mps = 0.0;
  bool left_stall = false;  ///< Motor stalled (the robot pushes against something).
  bool right_stall = false;
  bool stalled() const { return left_stall || right_stall; }
};

/// The robot cannot be used any more (lost link, closed connection). The
/// backend has tried to stop the robot before throwing.
class RobotError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A robot backend. Not copyable; owned by one caller. Any call may throw
/// RobotError.
class Robot {
 public:
  Robot() = default;
  Robot(const Robot&) = delete;
  Robot& operator=(const Robot&) = delete;
  virtual ~Robot() = default;

  /// The body, drive and sonar geometry. Valid for the robot's lifetime.
  virtual const RobotDescription& description() const = 0;

  /// Commands body velocities (m/s forward, rad/s counter-clockwise), clipped
  /// to the description's limits. The backend ramps to them within its
  /// acceleration limits and holds them until the next command.
  virtual void command_velocity(double v_mps, double w_radps) = 0;
  /// Commands wheel speeds (m/s at the wheel rim), clipped like above.
  virtual void command_wheels(double left_mps, double right_mps) = 0;
  /// Ramps to a standstill.
  virtual void stop() = 0;

  /// The latest odometry.
  virtual Odometry odometry() = 0;
  /// The sonar readings that arrived since the previous call, oldest first.
  virtual std::vector<SonarReading> take_sonar() = 0;

  /// The backend's clock, seconds: simulated time or wall time.
  virtual double now() = 0;
  /// Returns once now() >= t_s (the simulator steps; hardware sleeps while it
  /// keeps the link alive).
  virtual void wait_until(double t_s) = 0;

  /// Whether the robot has position control of its own (the ARCOS firmware's
  /// DHEAD and MOVE). Without it the motion primitives close the loop over
  /// odometry themselves.
  virtual bool has_position_control() const { return false; }
  /// Starts turning by `delta_rad` (at most `max_rot_speed_radps`) or driving
  /// `distance_m` along the heading (at most `max_speed_mps`) under the
  /// robot's position control; completion is for the caller to watch in
  /// odometry(). Any later command replaces the motion. Only where
  /// has_position_control().
  virtual void command_turn(double /*delta_rad*/, double /*max_rot_speed_radps*/) {}
  virtual void command_move(double /*distance_m*/, double /*max_speed_mps*/) {}
  /// How long after a command its effect shows in odometry(): 0 for the
  /// in-process simulator; a SIP cycle and the link's latency on hardware.
  virtual double feedback_delay_s() const { return 0.0; }
  /// How often odometry() and take_sonar() get news: 0 when every wait
  /// brings them (the in-process simulator); the SIP cycle on ARCOS.
  virtual double update_period_s() const { return 0.0; }
  /// Returns once now() >= t_s or as soon as new odometry has arrived,
  /// whichever comes first (backends without updates of their own: at t_s).
  virtual void wait_for_update(double t_s) { wait_until(t_s); }

  /// The true pose in the map's frame when the backend knows it (a
  /// simulator, also one behind ARCOS that reports SIMSTAT); never used to
  /// navigate, only to record how well a run went.
  virtual std::optional<Pose2> ground_truth() { return std::nullopt; }
};

/// Left and right wheel rim speeds of body velocities for a wheel base.
inline void body_to_wheels(double v_mps, double w_radps, double wheel_base_m, double& left_mps,
                           double& right_mps) {
  left_mps = v_mps - 0.5 * wheel_base_m * w_radps;
  right_mps = v_mps + 0.5 * wheel_base_m * w_radps;
}

}  // namespace sectornav::robot
