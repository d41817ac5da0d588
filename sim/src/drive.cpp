#include "sectornav/sim/drive.hpp"

#include <algorithm>
#include <cmath>

namespace sectornav::sim {

namespace {
constexpr double kGravity = 9.81;
constexpr double kSlipCorrelation_s = 0.5;
}  // namespace

DriveModel::DriveModel(const robot::RobotDescription& d, const SlipDef& slip, const MotorDef& motor)
    : nominal_radius_(d.wheel_radius_m),
      mass_(d.mass_kg),
      com_(d.center_of_mass + slip.payload_offset),
      slip_noise_(slip.slip_noise),
      motor_(motor) {
  const double half_base = 0.5 * d.wheel_base_m * slip.wheelbase_ratio;
  wheel_points_ = {Vec2{0.0, half_base}, Vec2{0.0, -half_base}};
  // UMBmark: Ed = D_R / D_L with the mean diameter kept.
  const double ed = slip.wheel_diameter_ratio;
  radius_ = {d.wheel_radius_m * 2.0 / (ed + 1.0), d.wheel_radius_m * 2.0 * ed / (ed + 1.0)};
  // A uniform box about the centre of mass.
  inertia_ = mass_ * (d.length_m * d.length_m + d.width_m * d.width_m) / 12.0;
  // Static loads on the wheels and the caster (at x = caster.x < 0, y = 0).
  const double w = mass_ * kGravity;
  const double caster = d.caster.x < 0.0 ? std::clamp(w * com_.x / d.caster.x, 0.0, w) : 0.0;
  const double side = w * com_.y / half_base * 0.5;
  load_ = {std::max(0.0, 0.5 * (w - caster) + side), std::max(0.0, 0.5 * (w - caster) - side)};
  wheels_ = {};
}

void DriveModel::reset_speeds() {
  for (auto& w : wheels_) w.omega_radps = 0.0;
}

void DriveModel::step(BodyState& body, const std::array<double, 2>& target_mps,
                      const std::array<double, 2>& mu, double dt, Rng& rng) {
  const double c = std::cos(body.angle_rad), s = std::sin(body.angle_rad);
  const Vec2 fwd{c, s}, lat{-s, c};
  const double jw = motor_.wheel_inertia_kgm2;
  std::array<Vec2, 2> arm;  // contact point relative to the centre of mass, world
  std::array<double, 2> r_eff, motor_acc{}, limit;
  std::array<Vec2, 2> contact_acc{};
  // The random slip evolves independently of the dynamics: two draws per step.
  const double a = std::exp(-dt / kSlipCorrelation_s);
  const double b = slip_noise_ * std::sqrt(1.0 - a * a);
  for (int i = 0; i < 2; ++i) {
    WheelState& w = wheels_[i];
    w.slip_eps = a * w.slip_eps + b * rng.normal();
    arm[i] = rotated(wheel_points_[i] - com_, body.angle_rad);
    r_eff[i] = radius_[i] * (1.0 + w.slip_eps);
    limit[i] = mu[i] * load_[i] * dt;
  }
  const double inv_m = 1.0 / mass_, inv_i = 1.0 / inertia_;
  const double max_motor = motor_.max_torque_nm * dt;
  auto point_velocity = [&](int i) {
    return body.velocity + perp_left(arm[i]) * body.angular_velocity;
  };
  auto apply = [&](int i, Vec2 p) {
    body.velocity = body.velocity + p * inv_m;
    body.angular_velocity += cross(arm[i], p) * inv_i;
  };
  for (int it = 0; it < motor_.iterations; ++it) {
    for (int i = 0; i < 2; ++i) {
      WheelState& w = wheels_[i];
      const double r = r_eff[i];
      const double target = target_mps[i] / nominal_radius_;  // the firmware's nominal radius
      const Vec2 v = point_velocity(i);
      const double u = dot(v, fwd), l = dot(v, lat);
      const double cf = cross(arm[i], fwd), cl = cross(arm[i], lat);
      const double k_b = inv_m + cf * cf * inv_i;  // body's inverse mass along fwd at the wheel
      const double k_l = inv_m + cl * cl * inv_i;
      // Wheel and contact together: the motor brings the wheel to its target
      // and the contact makes the body point roll with it.
      double dp = (r * target - u) / k_b;
      double dm = jw * (target - w.omega_radps) + dp * r;
      auto clamp_motor = [&](double want) {
        const double total = std::clamp(motor_acc[i] + want, -max_motor, max_motor);
        return total - motor_acc[i];
      };
      if (const double allowed = clamp_motor(dm); allowed != dm) {
        dm = allowed;  // torque-limited: the contact shares what the motor gives
        dp = (r * w.omega_radps + r * dm / jw - u) / (k_b + r * r / jw);
      }
      // The ground force, longitudinal and lateral, within the friction circle.
      const Vec2 old_p = contact_acc[i];
      Vec2 p = old_p + fwd * dp + lat * (-l / k_l);
      const double mag = norm(p);
      if (mag > limit[i]) {
        p = p * (limit[i] / mag);
        dp = dot(p - old_p, fwd);  // skidding: the motor drives the wheel alone
        dm = clamp_motor(jw * (target - w.omega_radps) + dp * r);
      }
      contact_acc[i] = p;
      motor_acc[i] += dm;
      apply(i, p - old_p);
      w.omega_radps += (dm - dp * r) / jw;
    }
  }
  for (int i = 0; i < 2; ++i) {
    WheelState& w = wheels_[i];
    w.saturated = std::abs(motor_acc[i]) >= max_motor * (1.0 - 1e-9);
    w.friction_used = limit[i] > 0.0 ? norm(contact_acc[i]) / limit[i] : 1.0;
  }
}

void DriveModel::settle(const BodyState& body, double dt) {
  // Box2D's contacts may have changed the body's velocity after step(); a
  // wheel that grips rolls with the body, a skidding one keeps its own speed.
  const Vec2 fwd{std::cos(body.angle_rad), std::sin(body.angle_rad)};
  for (int i = 0; i < 2; ++i) {
    WheelState& w = wheels_[i];
    if (w.friction_used < 1.0 - 1e-6) {
      const Vec2 arm = rotated(wheel_points_[i] - com_, body.angle_rad);
      const Vec2 v = body.velocity + perp_left(arm) * body.angular_velocity;
      w.omega_radps = dot(v, fwd) / (radius_[i] * (1.0 + w.slip_eps));
    }
    w.encoder_rad += w.omega_radps * dt;
  }
}

}  // namespace sectornav::sim
