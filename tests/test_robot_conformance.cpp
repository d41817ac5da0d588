// The Robot conformance suite on the simulator and on an ideal kinematic test
// double; the ARCOS backend joins it in its own test file.

#include <algorithm>
#include <cmath>

#include "robot_conformance.hpp"
#include "scenario/scenario.hpp"
#include "sectornav/sim/sim_robot.hpp"

namespace sectornav::robot::testing {
namespace {

// A perfect unicycle with the AmigoBot's limits and one sonar that always
// hears 1 m: proof that the interface needs nothing a simulator alone has.
class IdealRobot final : public Robot {
 public:
  IdealRobot() : d_(amigobot()) {
    d_.sonars = {Pose2{0.1, 0.0, 0.0}};
    d_.sonar_cycle_s = 0.1;
  }
  const RobotDescription& description() const override { return d_; }
  void command_velocity(double v, double w) override {
    goal_v_ = std::clamp(v, -d_.max_speed_mps, d_.max_speed_mps);
    goal_w_ = std::clamp(w, -d_.max_rot_speed_radps, d_.max_rot_speed_radps);
  }
  void command_wheels(double l, double r) override {
    command_velocity(0.5 * (l + r), (r - l) / d_.wheel_base_m);
  }
  void stop() override { command_velocity(0, 0); }
  Odometry odometry() override {
    Odometry o;
    o.t_s = t_;
    o.pose = pose_;
    body_to_wheels(v_, w_, d_.wheel_base_m, o.left_mps, o.right_mps);
    return o;
  }
  std::vector<SonarReading> take_sonar() override {
    std::vector<SonarReading> out;
    out.swap(pending_);
    return out;
  }
  double now() override { return t_; }
  void wait_until(double t) override {
    constexpr double dt = 0.01;
    while (t_ + 0.5 * dt < t) {
      v_ += std::clamp(goal_v_ - v_, -d_.max_accel_mps2 * dt, d_.max_accel_mps2 * dt);
      w_ += std::clamp(goal_w_ - w_, -d_.max_rot_accel_radps2 * dt, d_.max_rot_accel_radps2 * dt);
      pose_.x_m += v_ * dt * std::cos(pose_.heading_rad + 0.5 * w_ * dt);
      pose_.y_m += v_ * dt * std::sin(pose_.heading_rad + 0.5 * w_ * dt);
      pose_.heading_rad = wrap_angle(pose_.heading_rad + w_ * dt);
      t_ = static_cast<double>(++steps_) * dt;
      if (steps_ % 10 == 0) pending_.push_back({0, 1.0, t_, pose_});
    }
  }

 private:
  RobotDescription d_;
  Pose2 pose_{};
  double v_ = 0, w_ = 0, goal_v_ = 0, goal_w_ = 0, t_ = 0;
  long steps_ = 0;
  std::vector<SonarReading> pending_;
};

std::unique_ptr<Robot> make_sim() {
  const Scenario sc = parse_scenario(R"(units: m
map: {boundary: [[0,0],[8,0],[8,8],[0,8]]}
robot: {start: [4, 4, 0], goal: [6, 6]}
sonar: {min_range: 0.1, max_range: 3, max_incidence: 15}
)",
                                     "open_room.yaml");
  return std::make_unique<sim::SimRobot>(sim_robot_def(sc));
}

INSTANTIATE_TEST_SUITE_P(
    Backends, RobotConformance,
    ::testing::Values(BackendFactory{"sim", make_sim},
                      BackendFactory{"ideal",
                                     [] { return std::unique_ptr<Robot>(new IdealRobot()); }}),
    [](const auto& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace sectornav::robot::testing
