#include "sectornav/robot/description.hpp"

#include <cmath>
#include <numbers>

namespace sectornav::robot {

namespace {
constexpr double kMm = 0.001;
}  // namespace

RobotDescription amigobot(AmigoSubtype subtype) {
  RobotDescription d;
  d.name = subtype == AmigoSubtype::Amigo ? "amigo" : "amigo-sh";
  d.length_m = 0.330;
  d.width_m = 0.279;
  d.radius_m = 0.180;
  // The body is rounded at the corners; an octagon inside the 180 mm circle.
  const double hx = 0.5 * d.length_m, hy = 0.5 * d.width_m;
  d.footprint = {{hx, -0.065}, {hx, 0.065},   {0.100, hy},   {-0.100, hy},
                 {-hx, 0.065}, {-hx, -0.065}, {-0.100, -hy}, {0.100, -hy}};
  // Not in the ARCOS fact sheet: measured estimates of the drive geometry.
  d.wheel_base_m = 0.240;
  d.wheel_radius_m = 0.050;
  d.mass_kg = 3.6;
  d.center_of_mass = {-0.020, 0.0};
  d.caster = {-0.130, 0.0};
  d.max_speed_mps = 1.0;
  d.max_rot_speed_radps = 300.0 * kDeg;
  d.max_accel_mps2 = 0.5;
  d.max_rot_accel_radps2 = 200.0 * kDeg;
  struct Mount {
    double x_mm, y_mm, heading_deg;
  };
  const Mount amigo[8] = {{76, 100, 90},   {125, 75, 41},   {150, 30, 15},     {150, -30, -15},
                          {125, -75, -41}, {76, -100, -90}, {-140, -58, -145}, {-140, 58, 145}};
  const Mount amigo_sh[8] = {{70, 100, 90},   {125, 75, 41},   {144, 30, 15},     {144, -30, -15},
                             {120, -75, -41}, {70, -100, -90}, {-146, -58, -145}, {-146, 58, 145}};
  for (const Mount& m : subtype == AmigoSubtype::Amigo ? amigo : amigo_sh)
    d.sonars.push_back({m.x_mm * kMm, m.y_mm * kMm, m.heading_deg * kDeg});
  return d;
}

Pose2 compose(const Pose2& robot, const Pose2& local) {
  const Vec2 p = robot.position() + rotated(local.position(), robot.heading_rad);
  return {p.x, p.y, wrap_angle(robot.heading_rad + local.heading_rad)};
}

Pose2 between(const Pose2& from, const Pose2& to) {
  const Vec2 d = rotated(to.position() - from.position(), -from.heading_rad);
  return {d.x, d.y, wrap_angle(to.heading_rad - from.heading_rad)};
}

}  // namespace sectornav::robot
