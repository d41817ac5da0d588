#pragma once
/// \file
/// Scenario files (DESIGN.md, "Scenario files") and the definition structs the
/// loader produces. Domain code receives these structs and never sees YAML.
///
/// Keys read here, their units and defaults (lengths in the file's `units`,
/// angles in degrees; everything is converted to metres and radians):
///
/// | key                      | required | default          | meaning |
/// |--------------------------|----------|------------------|---------|
/// | `name`                   | no       | file stem        | scenario name |
/// | `units`                  | yes      |                  | m, cm, mm, inch or ft |
/// | `map.boundary`           | yes      |                  | outer polygon, >= 3 vertices |
/// | `map.obstacles`          | no       | none             | known obstacle polygons |
/// | `world.unknown_obstacles`| no       | none             | `circle: {center, radius}` or
/// `polygon: [...]`, simulator only | | `robot.model`            | no       | amigobot         |
/// built-in robot description | | `robot.start`            | yes      |                  | [x, y,
/// heading_deg] | | `robot.goal`             | yes      |                  | [x, y] or [x, y,
/// heading_deg] | | `sonar.min_range`        | yes      |                  | > 0, < max_range | |
/// `sonar.max_range`        | yes      |                  | > min_range | | `sonar.max_incidence`
/// | yes      |                  | degrees, in (0, 90) |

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

/// The sonar's physical limits (DESIGN.md, "Sonar limits").
struct SonarDef {
  double min_range_m = 0.0;        ///< Echoes nearer than this are lost (blanking).
  double max_range_m = 0.0;        ///< No echo from farther than this.
  double max_incidence_rad = 0.0;  ///< Largest angle between beam and wall normal that echoes.
};

/// An obstacle that the simulated world has and the robot's map does not.
struct UnknownObstacle {
  enum class Shape { Circle, Polygon };
  Shape shape = Shape::Circle;
  Vec2 center;          ///< Circle centre, metres.
  double radius_m = 0;  ///< Circle radius, metres.
  Ring polygon;         ///< Polygon vertices, metres.
};

/// What only the simulated world has.
struct WorldDef {
  std::vector<UnknownObstacle> unknown_obstacles;
};

/// The robot and its task.
struct RobotDef {
  std::string model = "amigobot";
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

/// Reads and validates a scenario file. Throws ScenarioError.
Scenario load_scenario(const std::string& path);
/// Parses scenario text; `source` names it in messages. Throws ScenarioError.
Scenario parse_scenario(std::string_view yaml_text, const std::string& source);

}  // namespace sectornav
