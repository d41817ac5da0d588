#pragma once
/// \file
/// Scenario files (DESIGN.md, "Scenario files"): one file read into the
/// definitions of every module — SonarDef (core, what sectors/ sees), the
/// simulator's (sim/world_def.hpp), the navigator's, planner's, motion
/// model's and localizer's (nav/), the video's (tools/render). Each class
/// takes its own definition; no module below tools/ sees a Scenario or YAML.
///
// clang-format off
/// Keys read here, their units and defaults (lengths in the file's `units`,
/// angles in degrees; everything is converted to metres and radians):
///
/// | key                          | default        | meaning |
/// |------------------------------|----------------|---------|
/// | `name`                       | file stem      | scenario name |
/// | `units`                      | required       | m, cm, mm, inch or ft |
/// | `map.boundary`               | required       | outer polygon, >= 3 vertices |
/// | `map.obstacles`              | none           | known obstacle polygons |
/// | `world.unknown_obstacles`    | none           | `circle: {center, radius}` or `polygon: [...]`; simulator only |
/// | `world.movers`               | none           | `circle: {radius}` or `polygon: [...]` about its centre, `path: [[x, y], ...]`, `speed` (units/s), `loop`; simulator only |
/// | `world.kidnap`               | none           | `[{at: T, to: [x, y, heading]}, ...]`: at robot time T (s) the robot is carried to the pose, odometry unchanged; simulator only |
/// | `robot.model`                | amigobot       | built-in robot description |
/// | `robot.subtype`              | as reported    | amigo or amigo-sh: ARCOS subtype (else the robot's SYNC2 subclass; the simulator: amigo) |
/// | `robot.start`                | required       | [x, y, heading_deg] |
/// | `robot.goal`                 | required       | [x, y] or [x, y, heading_deg] |
/// | `sonar.min_range`            | required       | > 0, < max_range; blanking distance |
/// | `sonar.max_range`            | required       | > min_range |
/// | `sonar.max_incidence`        | required       | degrees, in (0, 90) |
/// | `sonar.beam_half_angle`      | 15             | degrees, in (0, 90): half-width of the beam |
/// | `sonar.fan_rays`             | 9              | rays cast across the beam per firing, >= 1 |
/// | `sonar.firing_rate`          | 10             | Hz, firings per second of each transducer |
/// | `sonar.firing_order`         | [0, 1, ..., 7] | transducer indices in firing order, each once |
/// | `sonar.range_noise`          | 0.005 m        | standard deviation of the range noise, constant part |
/// | `sonar.range_noise_fraction` | 0.01           | standard deviation of the range noise, fraction of range |
/// | `sonar.dropout`              | 0.01           | probability that a firing hears nothing |
/// | `sonar.max_bounces`          | 2              | specular reflections a ray may take before it is lost |
/// | `sonar.echo_resolution`      | 0.05 m         | echoes this close to the first merge with it; a corner among them names the reading |
/// | `sonar.model`                | acoustic       | acoustic (fan, incidence limit, bounces, corners) or ray (one axial ray, nearest hit) |
/// | `slip.friction`              | 0.7            | floor friction coefficient mu of the wheels |
/// | `slip.floor_patches`         | none           | list of `{polygon: [...], friction: mu}`; first match wins |
/// | `slip.wheel_diameter_ratio`  | 1              | UMBmark Ed = right / left wheel diameter |
/// | `slip.wheelbase_ratio`       | 1              | UMBmark Eb = true / nominal wheelbase |
/// | `slip.slip_noise`            | 0.005          | standard deviation of each wheel's random longitudinal slip |
/// | `slip.payload_offset`        | [0, 0]         | shift of the centre of mass in the robot frame (x forward) |
/// | `localizer.alpha1`           | 0.002          | rotation variance per squared rotation (rad^2/rad^2) |
/// | `localizer.alpha2`           | 0.0002 rad^2/m^2 | rotation variance per squared translation (file: rad^2 per unit^2) |
/// | `localizer.alpha3`           | 0.0008         | translation variance per squared translation (m^2/m^2) |
/// | `localizer.alpha4`           | 0.0001 m^2/rad^2 | translation variance per squared rotation (file: unit^2 per rad^2) |
/// | `localizer.sigma_k`          | 3              | the uncertainty region is the k-sigma ellipse, k > 0 |
/// | `localizer.method`           | sectors        | the navigator's tracking method: sectors, ekf, mcl, mcl-raycast or mcl-field (global localization always uses the sectors) |
/// | `planner.nodes`              | 300            | roadmap nodes, >= 2; grown by a quarter at a time (up to 3x) while the graph is disconnected |
/// | `planner.neighbours`         | 10             | k: connections tried from each node to its nearest nodes |
/// | `planner.sampler`            | medial-axis    | medial-axis (MAPRM retraction), uniform, or max-clearance (OMPL's) |
/// | `planner.sector_weight`      | 0.5            | w >= 0: a sample in a sector of visibility v is kept with odds (1 + w v) / (1 + w vmax); k grows by round(w v) |
/// | `planner.margin`             | 0.03 m         | clearance kept beyond the robot's circumscribed radius |
/// | `planner.seed`               | sim.seed       | seed of the roadmap's samples |
/// | `navigator.strategy`         | sectors        | sectors (localizable subgoals), fixed-interval (localize every `interval`), dead-reckoning (never localize) |
/// | `navigator.interval`         | 1 m            | fixed-interval: path length between two localizations |
/// | `navigator.max_subgoal_distance` | 4 m        | a subgoal is at most this far along the path |
/// | `navigator.goal_tolerance`   | 0.03 m         | the run ends when the believed position is this close to the goal... |
/// | `navigator.goal_ellipse`     | 0.15 m         | ...and the semi-major axis of its uncertainty region is at most this |
/// | `navigator.max_speed`        | 0.3 m/s        | cruise speed of the path follower |
/// | `navigator.lookahead`        | 0.25 m         | pure-pursuit lookahead distance |
/// | `navigator.max_iterations`   | 40             | plan-drive-scan-localize cycles before the run gives up |
/// | `navigator.max_time`         | 1200 s         | robot clock time before the run gives up |
/// | `navigator.scan_steps`       | 60             | stops of a 360-degree scan (0: continuous turn) |
/// | `navigator.backoff`          | 0.15 m         | distance backed off after a stall or bump |
/// | `navigator.blocked_radius`   | 0.3 m          | diameter of a bump's spot in the record and the video (the obstacle itself goes into the navigator's obstacle layer) |
/// | `navigator.local_controller` | vfh            | vfh (VFH+ steers around obstacle evidence between waypoints) or none (pure pursuit only, for comparison) |
/// | `navigator.traffic`          | avoid          | avoid (no stop where the obstacle layer saw something move on, a lane people walk; a robot standing there backs out before it scans or waits) or ignore |
/// | `navigator.relocalize_after` | 1              | cycles in a row whose localization failed, or left most of the scan unexplained, before the robot takes itself for lost (kidnapped) and localizes globally; 0: never |
/// | `video.fps`                  | 30             | frames per second of a run's video |
/// | `video.speed`                | 10             | simulated seconds per second of video |
/// | `video.size`                 | [1280, 720]    | frame width and height in pixels |
/// | `video.sectors`              | true           | tint the sectors by visibility number |
/// | `sim.seed`                   | 1              | seed of the run's random number generator |
/// | `sim.time_step`              | 0.01           | seconds per physics step, in (0, 0.1] |
// clang-format on

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "render/video_def.hpp"
#include "sectornav/core/geometry.hpp"
#include "sectornav/core/map.hpp"
#include "sectornav/core/sonar.hpp"
#include "sectornav/core/units.hpp"
#include "sectornav/nav/belief.hpp"
#include "sectornav/nav/localizer.hpp"
#include "sectornav/nav/navigator.hpp"
#include "sectornav/nav/roadmap.hpp"
#include "sectornav/nav/sector_localizer.hpp"
#include "sectornav/sim/world_def.hpp"

