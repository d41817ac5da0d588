#include "sectornav/core/scenario.hpp"

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>
#include <numbers>
#include <set>
#include <sstream>

namespace sectornav {

std::optional<LengthUnit> parse_length_unit(std::string_view t) {
  if (t == "m") return LengthUnit::Metre;
  if (t == "cm") return LengthUnit::Centimetre;
  if (t == "mm") return LengthUnit::Millimetre;
  if (t == "inch") return LengthUnit::Inch;
  if (t == "ft") return LengthUnit::Foot;
  return std::nullopt;
}

double metres_per(LengthUnit u) {
  switch (u) {
    case LengthUnit::Metre:
      return 1.0;
    case LengthUnit::Centimetre:
      return 0.01;
    case LengthUnit::Millimetre:
      return 0.001;
    case LengthUnit::Inch:
      return 0.0254;
    case LengthUnit::Foot:
      return 0.3048;
  }
  return 1.0;
}

const char* unit_name(LengthUnit u) {
  switch (u) {
    case LengthUnit::Metre:
      return "m";
    case LengthUnit::Centimetre:
      return "cm";
    case LengthUnit::Millimetre:
      return "mm";
    case LengthUnit::Inch:
      return "inch";
    case LengthUnit::Foot:
      return "ft";
  }
  return "m";
}

ScenarioError::ScenarioError(std::string file, int line, int column, std::string message)
    : std::runtime_error(file + ":" + std::to_string(line) + ":" + std::to_string(column) + ": " +
                         message),
      file_(std::move(file)),
      line_(line),
      column_(column),
      message_(std::move(message)) {}

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// Reads YAML nodes into definition structs, raising ScenarioError located at
// the node at fault.
class Reader {
 public:
  explicit Reader(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void fail(const YAML::Node& at, const std::string& message) const {
    const YAML::Mark m = at.Mark();
    throw ScenarioError(source_, m.line + 1, m.column + 1, message);
  }

  // A mapping whose keys must all be in `allowed`.
  void expect_map(const YAML::Node& node, const std::string& what,
                  std::initializer_list<const char*> allowed) const {
    if (!node.IsMap()) fail(node, what + " must be a mapping");
    std::set<std::string> keys(allowed.begin(), allowed.end());
    for (auto it = node.begin(); it != node.end(); ++it) {
      if (!it->first.IsScalar()) fail(it->first, "keys of " + what + " must be names");
      const std::string k = it->first.Scalar();
      if (!keys.count(k)) {
        std::string list;
        for (const char* a : allowed) list += std::string(list.empty() ? "" : ", ") + a;
        fail(it->first, "unknown key '" + k + "' in " + what + " (expected one of: " + list + ")");
      }
    }
  }

  YAML::Node require(const YAML::Node& map, const char* key, const std::string& what) const {
    const YAML::Node n = map[key];
    if (!n) fail(map, "missing required key '" + std::string(key) + "' in " + what);
    return n;
  }

  double number(const YAML::Node& n, const std::string& what) const {
    if (!n.IsScalar()) fail(n, what + " must be a number");
    try {
      return n.as<double>();
    } catch (const YAML::Exception&) {
      fail(n, what + " must be a number, got '" + n.Scalar() + "'");
    }
  }

  std::string text(const YAML::Node& n, const std::string& what) const {
    if (!n.IsScalar()) fail(n, what + " must be a string");
    return n.Scalar();
  }

  std::vector<double> numbers(const YAML::Node& n, const std::string& what, std::size_t min_count,
                              std::size_t max_count) const {
    if (!n.IsSequence()) fail(n, what + " must be a list of numbers");
    if (n.size() < min_count || n.size() > max_count) {
      const std::string count =
          min_count == max_count ? std::to_string(min_count)
                                 : std::to_string(min_count) + " or " + std::to_string(max_count);
      fail(n, what + " must have " + count + " numbers, got " + std::to_string(n.size()));
    }
    std::vector<double> out;
    for (std::size_t i = 0; i < n.size(); ++i) out.push_back(number(n[i], what));
    return out;
  }

  Vec2 point(const YAML::Node& n, const std::string& what, double scale) const {
    const auto v = numbers(n, what, 2, 2);
    return {v[0] * scale, v[1] * scale};
  }

  Ring ring(const YAML::Node& n, const std::string& what, double scale) const {
    if (!n.IsSequence()) fail(n, what + " must be a list of [x, y] vertices");
    Ring r;
    for (std::size_t i = 0; i < n.size(); ++i)
      r.push_back(point(n[i], what + " vertex " + std::to_string(i), scale));
    return r;
  }

  const std::string& source() const { return source_; }

 private:
  std::string source_;
};

// Location of a map problem: the vertex if named, else the polygon.
YAML::Node problem_node(const YAML::Node& polygon, const MapProblem& p) {
  if (p.vertex >= 0 && polygon.IsSequence() && p.vertex < static_cast<int>(polygon.size()))
    return polygon[p.vertex];
  return polygon;
}

SonarDef read_sonar(const Reader& r, const YAML::Node& n, double scale) {
  r.expect_map(n, "sonar", {"min_range", "max_range", "max_incidence"});
  SonarDef s;
  const YAML::Node lo = r.require(n, "min_range", "sonar");
  const YAML::Node hi = r.require(n, "max_range", "sonar");
  const YAML::Node inc = r.require(n, "max_incidence", "sonar");
  s.min_range_m = r.number(lo, "sonar.min_range") * scale;
  s.max_range_m = r.number(hi, "sonar.max_range") * scale;
  const double inc_deg = r.number(inc, "sonar.max_incidence");
  if (!(s.min_range_m > 0.0)) r.fail(lo, "sonar.min_range must be positive");
  if (!(s.max_range_m > 0.0)) r.fail(hi, "sonar.max_range must be positive");
  if (!(s.min_range_m < s.max_range_m))
    r.fail(lo, "sonar.min_range must be smaller than sonar.max_range");
  if (!(inc_deg > 0.0 && inc_deg < 90.0))
    r.fail(inc, "sonar.max_incidence must lie strictly between 0 and 90 degrees");
  s.max_incidence_rad = inc_deg * kDeg;
  return s;
}

}  // namespace

Scenario parse_scenario(std::string_view yaml_text, const std::string& source) {
  Reader r(source);
  YAML::Node root;
  try {
    root = YAML::Load(std::string(yaml_text));
  } catch (const YAML::ParserException& e) {
    throw ScenarioError(source, e.mark.line + 1, e.mark.column + 1, "malformed YAML: " + e.msg);
  }
  if (!root || root.IsNull()) throw ScenarioError(source, 1, 1, "the scenario file is empty");
  r.expect_map(root, "the scenario", {"name", "units", "map", "world", "robot", "sonar"});

  Scenario sc;
  sc.source = source;
  sc.name = std::filesystem::path(source).stem().string();
  if (root["name"]) sc.name = r.text(root["name"], "name");

  const YAML::Node units = r.require(root, "units", "the scenario");
  const auto unit = parse_length_unit(r.text(units, "units"));
  if (!unit)
    r.fail(units, "unknown unit '" + units.Scalar() + "' (expected m, cm, mm, inch or ft)");
  sc.units = *unit;
  const double scale = metres_per(*unit);

  const YAML::Node map = r.require(root, "map", "the scenario");
  r.expect_map(map, "map", {"boundary", "obstacles"});
  const YAML::Node boundary_node = r.require(map, "boundary", "map");
  Ring boundary = r.ring(boundary_node, "map.boundary", scale);
  std::vector<Ring> obstacles;
  YAML::Node obstacles_node = map["obstacles"];
  if (obstacles_node && !obstacles_node.IsNull()) {
    if (!obstacles_node.IsSequence())
      r.fail(obstacles_node, "map.obstacles must be a list of polygons");
    for (std::size_t k = 0; k < obstacles_node.size(); ++k)
      obstacles.push_back(
          r.ring(obstacles_node[k], "map.obstacles[" + std::to_string(k) + "]", scale));
  }
  if (auto p = check_map(boundary, obstacles)) {
    if (p->polygon < 0) r.fail(problem_node(boundary_node, *p), "map.boundary: " + p->message);
    r.fail(problem_node(obstacles_node[p->polygon], *p),
           "map.obstacles[" + std::to_string(p->polygon) + "]: " + p->message);
  }
  sc.map = Map(std::move(boundary), std::move(obstacles));

  if (const YAML::Node world = root["world"]; world && !world.IsNull()) {
    r.expect_map(world, "world", {"unknown_obstacles"});
    if (const YAML::Node list = world["unknown_obstacles"]; list && !list.IsNull()) {
      if (!list.IsSequence()) r.fail(list, "world.unknown_obstacles must be a list");
      for (std::size_t k = 0; k < list.size(); ++k) {
        const YAML::Node item = list[k];
        const std::string what = "world.unknown_obstacles[" + std::to_string(k) + "]";
        r.expect_map(item, what, {"circle", "polygon"});
        if (item.size() != 1)
          r.fail(item, what + " must have exactly one of 'circle' or 'polygon'");
        UnknownObstacle u;
        if (const YAML::Node c = item["circle"]) {
          r.expect_map(c, what + ".circle", {"center", "radius"});
          u.shape = UnknownObstacle::Shape::Circle;
          u.center =
              r.point(r.require(c, "center", what + ".circle"), what + ".circle.center", scale);
          const YAML::Node rad = r.require(c, "radius", what + ".circle");
          u.radius_m = r.number(rad, what + ".circle.radius") * scale;
          if (!(u.radius_m > 0.0)) r.fail(rad, what + ".circle.radius must be positive");
          if (!inside_ring(sc.map.boundary(), u.center) ||
              distance_to_ring(sc.map.boundary(), u.center) < u.radius_m)
            r.fail(c, what + " must lie inside the boundary");
        } else {
          const YAML::Node pn = item["polygon"];
          u.shape = UnknownObstacle::Shape::Polygon;
          u.polygon = r.ring(pn, what + ".polygon", scale);
          if (auto p = check_ring(u.polygon, 1e-9))
            r.fail(problem_node(pn, *p), what + ": " + p->message);
          for (const Vec2 v : u.polygon)
            if (!inside_ring(sc.map.boundary(), v))
              r.fail(pn, what + " must lie inside the boundary");
        }
        sc.world.unknown_obstacles.push_back(std::move(u));
      }
    }
  }

  const YAML::Node robot = r.require(root, "robot", "the scenario");
  r.expect_map(robot, "robot", {"model", "start", "goal"});
  if (robot["model"]) {
    sc.robot.model = r.text(robot["model"], "robot.model");
    if (sc.robot.model != "amigobot")
      r.fail(robot["model"], "unknown robot model '" + sc.robot.model + "' (expected amigobot)");
  }
  const YAML::Node start = r.require(robot, "start", "robot");
  const auto s = r.numbers(start, "robot.start [x, y, heading]", 3, 3);
  sc.robot.start = {s[0] * scale, s[1] * scale, wrap_angle(s[2] * kDeg)};
  if (!sc.map.in_free_space(sc.robot.start.position()))
    r.fail(start, "robot.start lies outside free space");
  const YAML::Node goal = r.require(robot, "goal", "robot");
  const auto g = r.numbers(goal, "robot.goal [x, y (, heading)]", 2, 3);
  sc.robot.goal = {g[0] * scale, g[1] * scale};
  if (g.size() == 3) sc.robot.goal_heading_rad = wrap_angle(g[2] * kDeg);
  if (!sc.map.in_free_space(sc.robot.goal)) r.fail(goal, "robot.goal lies outside free space");

  sc.sonar = read_sonar(r, r.require(root, "sonar", "the scenario"), scale);
  return sc;
}

Scenario load_scenario(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ScenarioError(path, 0, 0, "cannot open the scenario file");
  std::ostringstream text;
  text << in.rdbuf();
  return parse_scenario(text.str(), path);
}

}  // namespace sectornav
