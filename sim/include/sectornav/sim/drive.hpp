#pragma once
/// \file
/// The differential drive and its wheel-ground contact. Each drive wheel has
/// a motor that tracks a commanded rim speed with limited torque. The ground
/// force at each wheel, longitudinal and lateral together, is limited by the
/// floor's friction mu times the wheel's normal load, so hard acceleration,
/// fast turns and slippery floors skid. Encoders count the wheel's own
/// rotation: odometry integrates what the wheels did, not what the body did.
///
/// Model, per time step dt (sequential impulses, as Box2D solves its joints;
/// each wheel's motor and contact are solved together, the wheels in turn):
/// - motor i: angular impulse M_i on the wheel towards omega_i = target_i / r,
///   |M_i| <= tau_max dt;
/// - contact i: impulse (P_x, P_y) at the wheel's contact point that removes
///   the slip velocity (forward: body point speed - r_eff omega_i; lateral:
///   body point speed), with |P| <= mu_i N_i dt. The wheel feels -P_x r_eff.
/// N_i comes from the static load on the two wheels and the caster with the
/// centre of mass (nominal plus payload offset). r_eff = r_true (1 + eps_i),
/// where eps_i is the random longitudinal slip: an Ornstein-Uhlenbeck process
/// with standard deviation `slip_noise` and 0.5 s correlation time. The true
/// radii and wheelbase carry UMBmark's Ed and Eb; odometry assumes the nominal.

#include <array>

#include "sectornav/core/geometry.hpp"
#include "sectornav/core/rng.hpp"
#include "sectornav/robot/description.hpp"
#include "sectornav/sim/world_def.hpp"

namespace sectornav::sim {

/// Motor and wheel constants of the drive (not in the scenario: properties
/// of the robot's hardware).
struct MotorDef {
  double wheel_inertia_kgm2 = 2.0e-3;  ///< Wheel plus reflected gear and rotor inertia.
  double max_torque_nm = 0.4;          ///< Largest motor torque: 8 N at the rim, below mu N on a
                                       ///< normal floor, so that a blocked robot stalls.
  int iterations = 6;                  ///< Solver passes per step.
};

/// Planar rigid-body velocity state that the drive acts on (world frame).
struct BodyState {
  Vec2 com;                       ///< Centre of mass, m.
  double angle_rad = 0.0;         ///< Body heading.
  Vec2 velocity;                  ///< Of the centre of mass, m/s.
  double angular_velocity = 0.0;  ///< rad/s.
};

/// One wheel's state.
struct WheelState {
  double omega_radps = 0.0;    ///< Angular speed.
  double encoder_rad = 0.0;    ///< Accumulated rotation (what the encoder counts).
  double slip_eps = 0.0;       ///< Current random slip fraction.
  bool saturated = false;      ///< The motor used its whole torque in the last step.
  double friction_used = 0.0;  ///< |P| / (mu N dt) in the last step, 1 when skidding.
};

/// The drive of one robot. Left is index 0, right index 1.
class DriveModel {
 public:
  DriveModel(const robot::RobotDescription& robot, const SlipDef& slip, const MotorDef& motor = {});

  /// Applies one step of motors and ground contact to `body` with rim-speed
  /// targets (m/s, as the firmware means them: nominal radius). `mu` is the
  /// floor friction under each wheel; `rng` drives the random slip.
  void step(BodyState& body, const std::array<double, 2>& target_mps,
            const std::array<double, 2>& mu, double dt_s, Rng& rng);

  /// Completes the step once the physics engine has moved `body` (and
  /// resolved its collisions): gripping wheels roll with the body, and the
  /// encoders count the step's rotation.
  void settle(const BodyState& body, double dt_s);

  /// Contact points of the wheels in the robot frame (true wheelbase).
  const std::array<Vec2, 2>& wheel_points() const { return wheel_points_; }
  const std::array<WheelState, 2>& wheels() const { return wheels_; }
  double mass_kg() const { return mass_; }
  double inertia_kgm2() const { return inertia_; }
  /// Centre of mass in the robot frame (nominal plus payload).
  Vec2 center_of_mass() const { return com_; }
  /// Normal loads on the wheels, N.
  const std::array<double, 2>& normal_loads() const { return load_; }
  /// Zeroes wheel speeds (not encoders), e.g. after the body was moved.
  void reset_speeds();

 private:
  std::array<Vec2, 2> wheel_points_;
  std::array<double, 2> radius_;  // true radii
  double nominal_radius_;
  std::array<double, 2> load_;
  std::array<WheelState, 2> wheels_;
  double mass_, inertia_;
  Vec2 com_;
  double slip_noise_;
  MotorDef motor_;
};

}  // namespace sectornav::sim
