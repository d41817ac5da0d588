#pragma once
/// \file
/// What a navigator may know about a robot's body: footprint, drive geometry,
/// sonar mounts and limits. Robot frame: x forward, y left, origin at the
/// midpoint of the drive wheels, metres and radians.

#include <string>
#include <vector>

#include "sectornav/core/geometry.hpp"

namespace sectornav::robot {

/// A differential-drive robot with a ring of sonar transducers.
struct RobotDescription {
  std::string name;                   ///< e.g. "amigo".
  double length_m = 0.0;              ///< Body length along x.
  double width_m = 0.0;               ///< Body width along y.
  double radius_m = 0.0;              ///< Radius of the circle about the origin enclosing the body.
  Ring footprint;                     ///< Body outline in the robot frame, counter-clockwise.
  double wheel_base_m = 0.0;          ///< Distance between the drive wheels' contact points.
  double wheel_radius_m = 0.0;        ///< Nominal wheel radius (what odometry assumes).
  double mass_kg = 0.0;               ///< Mass without payload.
  Vec2 center_of_mass;                ///< Nominal centre of mass in the robot frame.
  Vec2 caster;                        ///< Caster contact point in the robot frame.
  double max_speed_mps = 0.0;         ///< Largest forward speed.
  double max_rot_speed_radps = 0.0;   ///< Largest rotation speed.
  double max_accel_mps2 = 0.0;        ///< Acceleration the firmware's velocity ramp allows.
  double max_rot_accel_radps2 = 0.0;  ///< Angular acceleration of that ramp.
  std::vector<Pose2> sonars;          ///< Transducer poses in the robot frame.
  double sonar_cycle_s = 0.0;  ///< Time for every transducer to fire once (backend-dependent).
};

/// Robot subtypes of the AmigoBot (ARCOS: "amigo" and "amigo-sh").
enum class AmigoSubtype { Amigo, AmigoSh };

/// The AmigoBot's description for a subtype: body 330 x 279 mm, radius 180 mm,
/// 8 sonars at the ARCOS poses, 1 m/s and 300 deg/s. sonar_cycle_s is left 0:
/// the backend knows its firing rate.
RobotDescription amigobot(AmigoSubtype subtype = AmigoSubtype::Amigo);

/// Pose of a point given in the robot frame, for a robot at `robot` in the world.
Pose2 compose(const Pose2& robot, const Pose2& local);
/// The motion from `from` to `to` expressed in the frame of `from`.
Pose2 between(const Pose2& from, const Pose2& to);

}  // namespace sectornav::robot
