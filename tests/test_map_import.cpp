// Maps from the field: a hand-made ArMap with gaps and stray points, a ROS
// map_server map rasterized by the test from a known polygon map, and the
// round trip export-map -> import-map, each compared with the polygons they
// came from; and every refusal with its file (and line and column).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>
#include <sstream>

#include "formats/map_io.hpp"
#include "scenario/scenario.hpp"
#include "sectornav/core/features.hpp"

namespace sectornav::tools {
namespace {

namespace fs = std::filesystem;

fs::path scratch(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / "sectornav_test_map_import";
  fs::create_directories(d);
  return d / name;
}

void write(const fs::path& p, const std::string& text) {
  std::ofstream(p) << text;
}

// The largest distance from any vertex of `a`'s rings to `b`'s walls, and back.
double hausdorff(const Map& a, const Map& b) {
  const auto one_way = [](const Map& from, const Map& to) {
    double worst = 0.0;
    for (const Ring& r : from.rings())
      for (const Vec2 p : r) {
        double best = 1e9;
        for (const Ring& q : to.rings()) best = std::min(best, distance_to_ring(q, p));
        worst = std::max(worst, best);
      }
    return worst;
  };
  return std::max(one_way(a, b), one_way(b, a));
}

std::pair<std::size_t, std::size_t> walls_and_corners(const Map& m) {
  std::size_t w = 0, c = 0;
  for (const Feature& f : extract_features(m)) (f.kind == FeatureKind::Wall ? w : c)++;
  return {w, c};
}

Scenario imported(const std::string& file, const ImportDef& def = {}) {
  const ImportedMap m = import_map(read_map_file(file), def);
  return parse_scenario(scenario_yaml(m, LengthUnit::Metre, "t", "test"), file);
}

// A 6 m x 4 m room with a 1 m x 0.6 m cabinet, as a laser mapper writes it:
// walls as unjoined LINES with gaps of 5-15 cm, scan points every 4 cm along
// them with 1 cm of noise, stray points in the room and outside.
std::string handmade_map() {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> noise(-10, 10);  // mm
  std::ostringstream lines, data;
  int n_lines = 0, n_points = 0;
  const auto wall = [&](double x1, double y1, double x2, double y2, double gap) {
    // Two pieces with a gap in the middle, each ending short of the corner.
    const double mx = (x1 + x2) / 2, my = (y1 + y2) / 2, len = std::hypot(x2 - x1, y2 - y1);
    const double ux = (x2 - x1) / len, uy = (y2 - y1) / len;
    lines << std::lround(x1 + 30 * ux) << " " << std::lround(y1 + 30 * uy) << " "
          << std::lround(mx - gap / 2 * ux) << " " << std::lround(my - gap / 2 * uy) << "\n";
    lines << std::lround(mx + gap / 2 * ux) << " " << std::lround(my + gap / 2 * uy) << " "
          << std::lround(x2 - 30 * ux) << " " << std::lround(y2 - 30 * uy) << "\n";
    n_lines += 2;
    for (double s = 0; s < len; s += 40) {
      data << std::lround(x1 + s * ux + noise(rng)) << " " << std::lround(y1 + s * uy + noise(rng))
           << "\n";
      ++n_points;
    }
  };
  wall(0, 0, 6000, 0, 150);
  wall(6000, 0, 6000, 4000, 100);
  wall(6000, 4000, 0, 4000, 120);
  wall(0, 4000, 0, 0, 50);
  wall(3000, 1500, 4000, 1500, 60);
  wall(4000, 1500, 4000, 2100, 60);
  wall(4000, 2100, 3000, 2100, 60);
  wall(3000, 2100, 3000, 1500, 60);
  for (const auto& [x, y] :
       std::vector<std::pair<int, int>>{{1500, 3000}, {5200, 800}, {-2000, 500}})
    data << x << " " << y << "\n", ++n_points;
  std::ostringstream m;
  m << "2D-Map\nMinPos: -2000 0\nMaxPos: 6000 4000\nNumPoints: " << n_points
    << "\nLineMinPos: 0 0\nLineMaxPos: 6000 4000\nNumLines: " << n_lines << "\n"
    << "MapInfo: GoalType \"Name=Goal\" \"Label=Goal\"\n"
    << "Cairn: RobotHome 800 700 90.0 \"\" ICON \"home\"\n"
    << "Cairn: Goal 5200 3300 0 \"\" ICON \"desk\"\n"
    << "Cairn: Sim.BoxObstacle 0 0 0 \"\" ICON \"\" 1500 1500 1800 1800\n"
    << "LINES\n"
    << lines.str() << "DATA\n"
    << data.str();
  return m.str();
}

TEST(ImportArMap, GapsAreClosedStrayPointsDroppedWallsStraight) {
  const fs::path file = scratch("handmade.map");
  write(file, handmade_map());
  const MapSource src = read_map_file(file.string());
  EXPECT_EQ(src.format, "armap");
  EXPECT_EQ(src.lines.size(), 16u);
  ASSERT_TRUE(src.home);
  EXPECT_DOUBLE_EQ(src.home->x_m, 0.8);
  ASSERT_EQ(src.objects.size(), 1u);
  const ImportedMap m = import_map(src, ImportDef{});
  const Scenario sc = parse_scenario(scenario_yaml(m, LengthUnit::Metre, "room", "t"), "t.yaml");
  // The room and the cabinet, each wall one wall, within the raster's cell.
  const Map truth({{0, 0}, {6, 0}, {6, 4}, {0, 4}}, {{{3, 1.5}, {4, 1.5}, {4, 2.1}, {3, 2.1}}});
  EXPECT_EQ(sc.map.boundary().size(), 4u);
  ASSERT_EQ(sc.map.obstacle_count(), 1u) << "stray points made obstacles";
  EXPECT_EQ(sc.map.obstacle(0).size(), 4u);
  EXPECT_LE(hausdorff(sc.map, truth), 0.05);
  EXPECT_EQ(walls_and_corners(sc.map), walls_and_corners(truth));
  EXPECT_GE(m.dropped_obstacles, 1u);  // the stray point in the room
  EXPECT_DOUBLE_EQ(sc.robot.start.heading_rad, std::numbers::pi / 2);
  EXPECT_NEAR(sc.robot.goal.x, 5.2, 1e-9);
  ASSERT_EQ(sc.world.unknown_obstacles.size(), 1u);  // the box of the simulator
}

// A long way from the start to the goal needs more than the navigator's
// default limits (1200 s, 40 cycles): the imported scenario says so. A
// U-shaped hall, 30 m x 6 m with a wall along its middle from the left
// wall to 2 m short of the right one; start and goal 3 m apart on either
// side of it, so the way goes round: about 28 + 3 + 28 m.
TEST(ImportArMap, ALongWayGetsTheTimeAndCyclesItNeeds) {
  const fs::path file = scratch("u_hall.map");
  write(file,
        "2D-Map\nLineMinPos: 0 0\nLineMaxPos: 30000 6000\nNumLines: 5\n"
        "Cairn: RobotHome 1000 1500 0 \"\" ICON \"home\"\n"
        "Cairn: Goal 1000 4500 0 \"\" ICON \"goal\"\n"
        "LINES\n0 0 30000 0\n30000 0 30000 6000\n30000 6000 0 6000\n0 6000 0 0\n"
        "0 3000 28000 3000\nDATA\n");
  const ImportedMap m = import_map(read_map_file(file.string()), ImportDef{});
  const double round = (28.0 - 1.0) + 3.0 + (28.0 - 1.0);  // axis-parallel, as 4-connected steps go
  EXPECT_NEAR(m.way_m, round, 2.0);
  const Scenario sc = parse_scenario(scenario_yaml(m, LengthUnit::Metre, "u", "t"), "u.yaml");
  EXPECT_GE(sc.navigator.max_time_s, 60.0 * m.way_m);
  EXPECT_LT(sc.navigator.max_time_s, 60.0 * m.way_m + 100.0);
  EXPECT_EQ(sc.navigator.max_iterations, static_cast<int>(std::ceil(1.5 * m.way_m)));
  // A room's short way keeps the defaults.
  const fs::path room = scratch("handmade_way.map");
  write(room, handmade_map());
  const ImportedMap r = import_map(read_map_file(room.string()), ImportDef{});
  EXPECT_GE(r.way_m, std::hypot(5.2 - 0.8, 3.3 - 0.7));
  const Scenario rs = parse_scenario(scenario_yaml(r, LengthUnit::Metre, "room", "t"), "t.yaml");
  EXPECT_EQ(rs.navigator.max_time_s, nav::NavigatorDef{}.max_time_s);
  EXPECT_EQ(rs.navigator.max_iterations, nav::NavigatorDef{}.max_iterations);
}

// Paper lab drawn into an image as map_server expects it (white free, black
// occupied, grey unknown outside), 2 cm a pixel.
TEST(ImportRos, AKnownPolygonMapComesBack) {
  const Scenario lab =
      load_scenario(std::string(SECTORNAV_SOURCE_DIR) + "/scenarios/paper_lab.yaml");
  const double res = 0.02;
  const Box2 b = lab.map.bounds().inflated(0.3);
  const int cols = static_cast<int>(std::ceil((b.max.x - b.min.x) / res));
  const int rows = static_cast<int>(std::ceil((b.max.y - b.min.y) / res));
  cv::Mat img(rows, cols, CV_8U, cv::Scalar(205));
  const auto px = [&](const Ring& r) {
    std::vector<cv::Point> out;
    for (const Vec2 p : r)
      out.emplace_back(static_cast<int>(std::lround((p.x - b.min.x) / res)),
                       static_cast<int>(std::lround((b.max.y - p.y) / res)));
    return out;
  };
  // Walls 10 cm thick around the free space.
  cv::fillPoly(img, std::vector<std::vector<cv::Point>>{px(lab.map.boundary())}, 0);
  cv::polylines(img, std::vector<std::vector<cv::Point>>{px(lab.map.boundary())}, true, 0, 5);
  cv::Mat inner(rows, cols, CV_8U, cv::Scalar(0));
  cv::fillPoly(inner, std::vector<std::vector<cv::Point>>{px(lab.map.boundary())}, 254);
  for (std::size_t k = 0; k < lab.map.obstacle_count(); ++k)
    cv::fillPoly(inner, std::vector<std::vector<cv::Point>>{px(lab.map.obstacle(k))}, 0);
  img.setTo(254, inner == 254);
  ASSERT_TRUE(cv::imwrite(scratch("lab.pgm").string(), img));
  write(scratch("lab_ros.yaml"),
        "image: lab.pgm\nresolution: 0.02\norigin: [" + std::to_string(b.min.x) + ", " +
            std::to_string(b.min.y) +
            ", 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n");
  ImportDef def;
  def.start = lab.robot.start;
  def.goal = lab.robot.goal;
  const Scenario sc = imported(scratch("lab_ros.yaml").string(), def);
  EXPECT_EQ(walls_and_corners(sc.map), walls_and_corners(lab.map));
  EXPECT_LE(hausdorff(sc.map, lab.map), 2 * res + 0.01);
  EXPECT_NEAR(sc.map.free_area(), lab.map.free_area(), 0.05 * lab.map.free_area());

  // The same map in the other forms map_server reads gives the same walls:
  // negated (negate: true, white occupied), an RGBA PNG (the mean of the
  // colours; alpha is no colour), mode: scale, and mode: raw (the pixel is
  // the occupancy value: 0 free, 100 occupied, 255 unknown).
  const std::string where = "resolution: 0.02\norigin: [" + std::to_string(b.min.x) + ", " +
                            std::to_string(b.min.y) + ", 0.0]\n";
  const auto same = [&](const std::string& name, const cv::Mat& image, const std::string& ext,
                        const std::string& keys) {
    ASSERT_TRUE(cv::imwrite(scratch(name + ext).string(), image)) << name;
    write(scratch(name + ".yaml"), "image: " + name + ext + "\n" + where + keys);
    const Scenario other = imported(scratch(name + ".yaml").string(), def);
    EXPECT_EQ(other.map.boundary(), sc.map.boundary()) << name;
    ASSERT_EQ(other.map.obstacle_count(), sc.map.obstacle_count()) << name;
    for (std::size_t k = 0; k < sc.map.obstacle_count(); ++k)
      EXPECT_EQ(other.map.obstacle(k), sc.map.obstacle(k)) << name;
  };
  same("negated", 255 - img, ".pgm", "negate: true\n");
  cv::Mat rgba;
  cv::cvtColor(img, rgba, cv::COLOR_GRAY2BGRA);
  std::vector<cv::Mat> planes;
  cv::split(rgba, planes);
  planes[3].setTo(0, img == 205);  // unknown ground transparent, as some editors save it
  cv::merge(planes, rgba);
  same("rgba", rgba, ".png", "negate: 0\nmode: trinary\n");
  same("scale", img, ".pgm", "mode: scale\n");
  cv::Mat raw(img.size(), CV_8U, cv::Scalar(255));
  raw.setTo(0, img == 254);
  raw.setTo(100, img == 0);
  same("raw", raw, ".png", "mode: raw\n");

  // The same image with its origin turned (map_server's origin yaw: the
  // image lies turned about its lower-left corner) gives the same walls
  // turned so, up to the written digits (millimetres, tenths of a degree),
  // from a start and a goal given in the map's frame; its start's heading is
  // the one given.
  for (const double yaw : {0.6, -2.0}) {
    const auto turn = [&](Vec2 p) { return b.min + rotated(p - b.min, yaw); };
    write(scratch("turned.yaml"), "image: lab.pgm\nresolution: 0.02\norigin: [" +
                                      std::to_string(b.min.x) + ", " + std::to_string(b.min.y) +
                                      ", " + std::to_string(yaw) + "]\n");
    ImportDef at = def;
    const Vec2 s = turn(lab.robot.start.position());
    at.start = Pose2{s.x, s.y, lab.robot.start.heading_rad + yaw};
    at.goal = turn(lab.robot.goal);
    const Scenario turned = imported(scratch("turned.yaml").string(), at);
    // Each side rounded to the millimetre: within sqrt(2) mm of each other.
    const auto same_turned = [&](const Ring& got, const Ring& want) {
      ASSERT_EQ(got.size(), want.size()) << yaw;
      for (std::size_t i = 0; i < want.size(); ++i)
        EXPECT_LE(norm(got[i] - turn(want[i])), 1.5e-3) << yaw << " vertex " << i;
    };
    same_turned(turned.map.boundary(), sc.map.boundary());
    ASSERT_EQ(turned.map.obstacle_count(), sc.map.obstacle_count()) << yaw;
    for (std::size_t k = 0; k < sc.map.obstacle_count(); ++k)
      same_turned(turned.map.obstacle(k), sc.map.obstacle(k));
    EXPECT_EQ(walls_and_corners(turned.map), walls_and_corners(lab.map)) << yaw;
    EXPECT_NEAR(turned.robot.start.heading_rad, lab.robot.start.heading_rad + yaw, 1e-3);
    EXPECT_LE(norm(turned.robot.goal - at.goal.value()), 1e-3);
  }
}

// A ROS map whose free space runs to its image's edge (a map cropped close,
// a simulator's world drawn to its frame): beyond the image the map knows
// nothing, as beyond its unknown cells, so the region closes there. A
// 4 m x 3 m room, 5 cm a pixel, walls on three sides and free to the
// image's right edge: the boundary is the room, its right side at the
// image's outermost pixels (they count as occupied); a room the walls
// enclose says nothing of the edge.
TEST(ImportRos, FreeSpaceToTheImagesEdgeIsClosedThere) {
  const double res = 0.05;
  const int cols = 80, rows = 60;  // 4 m x 3 m
  cv::Mat img(rows, cols, CV_8U, cv::Scalar(254));
  cv::rectangle(img, cv::Rect{0, 0, cols, 2}, 0, cv::FILLED);         // top wall
  cv::rectangle(img, cv::Rect{0, rows - 2, cols, 2}, 0, cv::FILLED);  // bottom wall
  cv::rectangle(img, cv::Rect{0, 0, 2, rows}, 0, cv::FILLED);         // left wall
  ASSERT_TRUE(cv::imwrite(scratch("open_right.pgm").string(), img));
  write(scratch("open_right.yaml"),
        "image: open_right.pgm\nresolution: 0.05\norigin: [0.0, 0.0, 0.0]\nnegate: 0\n"
        "occupied_thresh: 0.65\nfree_thresh: 0.196\n");
  ImportDef def;
  def.start = Pose2{1.0, 1.5, 0.0};
  const ImportedMap m = import_map(read_map_file(scratch("open_right.yaml").string()), def);
  EXPECT_TRUE(m.closed_at_image_edge);
  const Scenario sc = parse_scenario(scenario_yaml(m, LengthUnit::Metre, "t", "test"), "t.yaml");
  // The free cells: x from 0.1 m to the last column's edge, 3.95 m, y from
  // 0.1 to 2.9 m.
  const Map truth({{0.1, 0.1}, {3.95, 0.1}, {3.95, 2.9}, {0.1, 2.9}}, {});
  EXPECT_EQ(sc.map.boundary().size(), 4u);
  EXPECT_LE(hausdorff(sc.map, truth), 2 * res);
  EXPECT_NEAR(sc.map.bounds().max.x, 3.95, res);
  EXPECT_NEAR(sc.map.free_area(), truth.free_area(), 0.05 * truth.free_area());
  EXPECT_NE(scenario_yaml(m, LengthUnit::Metre, "t", "test").find("reached the image's edge"),
            std::string::npos);
  // Walled on the right too: enclosed, nothing closed at the edge.
  cv::rectangle(img, cv::Rect{cols - 2, 0, 2, rows}, 0, cv::FILLED);
  ASSERT_TRUE(cv::imwrite(scratch("open_right.pgm").string(), img));
  const ImportedMap walled = import_map(read_map_file(scratch("open_right.yaml").string()), def);
  EXPECT_FALSE(walled.closed_at_image_edge);
  EXPECT_EQ(walled.boundary.size(), 4u);
}

TEST(ExportImport, RoundTripGivesTheSameWallsWithinTheResolution) {
  for (const char* name : {"paper_lab", "office_floor", "doorway_cabinet"}) {
    const Scenario sc =
        load_scenario(std::string(SECTORNAV_SOURCE_DIR) + "/scenarios/" + name + ".yaml");
    const fs::path file = scratch(std::string(name) + ".map");
    write(file, armap_text(sc, true));
    const MapSource src = read_map_file(file.string());
    ASSERT_TRUE(src.home) << name;
    EXPECT_NEAR(src.home->x_m, sc.robot.start.x_m, 0.001);
    EXPECT_EQ(src.objects.size(), sc.world.unknown_obstacles.size()) << name;
    // Gaps narrower than --close are shut: the office's cabinet stands 0.3 m
    // from its walls, so a round trip closes less.
    ImportDef def;
    def.close_m = 0.25;
    const Scenario back = imported(file.string(), def);
    EXPECT_EQ(walls_and_corners(back.map), walls_and_corners(sc.map)) << name;
    EXPECT_LE(hausdorff(back.map, sc.map), 0.025 + 0.01) << name;  // the default resolution
    EXPECT_NEAR(back.robot.goal.x, sc.robot.goal.x, 0.001) << name;
  }
}

// A round pillar (a 16-gon of 0.3 m radius) and a square box, exported and
// imported: the pillar comes back round, every vertex within 2.5 cm of its
// circle and its outline within --simplify (5 cm) of it — the fitted walls'
// corners made a square of it that stood 12 cm off the circle at its
// corners — and the box with its four corners within the resolution.
TEST(ExportImport, ARoundPillarComesBackRoundAndABoxSquare) {
  const Vec2 centre{3.0, 2.0};
  const double radius = 0.3;
  std::ostringstream pillar;
  for (int k = 0; k < 16; ++k) {
    const double a = 2.0 * std::numbers::pi * k / 16.0;
    pillar << (k ? ", " : "") << "[" << centre.x + radius * std::cos(a) << ", "
           << centre.y + radius * std::sin(a) << "]";
  }
  const Ring box{{4.5, 0.8}, {5.0, 0.8}, {5.0, 1.3}, {4.5, 1.3}};
  const Scenario sc = parse_scenario(
      "name: pillar\nunits: m\nmap:\n  boundary: [[0,0],[6,0],[6,4],[0,4]]\n  obstacles:\n"
      "    - [" +
          pillar.str() +
          "]\n    - [[4.5,0.8],[5.0,0.8],[5.0,1.3],[4.5,1.3]]\n"
          "robot:\n  model: amigobot\n  start: [1.0, 1.0, 0]\n  goal: [5.0, 3.0]\n"
          "sonar:\n  min_range: 0.15\n  max_range: 2.5\n  max_incidence: 15\n",
      "pillar.yaml");
  const fs::path file = scratch("pillar.map");
  write(file, armap_text(sc, false));
  const Scenario back = imported(file.string());
  ASSERT_EQ(back.map.obstacle_count(), 2u);
  const Ring* round = nullptr;
  const Ring* square = nullptr;
  for (std::size_t k = 0; k < 2; ++k)
    (inside_ring(back.map.obstacle(k), centre) ? round : square) = &back.map.obstacle(k);
  ASSERT_TRUE(round && square);
  EXPECT_GE(round->size(), 6u);
  for (const Vec2 v : *round) EXPECT_NEAR(norm(v - centre), radius, 0.025);
  for (int k = 0; k < 360; ++k) {  // the circle within --simplify of the outline
    const double a = k * std::numbers::pi / 180.0;
    EXPECT_LE(distance_to_ring(*round, centre + Vec2{radius * std::cos(a), radius * std::sin(a)}),
              0.05)
        << k;
  }
  ASSERT_EQ(square->size(), 4u);
  for (const Vec2 corner : box) {
    double nearest = 1e9;
    for (const Vec2 v : *square) nearest = std::min(nearest, norm(v - corner));
    EXPECT_LE(nearest, 0.025) << corner.x << ", " << corner.y;
  }
}

std::string error_of(const std::string& text, const std::string& name, const ImportDef& def = {}) {
  const fs::path file = scratch(name);
  write(file, text);
  try {
    import_map(read_map_file(file.string()), def);
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.file(), file.string());
    return std::string(e.what()).substr(file.string().size());
  }
  return "accepted";
}

// A slot 0.4 mm above the bottom wall is a valid ring; written with a
// millimetre's digits its bottom lies on that wall. The importer checks
// rings as written (as_written), so that what it writes passes the loader.
TEST(ImportRings, AreCheckedAsTheFileWillHoldThem) {
  const Ring slot{{0, 0},           {2, 0},           {2, 1},      {1.0006, 1},
                  {1.0006, 0.0004}, {0.9994, 0.0004}, {0.9994, 1}, {0, 1}};
  EXPECT_FALSE(check_map(slot, {}).has_value());
  const Ring m = as_written(slot, LengthUnit::Metre);
  ASSERT_EQ(m.size(), slot.size());
  EXPECT_DOUBLE_EQ(m[4].x, 1.001);
  EXPECT_DOUBLE_EQ(m[4].y, 0.0);
  EXPECT_TRUE(check_map(m, {}).has_value()) << "the slot's bottom touches the wall once rounded";
  // In inches (two decimals, 0.254 mm) the slot stays off the wall.
  EXPECT_FALSE(check_map(as_written(slot, LengthUnit::Inch), {}).has_value());
  // Vertices that round to one are one.
  const Ring twice{{0, 0}, {1, 0}, {1.0001, 0.0001}, {1, 1}, {0, 1}, {0.0001, 0}};
  EXPECT_EQ(as_written(twice, LengthUnit::Metre).size(), 4u);
}

// A building's map may hold goals the robot's free space does not reach
// (AMRISim's columbia.map: its first Goal lies outdoors): the first Goal
// that lies in the start's free space is the scenario's, and the summary
// says which; a map whose Goals all lie outside it is refused at the first.
TEST(ImportArMap, TheGoalIsTheFirstOfTheMapsGoalsTheStartCanReach) {
  const std::string head =
      "2D-Map\nCairn: RobotHome 1000 1000 0 \"\" ICON \"\"\n"
      "Cairn: Goal 6000 1000 0 \"\" ICON \"outdoors\"\n"  // line 3: beyond the east wall
      "Cairn: Goal 2000 -500 0 \"\" ICON \"below\"\n";    // line 4: beyond the south wall
  const std::string walls = "LINES\n0 0 4000 0\n4000 0 4000 3000\n4000 3000 0 3000\n0 3000 0 0\n";
  const fs::path file = scratch("goals.map");
  write(file, head + "Cairn: GoalWithHeading 3000 2000 90 \"\" ICON \"desk\"\n" +  // line 5
                  "Cairn: Goal 1500 2500 0 \"\" ICON \"door\"\n" + walls);
  const MapSource src = read_map_file(file.string());
  ASSERT_EQ(src.goals.size(), 4u);
  EXPECT_EQ(src.goals[2].line, 5);
  const ImportedMap m = import_map(src, ImportDef{});
  EXPECT_DOUBLE_EQ(m.goal.x, 3.0);
  EXPECT_DOUBLE_EQ(m.goal.y, 2.0);
  ASSERT_TRUE(m.goal_heading_rad);
  EXPECT_NEAR(*m.goal_heading_rad, std::numbers::pi / 2, 1e-12);
  EXPECT_EQ(m.goal_line, 5);
  EXPECT_EQ(m.goals_skipped, 2u);
  EXPECT_FALSE(m.goal_chosen);
  const Scenario sc = parse_scenario(scenario_yaml(m, LengthUnit::Metre, "goals", "t"), "t.yaml");
  EXPECT_TRUE(sc.map.in_free_space(sc.robot.goal));
  // --goal overrides the map's Goals, and is held to the start's free space.
  ImportDef given;
  given.goal = Vec2{6.0, 1.0};
  EXPECT_NE(error_of(head + walls, "given.map", given)
                .find("the goal (6.00, 1.00) m is not in the free space that holds the start"),
            std::string::npos);
  // None reachable: the error names the first Goal's line.
  EXPECT_EQ(error_of(head + walls, "none.map"),
            ":3:1: none of the map's 2 goals is in the free space that holds the start (this one "
            "at (6.00, 1.00) m is the first); give --goal X,Y");
}

TEST(ImportErrors, EachWithItsFileLineAndColumn) {
  const std::string room =
      "2D-Map\nCairn: RobotHome 1000 1000 0 \"\" ICON \"\"\nLINES\n0 0 4000 0\n4000 0 4000 3000\n"
      "4000 3000 0 3000\n";
  // The fourth wall missing: the room is open to infinity.
  EXPECT_NE(error_of(room, "open.map").find("is not enclosed: it reaches the edge of the map"),
            std::string::npos);
  EXPECT_EQ(error_of(room + "0 3000 0 x\n", "bad.map"),
            ":7:10: expected a line x1 y1 x2 y2 in mm (a number), got 'x'");
  EXPECT_EQ(error_of(room + "0 3000 0\n", "short.map"), ":7:9: expected a line x1 y1 x2 y2 in mm");
  EXPECT_EQ(
      error_of("2D-Map\nCairn: ForbiddenLine 0 0 0 \"\" ICON \"\" 1 2\nLINES\n0 0 1 1\n", "fl.map"),
      ":2:42: expected the forbidden line's x1 y1 x2 y2 after its label");
  ImportDef in_wall;
  in_wall.start = Pose2{2.0, 0.0, 0.0};
  EXPECT_NE(error_of(room + "0 3000 0 0\n", "wall.map", in_wall).find("is not in free space"),
            std::string::npos);
  EXPECT_NE(error_of("2D-Map\nLINES\n0 0 4000 0\n", "nohome.map").find("no start"),
            std::string::npos);
  EXPECT_EQ(error_of("hello: world\n", "neither.yaml"),
            ":1:1: neither a MobileRobots map (its first line is 2D-Map) nor a ROS map_server "
            "YAML (with image, resolution and origin)");
  EXPECT_EQ(error_of("image: nowhere.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n", "noimg.yaml"),
            ":1:8: the image " + scratch("nowhere.pgm").string() + " does not load (PGM or PNG)");
  EXPECT_EQ(error_of("image: a.pgm\nresolution: -1\norigin: [0, 0, 0]\n", "res.yaml"),
            ":2:13: resolution must be from 0.005 to 10 (metres per pixel)");
  EXPECT_EQ(error_of("image: a.pgm\nresolution: 1e-9\norigin: [0, 0, 0]\n", "fine.yaml"),
            ":2:13: resolution must be from 0.005 to 10 (metres per pixel)");
  EXPECT_EQ(error_of("image: a.pgm\nresolution: 1\norigin: [0, 0, 0]\nmode: binary\n", "mode.yaml"),
            ":4:7: mode must be trinary, scale or raw, got 'binary'");
  EXPECT_EQ(error_of("image: a.pgm\nresolution: 1\norigin: [0, 0, 0]\nnegate: 2\n", "neg.yaml"),
            ":4:9: negate must be 0 or 1");
}

}  // namespace
}  // namespace sectornav::tools