namespace sectornav {

/// The robot and its task.
struct RobotDef {
  std::string model = "amigobot";
  std::string subtype;  ///< "amigo", "amigo-sh", or empty: what the robot reports.
  Pose2 start;
  Vec2 goal;
  std::optional<double> goal_heading_rad;
};

/// A loaded, validated scenario in SI units.
struct Scenario {
  std::string name;
  std::string source;  ///< File name used in messages.
  LengthUnit units = LengthUnit::Metre;
  Map map;
  sim::WorldDef world;
  RobotDef robot;
  SonarDef sonar;
  sim::SlipDef slip;
  sim::SimDef sim;
  nav::MotionModelDef motion;   ///< The `localizer` section's alpha1 ... alpha4.
  nav::LocalizerDef localizer;  ///< `localizer.sigma_k` is its k.
  nav::PlannerDef planner;
  nav::NavigatorDef navigator;
  tools::VideoDef video;

  /// Metres per unit of the scenario file.
  double unit_m() const { return metres_per(units); }
};

/// A scenario that cannot be used, located in its file. what() reads
/// "file:line:column: message"; line and column count from 1.
class ScenarioError : public std::runtime_error {
 public:
  ScenarioError(std::string file, int line, int column, std::string message);
  const std::string& file() const { return file_; }
  int line() const { return line_; }
  int column() const { return column_; }
  const std::string& message() const { return message_; }

 private:
  std::string file_;
  int line_;
  int column_;
  std::string message_;
};

/// A value given for one key of a scenario from outside its file (`batch
/// --set`): `key` is a dotted path through the file's mappings, with list
/// indices from 0 (`slip.friction`, `world.movers.0.speed`); `value` is YAML
/// text (`0.3`, `[1, 2, 0]`). Missing mappings on the way are created.
struct ScenarioOverride {
  std::string key;
  std::string value;
  /// "KEY=VALUE", as a message names it.
  std::string text() const { return key + "=" + value; }
};

/// Reads and validates a scenario file, with `overrides` applied to its YAML
/// before validation. Throws ScenarioError; an error in a value given by an
/// override reads "file: --set KEY=VALUE: message", and one elsewhere while
/// overrides apply names them after the message.
Scenario load_scenario(const std::string& path,
                       const std::vector<ScenarioOverride>& overrides = {});
/// Parses scenario text; `source` names it in messages. Throws ScenarioError.
Scenario parse_scenario(std::string_view yaml_text, const std::string& source,
                        const std::vector<ScenarioOverride>& overrides = {});

/// What a simulated robot of the scenario is made from.
sim::SimRobotDef sim_robot_def(const Scenario& sc);
/// What the scenario's navigator is made from (its task and definitions).
nav::NavigatorSetup navigator_setup(const Scenario& sc);

}  // namespace sectornav
