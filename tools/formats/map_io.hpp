#pragma once
// Maps from the field: MobileRobots ArMap (.map) files and ROS map_server
// maps read into a scenario's polygons, and scenarios written as ArMaps.
#include <optional>
#include <string>
#include <vector>

#include "scenario/scenario.hpp"
#include "sectornav/core/geometry.hpp"

namespace sectornav::tools {

/// A Goal or GoalWithHeading cairn: where, its heading (GoalWithHeading),
/// and the file's line that gives it.
struct MapGoal {
  Vec2 point;
  std::optional<double> heading_rad;
  int line = 0;
};

/// What a map file holds, in metres in the file's frame.
struct MapSource {
  std::string file;
  std::string format;                        ///< "armap" or "ros".
  std::vector<std::pair<Vec2, Vec2>> lines;  ///< LINES and ForbiddenLine cairns.
  std::vector<Vec2> points;                  ///< DATA: scan points.
  std::vector<Ring> filled;                  ///< ForbiddenArea cairns (rectangles).
  std::vector<Ring> objects;                 ///< Sim.BoxObstacle cairns: the world's boxes.
  std::optional<Pose2> home;                 ///< RobotHome, else Dock.
  std::vector<MapGoal> goals;                ///< Goal and GoalWithHeading cairns, in file order.
  // A ROS map: the occupancy image (row 0 at the top), 255 where occupied,
  // 128 unknown, 0 free; `origin` is the lower-left corner of pixel
  // (rows - 1, 0), `resolution_m` its side; the image lies turned
  // counter-clockwise by `yaw_rad` about `origin` (map_server's origin yaw:
  // its rows run along the map's x axis turned so).
  std::vector<unsigned char> cells;
  int rows = 0, cols = 0;
  double resolution_m = 0.0;
  Vec2 origin;
  double yaw_rad = 0.0;
};

/// Reads an ArMap (first line 2D-Map...) or a ROS map_server YAML, chosen by
/// the content. Throws ScenarioError located at the file (and line, column).
MapSource read_map_file(const std::string& path);

/// How a map becomes a scenario (metres; the defaults are documented in
/// docs/maps.md).
struct ImportDef {
  double resolution_m = 0.025;  ///< Raster cell of lines and points.
  double close_m =
      0.4;  ///< Gaps narrower than this are closed (the robot, 0.33 m wide, with room).
  double simplify_m = 0.05;    ///< Douglas–Peucker tolerance.
  double min_area_m2 = 0.02;   ///< Obstacles smaller than this are dropped (stray points).
  std::optional<Pose2> start;  ///< Overrides the map's RobotHome / Dock.
  std::optional<Vec2> goal;    ///< Overrides the map's Goals.
  /// The unit the scenario is written in: the rings are checked as the file
  /// will hold them, rounded to the digits scenario_yaml() writes.
  LengthUnit units = LengthUnit::Metre;
};

/// The polygons traced from a map, with what it took.
struct ImportedMap {
  Ring boundary;
  std::vector<Ring> obstacles;
  std::vector<Ring> objects;  ///< The map's boxes inside free space (world.unknown_obstacles).
  Pose2 start;
  Vec2 goal;
  std::optional<double> goal_heading_rad;
  bool goal_chosen = false;  ///< The goal was picked as the farthest reachable point.
  /// The goal is the map's: the Goal cairn's line, and how many Goals before
  /// it lie outside the free space that holds the start (skipped).
  int goal_line = 0;
  std::size_t goals_skipped = 0;
  /// Length of the shortest 4-connected way through the raster's free cells
  /// from the start to the goal, metres (at least the straight line's; a
  /// route's budget: scenario_yaml() writes navigator limits from it).
  double way_m = 0.0;
  int raster_cols = 0, raster_rows = 0;
  std::size_t dropped_obstacles = 0;  ///< Smaller than min_area.
  std::size_t dropped_objects = 0;    ///< Boxes outside free space.
  /// A ROS map's free region met the image's edge and was closed there.
  bool closed_at_image_edge = false;
};

/// Rasterizes, closes gaps, takes the free region that holds the start,
/// traces and simplifies it. The goal: ImportDef::goal, else the first of
/// the map's Goals in the free space that holds the start, else the
/// reachable point farthest from the start. Throws ScenarioError (naming
/// `src.file`) for a start outside free space, a free region that reaches
/// the edge of an ArMap's raster (a gap in its walls: beyond them the
/// region leaks to infinity; a ROS map's region is closed at its image's
/// edge instead, as at its unknown cells), no start at all, a given goal
/// outside the start's free space, or a map whose Goals all lie outside it.
ImportedMap import_map(const MapSource& src, const ImportDef& def);

/// The scenario text of an imported map, in `units`, with the sonar of the
/// paper (5 in to 100 in, 15 degrees). `name` names it; `from` is a comment.
/// A ring as a scenario file in `units` holds it: each vertex rounded to the
/// digits scenario_yaml() writes and read back; repeated vertices go. The
/// importer checks its rings so, since rounding can make two nearly touching
/// edges of a traced building cross.
Ring as_written(const Ring& r, LengthUnit units);

std::string scenario_yaml(const ImportedMap& m, LengthUnit units, const std::string& name,
                          const std::string& from);

/// The scenario as an ArMap: every wall as a LINES entry in mm, RobotHome at
/// the start, Goal (GoalWithHeading) at the goal; with `with_unknown` the
/// world's obstacles as Sim.BoxObstacle boxes (their bounding boxes) that
/// MobileSim and AMRISim simulate and a robot's map does not have.
std::string armap_text(const Scenario& sc, bool with_unknown);

}  // namespace sectornav::tools
