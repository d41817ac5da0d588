#pragma once
/// \file
/// The simulated AmigoBot as a Robot backend: the World plus what the robot's
/// firmware does — velocity ramps within the acceleration limits, odometry
/// from the wheel encoders (nominal radius and wheelbase), the sonar firing
/// schedule — and a simulated clock that advances only when the caller waits.
/// Deterministic: the same scenario and seed give the same run bit for bit.

#include <array>
#include <deque>
#include <memory>

#include "sectornav/core/rng.hpp"
#include "sectornav/robot/robot.hpp"
#include "sectornav/sim/echo_truth.hpp"
#include "sectornav/sim/world.hpp"
#include "sectornav/sim/world_def.hpp"

namespace sectornav::sim {

class SimRobot final : public robot::Robot {
 public:
  /// An AmigoBot at `def.start`, odometry equal to the truth, seeded from
  /// `def.sim.seed`.
  explicit SimRobot(const SimRobotDef& def);
  /// The same with an explicit description (e.g. a test robot).
  SimRobot(const SimRobotDef& def, robot::RobotDescription description);

  // robot::Robot
  const robot::RobotDescription& description() const override { return desc_; }
  void command_velocity(double v_mps, double w_radps) override;
  void command_wheels(double left_mps, double right_mps) override;
  void stop() override { command_velocity(0.0, 0.0); }
  robot::Odometry odometry() override;
  std::vector<robot::SonarReading> take_sonar() override;
  double now() override { return time_s(); }
  void wait_until(double t_s) override;
  std::optional<Pose2> ground_truth() override { return true_pose(); }

  // Simulator only.
  /// Advances one physics step (firmware ramp, physics, odometry, sonar).
  void step();
  double time_s() const { return static_cast<double>(steps_) * world_.time_step_s(); }
  /// The true pose.
  Pose2 true_pose() const { return world_.pose(); }
  /// Moves the robot to `pose` at rest and sets odometry to it.
  void place(const Pose2& pose);
  /// Changes the firmware's acceleration limits (ARCOS SETA, SETRA); the
  /// decelerations follow unless set apart.
  void set_accelerations(double accel_mps2, double rot_accel_radps2) {
    desc_.max_accel_mps2 = accel_mps2;
    desc_.max_rot_accel_radps2 = rot_accel_radps2;
    decel_ = {accel_mps2, rot_accel_radps2};
  }
  /// Changes the deceleration limits alone (ARCOS SETA, SETRA with a negative argument).
  void set_decelerations(double decel_mps2, double rot_decel_radps2) {
    decel_ = {decel_mps2, rot_decel_radps2};
  }
  /// Moves the robot to `pose` in the world at rest, odometry unchanged
  /// (MobileSim's SIM_SET_POSE).
  void teleport(const Pose2& pose);
  /// Stops at once, without the deceleration ramp (ARCOS ESTOP).
  void emergency_stop() {
    goal_ = {0.0, 0.0};
    ramped_ = {0.0, 0.0};
  }
  /// Switches the sonar on or off (ARCOS SONAR); on at start.
  void set_sonar_enabled(bool on) { sonar_on_ = on; }
  World& world() { return world_; }
  const World& world() const { return world_; }
  /// The ground truth of every reading this robot gave (simulator only: the
  /// Robot interface carries none).
  const EchoLog& echoes() const { return echoes_; }

 private:
  void fire_due_sonars();

  robot::RobotDescription desc_;
  World world_;
  long steps_ = 0;
  // Firmware state.
  bool wheel_mode_ = false;
  std::array<double, 2> goal_{};  // (v, w) or (left, right)
  std::array<double, 2> ramped_{};
  std::array<double, 2> decel_{};  // (m/s^2, rad/s^2) when slowing down
  // Odometry.
  Pose2 odom_;
  std::array<double, 2> last_encoder_{};
  std::array<double, 2> wheel_speed_{};
  double stall_until_s_[2] = {-1.0, -1.0};
  // Sonar schedule.
  bool sonar_on_ = true;
  std::vector<int> order_;
  std::size_t next_in_order_ = 0;
  double fire_interval_s_ = 0.0;
  long fired_ = 0;
  std::vector<robot::SonarReading> pending_;
  EchoLog echoes_;
  // The scenario's kidnaps (world.kidnap), the next one first.
  std::vector<Kidnap> kidnaps_;
  std::size_t next_kidnap_ = 0;
};

}  // namespace sectornav::sim
