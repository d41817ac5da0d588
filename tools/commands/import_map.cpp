// `sectornav import-map`: a MobileRobots ArMap or a ROS map_server map as a scenario.
#include <CLI/CLI.hpp>

#include <memory>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include "cli/command.hpp"
#include "cli/common.hpp"
#include "formats/map_io.hpp"
#include "sectornav/core/features.hpp"
#include "sectornav/sim/sim_robot.hpp"

namespace sectornav::tools {

struct ImportMapOptions {
  std::string file;  // an ArMap .map or a ROS map_server YAML
  std::string out;   // the scenario to write
  std::string units = "m";
  double resolution_m = 0.025;
  double close_m = 0.4;
  double simplify_m = 0.05;
  double min_area_m2 = 0.02;
  std::vector<double> start;  // X,Y,H in `units` and degrees
  std::vector<double> goal;   // X,Y in `units`
  std::string name;           // default: the file's stem
};

namespace fs = std::filesystem;

// Where the goal came from, for the summary line.
std::string goal_origin(const ImportedMap& m) {
  if (m.goal_chosen) return " (farthest reachable)";
  if (m.goal_line == 0) return "";
  std::string s = " (the map's goal on line " + std::to_string(m.goal_line);
  if (m.goals_skipped > 0)
    s += "; " + std::to_string(m.goals_skipped) + " before it outside the start's free space";
  return s + ")";
}

int run_import_map(const ImportMapOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::optional<LengthUnit> units = parse_length_unit(o.units);
  if (!units) throw UsageError("--units must be m, cm, mm, inch or ft, got '" + o.units + "'");
  if (!(o.resolution_m >= 0.005 && o.resolution_m <= 1.0))
    throw UsageError("--resolution must be from 0.005 to 1 m");
  if (!(o.close_m >= 0.0 && o.close_m <= 5.0)) throw UsageError("--close must be from 0 to 5 m");
  if (!(o.simplify_m >= 0.0 && o.simplify_m <= 1.0))
    throw UsageError("--simplify must be from 0 to 1 m");
  if (!(o.min_area_m2 >= 0.0)) throw UsageError("--min-area must be at least 0");
  if (!o.start.empty() && o.start.size() != 3)
    throw UsageError("--start must be X,Y,H (in --units and degrees)");
  if (!o.goal.empty() && o.goal.size() != 2) throw UsageError("--goal must be X,Y (in --units)");
  const double per = metres_per(*units);
  ImportDef def;
  def.resolution_m = o.resolution_m;
  def.close_m = o.close_m;
  def.simplify_m = o.simplify_m;
  def.min_area_m2 = o.min_area_m2;
  def.units = *units;
  if (!o.start.empty())
    def.start = Pose2{o.start[0] * per, o.start[1] * per,
                      wrap_angle(o.start[2] * 3.14159265358979323846 / 180.0)};
  if (!o.goal.empty()) def.goal = Vec2{o.goal[0] * per, o.goal[1] * per};

  const MapSource src = read_map_file(o.file);
  const ImportedMap m = import_map(src, def);
  const std::string name = o.name.empty() ? fs::path(o.file).stem().string() : o.name;
  const std::string from =
      "Imported by sectornav import-map from " + fs::path(o.file).filename().string() + " (" +
      (src.format == "armap"
           ? std::to_string(src.lines.size()) + " lines, " + std::to_string(src.points.size()) +
                 " points"
           : "ROS map " + std::to_string(src.cols) + " x " + std::to_string(src.rows) + " cells") +
      "), resolution " + fixed(src.format == "ros" ? src.resolution_m : def.resolution_m, 3) +
      " m, gaps under " + fixed(def.close_m, 2) + " m closed, simplified to " +
      fixed(def.simplify_m, 3) + " m.";
  const std::string yaml = scenario_yaml(m, *units, name, from);
  // The result is a scenario like any other: the loader's own checks.
  Scenario sc;
  try {
    sc = parse_scenario(yaml, o.out);
  } catch (const ScenarioError& e) {
    throw std::runtime_error(std::string("the imported scenario does not pass the loader: ") +
                             e.what());
  }
  // ... and a start where the robot fits, as run and batch ask: a start in
  // free space within its body's reach of a wall (a Dock against one) is
  // refused here, not by the first run.
  {
    const sim::SimRobot robot(sim_robot_def(sc));
    if (robot.world().collides(sc.robot.start))
      throw ScenarioError(
          o.file, 0, 0,
          "the robot's footprint at the start (" + fixed(m.start.x_m, 2) + ", " +
              fixed(m.start.y_m, 2) + ") m overlaps a wall or an obstacle (the nearest wall is " +
              fixed(sc.map.clearance(sc.robot.start.position()), 2) +
              " m from it; the robot reaches " + fixed(robot.description().radius_m, 2) +
              " m from its centre): give --start X,Y,H where it fits");
  }
  write_text(o.out, yaml);
  std::size_t walls = 0, corners = 0;
  for (const Feature& f : extract_features(sc.map))
    (f.kind == FeatureKind::Wall ? walls : corners)++;
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf(
      "import-map %s (%s): raster %d x %d; boundary of %zu vertices, %zu obstacles (%zu under "
      "%.3g m2 dropped), %zu boxes of the world (%zu outside free space dropped); walls %zu, "
      "corners %zu; free area %.1f m2; start (%.2f, %.2f) m, goal (%.2f, %.2f) m%s; wrote %s in "
      "%.2f s\n",
      o.file.c_str(), src.format == "armap" ? "ArMap" : "ROS map", m.raster_cols, m.raster_rows,
      m.boundary.size(), m.obstacles.size(), m.dropped_obstacles, def.min_area_m2, m.objects.size(),
      m.dropped_objects, walls, corners, sc.map.free_area(), m.start.x_m, m.start.y_m, m.goal.x,
      m.goal.y, goal_origin(m).c_str(), o.out.c_str(), s);
  if (m.closed_at_image_edge)
    std::printf(
        "import-map %s: the free space reaches the image's edge; closed there (beyond the image "
        "the map knows nothing, as beyond its unknown cells)\n",
        o.file.c_str());
  return 0;
}

namespace {

const CommandRegistration kRegistered{
    {10, "import-map",
     "A MobileRobots/MobileSim .map or a ROS map_server map as a scenario (docs/maps.md)",
     [](CLI::App& c) -> Action {
       auto o = std::make_shared<ImportMapOptions>();
       c.add_option("file", o->file, "The map: FILE.map (ArMap) or FILE.yaml (ROS)")->required();
       c.add_option("--out", o->out, "The scenario to write (YAML)")
           ->required()
           ->check(output_file({".yaml", ".yml"}));
       c.add_option("--units", o->units, "Units of the scenario: m, cm, mm, inch, ft")
           ->capture_default_str();
       c.add_option("--resolution", o->resolution_m,
                    "Raster cell of the map's lines and points, m (a ROS map keeps its own)")
           ->capture_default_str();
       c.add_option("--close", o->close_m,
                    "Gaps narrower than this are closed, m (the robot cannot pass them)")
           ->capture_default_str();
       c.add_option("--simplify", o->simplify_m,
                    "Douglas-Peucker tolerance, m: a straight wall becomes one wall")
           ->capture_default_str();
       c.add_option("--min-area", o->min_area_m2,
                    "Obstacles smaller than this are dropped, m^2 (stray points)")
           ->capture_default_str();
       c.add_option("--start", o->start,
                    "X,Y,H: the start, in --units and degrees (default: the map's RobotHome, "
                    "else Dock)")
           ->delimiter(',');
       c.add_option("--goal", o->goal,
                    "X,Y: the goal, in --units (default: the map's first Goal, else the "
                    "reachable point farthest from the start)")
           ->delimiter(',');
       c.add_option("--name", o->name, "The scenario's name (default: the file's)");
       return [o](const std::vector<std::string>&) { return run_import_map(*o); };
     }}};

}  // namespace

}  // namespace sectornav::tools
