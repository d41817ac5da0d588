#pragma once
/// \file
/// Scenario files (DESIGN.md, "Scenario files") and the definition structs the
/// loader produces. Domain code receives these structs and never sees YAML.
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
/// | `navigator.relocalize_after` | 1              | cycles in a row whose localization failed, or left most of the scan unexplained, before the robot takes itself for lost (kidnapped) and localizes globally; 0: never |
/// | `video.fps`                  | 30             | frames per second of a run's video |
/// | `video.speed`                | 10             | simulated seconds per second of video |
/// | `video.size`                 | [1280, 720]    | frame width and height in pixels |
/// | `video.sectors`              | true           | tint the sectors by visibility number |
/// | `sim.seed`                   | 1              | seed of the run's random number generator |
/// | `sim.time_step`              | 0.01           | seconds per physics step, in (0, 0.1] |
// clang-format on

#include <cstdint>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "sectornav/core/geometry.hpp"
#include "sectornav/core/map.hpp"

namespace sectornav {

/// Length units a scenario file may use.
enum class LengthUnit { Metre, Centimetre, Millimetre, Inch, Foot };

/// Parses "m", "cm", "mm", "inch" or "ft"; std::nullopt otherwise.
std::optional<LengthUnit> parse_length_unit(std::string_view text);
/// Metres per one unit (e.g. 0.0254 for inches).
double metres_per(LengthUnit unit);
/// The spelling used in scenario files ("inch", ...).
const char* unit_name(LengthUnit unit);

/// The sonar: its physical limits (DESIGN.md, "Sonar limits") and the
/// acoustic model of the simulator.
struct SonarDef {
  /// How the simulator makes a reading. Acoustic: the fan of rays with the
  /// incidence limit, specular bounces and retroreflecting corners. Ray: one
  /// ray along the beam's axis, the nearest surface at any incidence, no
  /// corners or ghosts (the model of MobileSim, AMRISim and Stage). Both keep
  /// the range limits, the noise and the dropouts.
  enum class Model { Acoustic, Ray };
  Model model = Model::Acoustic;
  double min_range_m = 0.0;        ///< Echoes nearer than this are lost (blanking).
  double max_range_m = 0.0;        ///< No echo from farther than this.
  double max_incidence_rad = 0.0;  ///< Largest angle between beam and wall normal that echoes.
  double beam_half_angle_rad = 15.0 * std::numbers::pi / 180.0;  ///< Half-width of a beam.
  int fan_rays = 9;                    ///< Rays cast across the beam per firing.
  double firing_rate_hz = 10.0;        ///< Firings per second of each transducer.
  std::vector<int> firing_order;       ///< Transducers in firing order; empty: 0, 1, ..., n-1.
  double range_noise_m = 0.005;        ///< Range noise standard deviation, constant part.
  double range_noise_fraction = 0.01;  ///< Range noise standard deviation per metre of range.
  double dropout_probability = 0.01;   ///< Chance that a firing hears nothing.
  int max_bounces = 2;                 ///< Specular reflections before a ray is lost.
  /// Echoes that arrive within this distance of the first merge into one
  /// reading; a concave corner among them names it (the strongest return).
  double echo_resolution_m = 0.05;

  /// The three limits of DESIGN.md with every other field at its default.
  static SonarDef limits(double min_range_m, double max_range_m, double max_incidence_rad) {
    SonarDef s;
    s.min_range_m = min_range_m;
    s.max_range_m = max_range_m;
    s.max_incidence_rad = max_incidence_rad;
    return s;
  }
};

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

/// The localizer: the odometry motion model (rotation-translation-rotation,
/// Thrun, Burgard and Fox, "Probabilistic Robotics", table 5.6) and the size
/// of the uncertainty region. SI units.
struct LocalizerDef {
  double alpha1 = 0.002;   ///< Rotation variance per squared rotation.
  double alpha2 = 0.0002;  ///< Rotation variance (rad^2) per squared translation (m^2).
  double alpha3 = 0.0008;  ///< Translation variance per squared translation.
  double alpha4 = 0.0001;  ///< Translation variance (m^2) per squared rotation (rad^2).
  double sigma_k = 3.0;    ///< The uncertainty region is the k-sigma ellipse.
};

/// The roadmap planner (nav/roadmap.hpp). SI units.
struct PlannerDef {
  enum class Sampler { MedialAxis, Uniform, MaxClearance };
  int nodes = 300;                        ///< Roadmap nodes (more while disconnected, up to 3x).
  int neighbours = 10;                    ///< k nearest nodes a new node tries to connect to.
  Sampler sampler = Sampler::MedialAxis;  ///< How nodes are sampled.
  /// w >= 0: a sample in a sector of visibility number v is kept with
  /// odds (1 + w v) / (1 + w vmax) and tries round(w v) more connections.
  double sector_weight = 0.5;
  double margin_m = 0.03;             ///< Clearance beyond the circumscribed radius.
  std::optional<std::uint64_t> seed;  ///< Seed of the samples; empty: the run's seed.
};

/// The navigator loop (nav/navigator.hpp). SI units.
struct NavigatorDef {
  enum class Strategy { Sectors, FixedInterval, DeadReckoning };
  Strategy strategy = Strategy::Sectors;  ///< Where the robot stops to localize.
  double interval_m = 1.0;                ///< FixedInterval: path length between localizations.
  double max_subgoal_distance_m = 4.0;    ///< Path length to a subgoal, at most.
  double goal_tolerance_m = 0.03;         ///< Believed position this close to the goal...
  double goal_ellipse_m = 0.15;           ///< ...with a semi-major axis at most this: done.
  double max_speed_mps = 0.3;             ///< Cruise speed of the path follower.
  double lookahead_m = 0.25;              ///< Pure-pursuit lookahead.
  int max_iterations = 40;                ///< Cycles before giving up.
  double max_time_s = 1200.0;             ///< Robot-clock time before giving up.
  int scan_steps = 60;                    ///< Stops of a scan; 0: continuous.
  double backoff_m = 0.15;                ///< Backed off after a stall.
  double blocked_radius_m = 0.3;          ///< A bump's spot in the record: twice its radius.
  bool local_controller = true;  ///< VFH+ around obstacle evidence (false: pure pursuit only).
  /// Failed (or unexplained) cycles in a row before global relocalization (0: never).
  int relocalize_after = 1;
};

/// Videos of runs (tools/). Command-line options override these.
struct VideoDef {
  double fps = 30.0;    ///< Frames per second.
  double speed = 10.0;  ///< Simulated seconds per second of video.
  int width_px = 1280;  ///< Frame size.
  int height_px = 720;
  bool sectors = true;  ///< Tint the sectors by visibility number.
};

const char* sampler_name(PlannerDef::Sampler s);
const char* strategy_name(NavigatorDef::Strategy s);
/// Parses a strategy name ("sectors", "fixed-interval", "dead-reckoning").
std::optional<NavigatorDef::Strategy> parse_strategy(std::string_view text);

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
  WorldDef world;
  RobotDef robot;
  SonarDef sonar;
  SlipDef slip;
  SimDef sim;
  LocalizerDef localizer;
  PlannerDef planner;
  NavigatorDef navigator;
  VideoDef video;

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

}  // namespace sectornav
