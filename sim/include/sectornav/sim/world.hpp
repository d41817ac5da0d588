#pragma once
/// \file
/// The simulated world: a Box2D world seen from above (no gravity, metres,
/// fixed time step) with the map's walls and the unknown obstacles as static
/// bodies, the movers as kinematic bodies that follow their paths, one AmigoBot as a dynamic body
/// driven by the DriveModel, and the acoustic sonar over the same geometry. Knows the truth; a
/// navigator only ever sees it through SimRobot's Robot interface.
///
/// Box2D is an implementation detail: no Box2D type appears in this header.

#include <array>
#include <memory>
#include <utility>
#include <vector>

#include "sectornav/core/rng.hpp"
#include "sectornav/robot/description.hpp"
#include "sectornav/sim/acoustic_sonar.hpp"
#include "sectornav/sim/drive.hpp"
#include "sectornav/sim/world_def.hpp"

namespace sectornav::sim {

/// Work split of the simulation, for benchmarks (seconds of wall time).
struct WorldTimings {
  double physics_s = 0.0;  ///< Drive model and Box2D step.
  double sonar_s = 0.0;    ///< Acoustic ray casts.
};

/// Contacts with one kind of body over a run, from the physics at every step.
struct ContactTally {
  int count = 0;                   ///< Contacts begun: steps touching after one that did not.
  double duration_s = 0.0;         ///< Simulated time spent touching.
  double max_penetration_m = 0.0;  ///< Deepest overlap of the true footprint (Box2D's slop).
};

/// The start of one contact.
struct ContactEvent {
  enum class With { Known, Unknown, Mover };
  With with = With::Known;
  double t_s = 0.0;  ///< Simulated time.
  Vec2 point;        ///< Where the bodies touch (world frame).
};

/// What the robot touched.
struct Contacts {
  ContactTally known;    ///< The map's walls and known obstacles.
  ContactTally unknown;  ///< Unknown obstacles, and movers the robot ran into.
  ContactTally mover;    ///< Movers that ran into the robot, and walls they pushed it into
                         ///< (within a second): not the navigator's doing.
  std::vector<ContactEvent> events;  ///< Every contact's start, in time order.
};

class World {
 public:
  /// Builds the world of `def` with the robot at `def.start`.
  /// `rng` seeds the slip and sonar noise streams.
  World(const SimRobotDef& def, const robot::RobotDescription& robot, const Rng& rng,
        const MotorDef& motor = {});
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  /// Moves the robot to `pose` at rest (wheel speeds zeroed, encoders kept).
  void place(const Pose2& pose);
  /// Advances one time step with the motors tracking rim speeds
  /// `target_mps` (left, right; nominal radius).
  void step(const std::array<double, 2>& target_mps);

  /// The robot's true pose (midpoint of the drive wheels).
  Pose2 pose() const;
  /// The robot's true body velocity: forward m/s and rad/s.
  std::array<double, 2> body_velocity() const;
  double time_step_s() const { return dt_; }
  /// True when the body touches a wall or an obstacle.
  bool touching() const { return touching_; }
  /// Every contact since the world was built (or since reset_contacts()).
  const Contacts& contacts() const { return contacts_; }
  void reset_contacts() { contacts_ = {}; }
  /// Simulated time since the world was built: the movers' clock.
  double time_s() const { return static_cast<double>(steps_) * dt_; }
  /// The movers' outlines now (circles as their centre and radius in
  /// `mover_circles`, polygons as rings), for drawing.
  std::vector<Ring> mover_polygons() const;
  std::vector<std::pair<Vec2, double>> mover_circles() const;
  /// Per wheel: pushing against something with the motor at its torque limit.
  const std::array<bool, 2>& stalled() const { return stalled_; }
  const DriveModel& drive() const { return drive_; }

  /// One firing of transducer `sonar` from the current true pose.
  Echo fire(int sonar, bool noiseless = false);
  const SonarScene& scene() const { return scene_; }
  const AcousticSonar& sonar() const { return sonar_; }
  /// True when the robot's footprint at `pose` overlaps a wall or an obstacle
  /// (known or unknown).
  bool collides(const Pose2& pose) const;
  /// Floor friction at a point: the first patch that contains it, else the floor's.
  double friction_at(Vec2 p) const;

  /// Accumulated cost split; measured only when enabled (it reads the clock).
  void enable_timings(bool on) { timing_ = on; }
  const WorldTimings& timings() const { return timings_; }

 private:
  struct Physics;  // the Box2D world and bodies
  std::unique_ptr<Physics> physics_;
  robot::RobotDescription robot_;
  SlipDef slip_;
  double dt_;
  DriveModel drive_;
  SonarScene scene_;
  AcousticSonar sonar_;
  Rng slip_rng_, sonar_rng_;
  void move_movers();
  void tally_contacts(Vec2 robot_velocity);

  std::vector<Mover> movers_;
  long steps_ = 0;
  bool touching_ = false;
  bool touching_known_ = false, touching_unknown_ = false, touching_mover_ = false;
  bool mover_at_fault_ = false;  ///< Of the current contact with a mover.
  bool known_pushed_ = false;    ///< The current contact with a wall followed a mover's push.
  double last_mover_touch_s_ = -1e300;
  Contacts contacts_;
  std::array<bool, 2> stalled_{};
  bool timing_ = false;
  WorldTimings timings_;
};

}  // namespace sectornav::sim
