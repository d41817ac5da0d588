#pragma once
/// \file
/// The simulator's definitions (Box2D's definition structs): wheel slip, the
/// objects only the simulated world has, the physics step, and SimRobotDef,
/// everything a simulated robot is built from. The scenario loader fills
/// them; nothing below tools/ sees a scenario.

#include <cstdint>
#include <vector>

#include "sectornav/core/geometry.hpp"
#include "sectornav/core/map.hpp"
#include "sectornav/core/sonar.hpp"

namespace sectornav::sim {

/// A floor region with its own friction (a polished or wet area).
struct FloorPatch {
  Ring polygon;           ///< Metres.
  double friction = 0.0;  ///< Coefficient mu.
};

/// Wheel-ground contact and the systematic odometry errors of the simulator.
struct SlipDef {
  double friction = 0.7;                  ///< Floor friction coefficient mu.
  std::vector<FloorPatch> floor_patches;  ///< Regions with their own mu; the first match wins.
  double wheel_diameter_ratio = 1.0;      ///< UMBmark Ed: right over left wheel diameter.
  double wheelbase_ratio = 1.0;           ///< UMBmark Eb: true over nominal wheelbase.
  double slip_noise = 0.005;              ///< Std. dev. of each wheel's random relative slip.
  Vec2 payload_offset;                    ///< Centre-of-mass shift in the robot frame, metres.
};

/// Simulation settings.
struct SimDef {
  std::uint64_t seed = 1;     ///< Seed of the run's random number generator.
  double time_step_s = 0.01;  ///< Physics step.
};

/// An obstacle that the simulated world has and the robot's map does not.
struct UnknownObstacle {
  enum class Shape { Circle, Polygon };
  Shape shape = Shape::Circle;
  Vec2 center;          ///< Circle centre, metres.
  double radius_m = 0;  ///< Circle radius, metres.
  Ring polygon;         ///< Polygon vertices, metres.
};

/// An obstacle that moves and that the robot's map does not have (a person, a
/// cart): a circle or a polygon about its centre that follows `path` at
/// `speed_mps`, starting at the first waypoint at time 0, back and forth when
/// `loop`, else stopping at the last waypoint.
struct Mover {
  UnknownObstacle::Shape shape = UnknownObstacle::Shape::Circle;
  double radius_m = 0;     ///< Circle radius, metres.
  Ring polygon;            ///< Polygon vertices about the centre, metres.
  std::vector<Vec2> path;  ///< Waypoints of the centre, metres (at least one).
  double speed_mps = 0;
  bool loop = false;
  /// Where the centre is at time t (seconds from the start of the run).
  Vec2 position_at(double t_s) const;
  /// The outline at time t: the circle's centre and radius, or the polygon
  /// moved to the centre.
  Ring polygon_at(double t_s) const;
};

/// The robot picked up and put down elsewhere (the kidnapped robot), at
/// robot time `at_s`: its odometry does not see it.
struct Kidnap {
  double at_s = 0.0;
  Pose2 to;  ///< Metres, radians.
};

/// What only the simulated world has.
struct WorldDef {
  std::vector<UnknownObstacle> unknown_obstacles;
  std::vector<Mover> movers;
  std::vector<Kidnap> kidnaps;  ///< In time order.
};

/// Everything a simulated robot and its world are made from.
struct SimRobotDef {
  Map map;      ///< The building's walls (those the robot's map has).
  Pose2 start;  ///< The robot's true pose, and its odometry, at time 0.
  SonarDef sonar;
  SlipDef slip;
  WorldDef world;  ///< What the map lacks: unknown obstacles, movers, kidnaps.
  SimDef sim;
};

}  // namespace sectornav::sim
