#include "sectornav/sim/sim_robot.hpp"

#include <algorithm>
#include <cmath>

namespace sectornav::sim {

namespace {

double ramp(double current, double goal, double max_step) {
  return current + std::clamp(goal - current, -max_step, max_step);
}

// As ramp, with a different limit when the speed falls in magnitude.
double ramp(double current, double goal, double accel_step, double decel_step) {
  const bool slowing = std::abs(goal) < std::abs(current) || goal * current < 0.0;
  return ramp(current, goal, slowing ? decel_step : accel_step);
}

robot::RobotDescription with_cycle(robot::RobotDescription d, const SonarDef& sonar) {
  d.sonar_cycle_s = 1.0 / sonar.firing_rate_hz;
  return d;
}

// How long a stall stays reported after the motor last strained.
constexpr double kStallHold_s = 0.2;

}  // namespace

SimRobot::SimRobot(const SimRobotDef& def) : SimRobot(def, robot::amigobot()) {}

SimRobot::SimRobot(const SimRobotDef& def, robot::RobotDescription description)
    : desc_(with_cycle(std::move(description), def.sonar)),
      world_(def, desc_, Rng(def.sim.seed)),
      odom_(def.start),
      kidnaps_(def.world.kidnaps) {
  decel_ = {desc_.max_accel_mps2, desc_.max_rot_accel_radps2};
  order_ = def.sonar.firing_order;
  if (order_.empty())
    for (int i = 0; i < static_cast<int>(desc_.sonars.size()); ++i) order_.push_back(i);
  order_.erase(std::remove_if(order_.begin(), order_.end(),
                              [&](int i) { return i >= static_cast<int>(desc_.sonars.size()); }),
               order_.end());
  fire_interval_s_ = order_.empty()
                         ? 1e300
                         : 1.0 / (def.sonar.firing_rate_hz * static_cast<double>(order_.size()));
}

void SimRobot::command_velocity(double v, double w) {
  if (wheel_mode_) {  // continue from the current wheel targets
    ramped_ = {0.5 * (ramped_[0] + ramped_[1]), (ramped_[1] - ramped_[0]) / desc_.wheel_base_m};
  }
  wheel_mode_ = false;
  goal_ = {std::clamp(v, -desc_.max_speed_mps, desc_.max_speed_mps),
           std::clamp(w, -desc_.max_rot_speed_radps, desc_.max_rot_speed_radps)};
}

void SimRobot::command_wheels(double left, double right) {
  if (!wheel_mode_) {  // continue from the current wheel targets
    double l, r;
    robot::body_to_wheels(ramped_[0], ramped_[1], desc_.wheel_base_m, l, r);
    ramped_ = {l, r};
  }
  wheel_mode_ = true;
  goal_ = {std::clamp(left, -desc_.max_speed_mps, desc_.max_speed_mps),
           std::clamp(right, -desc_.max_speed_mps, desc_.max_speed_mps)};
}

robot::Odometry SimRobot::odometry() {
  robot::Odometry o;
  o.t_s = time_s();
  o.pose = odom_;
  o.left_mps = wheel_speed_[0];
  o.right_mps = wheel_speed_[1];
  o.left_stall = stall_until_s_[0] >= o.t_s;
  o.right_stall = stall_until_s_[1] >= o.t_s;
  return o;
}

std::vector<robot::SonarReading> SimRobot::take_sonar() {
  std::vector<robot::SonarReading> out;
  out.swap(pending_);
  return out;
}

void SimRobot::wait_until(double t_s) {
  // Steps until the clock has reached t_s (half a step early counts).
  while (time_s() + 0.5 * world_.time_step_s() < t_s) step();
}

void SimRobot::place(const Pose2& pose) {
  world_.place(pose);
  odom_ = pose;
  ramped_ = {0.0, 0.0};
  goal_ = {0.0, 0.0};
  wheel_mode_ = false;
  const auto& w = world_.drive().wheels();
  last_encoder_ = {w[0].encoder_rad, w[1].encoder_rad};
  wheel_speed_ = {0.0, 0.0};
}

void SimRobot::teleport(const Pose2& pose) {
  world_.place(pose);
  ramped_ = {0.0, 0.0};
  goal_ = {0.0, 0.0};
  const auto& w = world_.drive().wheels();
  last_encoder_ = {w[0].encoder_rad, w[1].encoder_rad};
  wheel_speed_ = {0.0, 0.0};
}

void SimRobot::step() {
  const double dt = world_.time_step_s();
  std::array<double, 2> target;
  if (wheel_mode_) {
    for (int i = 0; i < 2; ++i)
      ramped_[i] = ramp(ramped_[i], goal_[i], desc_.max_accel_mps2 * dt, decel_[0] * dt);
    target = ramped_;
  } else {
    ramped_[0] = ramp(ramped_[0], goal_[0], desc_.max_accel_mps2 * dt, decel_[0] * dt);
    ramped_[1] = ramp(ramped_[1], goal_[1], desc_.max_rot_accel_radps2 * dt, decel_[1] * dt);
    robot::body_to_wheels(ramped_[0], ramped_[1], desc_.wheel_base_m, target[0], target[1]);
  }
  world_.step(target);
  ++steps_;
  const double t = time_s();

  // Odometry from the encoders with the nominal geometry.
  const auto& w = world_.drive().wheels();
  const double dl = (w[0].encoder_rad - last_encoder_[0]) * desc_.wheel_radius_m;
  const double dr = (w[1].encoder_rad - last_encoder_[1]) * desc_.wheel_radius_m;
  last_encoder_ = {w[0].encoder_rad, w[1].encoder_rad};
  const double ds = 0.5 * (dl + dr), dth = (dr - dl) / desc_.wheel_base_m;
  const double mid = odom_.heading_rad + 0.5 * dth;
  odom_.x_m += ds * std::cos(mid);
  odom_.y_m += ds * std::sin(mid);
  odom_.heading_rad = wrap_angle(odom_.heading_rad + dth);
  wheel_speed_ = {dl / dt, dr / dt};
  for (int i = 0; i < 2; ++i)
    if (world_.stalled()[i]) stall_until_s_[i] = t + kStallHold_s;

  // Kidnapped: carried elsewhere and put down at rest; the firmware keeps its
  // command, the odometry sees nothing.
  while (next_kidnap_ < kidnaps_.size() && t >= kidnaps_[next_kidnap_].at_s) {
    const std::array<double, 2> command = goal_;
    teleport(kidnaps_[next_kidnap_++].to);
    goal_ = command;
  }

  fire_due_sonars();
}

void SimRobot::fire_due_sonars() {
  const double t = time_s();
  while (static_cast<double>(fired_) * fire_interval_s_ <= t + 1e-9) {
    const int sonar = order_[next_in_order_];
    next_in_order_ = (next_in_order_ + 1) % order_.size();
    ++fired_;
    if (!sonar_on_) continue;
    const Echo e = world_.fire(sonar);
    robot::SonarReading r;
    r.sonar = sonar;
    r.range_m = e.range_m;
    r.t_s = t;
    r.odometry = odom_;
    echoes_.add(r, e.truth);
    pending_.push_back(r);
  }
}

}  // namespace sectornav::sim
