// Every scenario file shipped in scenarios/ loads and gives a short run (the
// sectors, the roadmap, a path from start to goal and two navigator cycles on
// the simulated robot), and each one shows what its header comment says it
// exists to show.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "free_space_connectivity.hpp"
#include "scenario/scenario.hpp"
#include "sectornav/nav/navigator.hpp"
#include "sectornav/robot/description.hpp"
#include "sectornav/robot/motion.hpp"
#include "sectornav/sectors/sector_map.hpp"
#include "sectornav/sim/sim_robot.hpp"

namespace sectornav {
namespace {

std::vector<std::string> scenario_files() {
  std::vector<std::string> out;
  for (const auto& e :
       std::filesystem::directory_iterator(std::string(SECTORNAV_SOURCE_DIR) + "/scenarios"))
    if (e.path().extension() == ".yaml") out.push_back(e.path().string());
  std::sort(out.begin(), out.end());
  return out;
}

TEST(Scenarios, EveryFileLoadsPlansAndRunsTwoCycles) {
  const auto files = scenario_files();
  ASSERT_GE(files.size(), 8u);
  for (const std::string& f : files) {
    SCOPED_TRACE(f);
    Scenario sc = load_scenario(f);
    // Every file opens with a comment saying what it exercises.
    std::ifstream in(f);
    std::string first;
    std::getline(in, first);
    EXPECT_EQ(first.rfind("# ", 0), 0u);
    const auto sm = sectors::SectorMap::build(sc.map, sc.sonar);
    EXPECT_GT(sm.sectors().size(), 0u);
    nav::Roadmap rm =
        nav::Roadmap::build(sc.map, sm, robot::amigobot().radius_m, sc.planner, sc.sim.seed);
    EXPECT_TRUE(rm.plan(sc.robot.start.position(), sc.robot.goal).has_value());
    sc.navigator.max_iterations = 2;
    sim::SimRobot robot(sim_robot_def(sc));
    nav::Navigator navigator(robot, sc.map, navigator_setup(sc), sm, rm);
    const nav::RunRecord rec = navigator.run();
    EXPECT_GE(rec.iterations.size(), 1u);
    EXPECT_FALSE(rec.reason.empty());
    EXPECT_GT(rec.travelled_m, 0.0);
  }
}

constexpr double kInch = 0.0254;
constexpr double kDeg = std::numbers::pi / 180.0;

Scenario scenario(const std::string& name) {
  return load_scenario(std::string(SECTORNAV_SOURCE_DIR) + "/scenarios/" + name);
}

nav::Roadmap roadmap_of(const Scenario& sc, const sectors::SectorMap& sm) {
  return nav::Roadmap::build(sc.map, sm, robot::amigobot().radius_m, sc.planner, sc.sim.seed);
}

// Distance from p to a polyline.
double distance_to_path(Vec2 p, const nav::Path& path) {
  double d = 1e300;
  for (std::size_t i = 0; i + 1 < path.points.size(); ++i)
    d = std::min(d, distance_to_segment(p, path.points[i], path.points[i + 1]));
  return d;
}

// True when a sector's features fix the position in both directions: two of
// them are a corner, or walls that are not parallel.
bool fixes_position(const sectors::SectorMap& sm, std::uint32_t sector) {
  const auto& ids = sm.features_of(sector);
  for (std::size_t i = 0; i < ids.size(); ++i)
    for (std::size_t j = i + 1; j < ids.size(); ++j) {
      const Feature& a = sm.features()[ids[i]];
      const Feature& b = sm.features()[ids[j]];
      if (a.kind == FeatureKind::Corner || b.kind == FeatureKind::Corner) return true;
      if (std::abs(cross(a.normal, b.normal)) > std::sin(10 * kDeg)) return true;
    }
  return false;
}

std::size_t count_features(const sectors::SectorMap& sm, FeatureKind kind, bool boundary) {
  return static_cast<std::size_t>(
      std::count_if(sm.features().begin(), sm.features().end(),
                    [&](const Feature& f) { return f.kind == kind && (f.ring == 0) == boundary; }));
}

// The lab has every feature kind: walls of the boundary and of obstacles,
// concave corners of the room (4), of its two wall alcoves (2 each) and of the
// L-shaped workbench; and a trash can only the world has.
TEST(Scenarios, PaperLabHasEveryFeatureKindAndAnUnknownObstacle) {
  const Scenario sc = scenario("paper_lab.yaml");
  const auto sm = sectors::SectorMap::build(sc.map, sc.sonar);
  EXPECT_GE(count_features(sm, FeatureKind::Wall, true), 12u);
  EXPECT_GE(count_features(sm, FeatureKind::Wall, false), 4u);
  EXPECT_EQ(count_features(sm, FeatureKind::Corner, true), 8u);
  EXPECT_GE(count_features(sm, FeatureKind::Corner, false), 1u);
  ASSERT_EQ(sc.world.unknown_obstacles.size(), 1u);
  EXPECT_TRUE(sc.map.in_free_space(sc.world.unknown_obstacles[0].center));
}

// Six objects the map lacks, in its free space, two of them near the path the
// planner takes on the known map (within the robot's radius and 0.3 m).
TEST(Scenarios, ClutteredRoomHasUnknownObjectsBesideThePlannedPath) {
  const Scenario sc = scenario("cluttered_room.yaml");
  const auto sm = sectors::SectorMap::build(sc.map, sc.sonar);
  const nav::Roadmap rm = roadmap_of(sc, sm);
  const auto path = rm.plan(sc.robot.start.position(), sc.robot.goal);
  ASSERT_TRUE(path.has_value());
  ASSERT_EQ(sc.world.unknown_obstacles.size(), 6u);
  int near = 0;
  for (const sim::UnknownObstacle& u : sc.world.unknown_obstacles) {
    Vec2 c = u.center;
    double r = u.radius_m;
    if (u.shape == sim::UnknownObstacle::Shape::Polygon) {
      c = {0, 0};
      for (const Vec2& v : u.polygon) c = c + v * (1.0 / static_cast<double>(u.polygon.size()));
      r = 0;
      for (const Vec2& v : u.polygon) r = std::max(r, norm(v - c));
    }
    EXPECT_TRUE(sc.map.in_free_space(c));
    if (distance_to_path(c, *path) - r < robot::amigobot().radius_m + 0.3) ++near;
  }
  EXPECT_GE(near, 2);
}

struct SimRun {
  nav::RunRecord rec;
  sim::Contacts contacts;
  Pose2 truth;
};

// One seeded run; with `global_scans`, from an unknown start (start_anywhere).
// `believed`: where the navigator is told the robot starts (default: where
// it does, robot.start).
SimRun run_seed(Scenario sc, std::uint64_t seed, int global_scans = 0,
                std::optional<Pose2> believed = std::nullopt) {
  sc.sim.seed = seed;
  const auto sm = sectors::SectorMap::build(sc.map, sc.sonar);
  nav::Roadmap rm = roadmap_of(sc, sm);
  sim::SimRobot robot(sim_robot_def(sc));
  nav::NavigatorHooks hooks;
  hooks.true_pose = [&] { return std::optional<Pose2>(robot.true_pose()); };
  nav::NavigatorSetup setup = navigator_setup(sc);
  if (believed) setup.task.start = *believed;
  nav::Navigator navigator(robot, sc.map, setup, sm, rm, hooks);
  if (global_scans > 0) navigator.start_anywhere(global_scans);
  SimRun r{navigator.run(), {}, {}};
  r.contacts = robot.world().contacts();
  r.truth = robot.true_pose();
  return r;
}

// The uncalibrated robot drives 130 in on odometry alone: the belief is
// inches off at the first scan (the paper: 8.5 in) and the first
// localization brings it within a fraction of that.
TEST(Scenarios, LabUncalibratedIsInchesOffAtTheFirstScanAndLocalizesThere) {
  Scenario sc = scenario("lab_uncalibrated.yaml");
  EXPECT_EQ(sc.navigator.strategy, nav::NavigatorDef::Strategy::FixedInterval);
  EXPECT_GT(sc.slip.wheel_diameter_ratio, 1.01);
  sc.navigator.max_iterations = 1;
  const nav::RunRecord rec = run_seed(sc, sc.sim.seed).rec;
  ASSERT_EQ(rec.iterations.size(), 1u);
  const nav::IterationRecord& it = rec.iterations[0];
  ASSERT_TRUE(it.scanned);
  ASSERT_TRUE(it.true_at_scan.has_value());
  const Vec2 truth = it.true_at_scan->position();
  const double before = norm(it.belief_at_scan.pose().position() - truth);
  const double after = norm(it.localization.belief.pose().position() - truth);
  EXPECT_GT(before, 4 * kInch);
  EXPECT_NE(it.localization.kind, nav::LocalizationKind::Failed);
  EXPECT_LT(after, before / 3);
}

// Between the alcoves and the ends the sectors hold only the two parallel
// side walls (relaxed localization at best), about half of the corridor's
// length (measured: 75 of 155 points along its axis); near the alcoves and
// the ends position can be fixed.
TEST(Scenarios, LongCorridorIsMostlyParallelWalls) {
  const Scenario sc = scenario("long_corridor.yaml");
  const auto sm = sectors::SectorMap::build(sc.map, sc.sonar);
  int parallel_only = 0, samples = 0;
  for (double x = 0.3; x < 15.75; x += 0.1) {
    const auto s = sm.locate({x, 0.7});
    ASSERT_TRUE(s.has_value()) << x;
    ++samples;
    parallel_only += !fixes_position(sm, *s);
  }
  EXPECT_GT(parallel_only, samples * 2 / 5);
  const auto middle = sm.locate({8.0, 0.7});
  EXPECT_EQ(sm.features_of(*middle).size(), 2u);
  EXPECT_FALSE(fixes_position(sm, *middle));
  EXPECT_TRUE(fixes_position(sm, *sm.locate({15.2, 0.7})));
  EXPECT_TRUE(fixes_position(sm, *sm.locate({5.2, 1.7})));  // in an alcove
}

// Start and goal are in different rooms (the straight line between them
// crosses walls), so the plan goes through doorways; the corridor's middle
// holds only its two parallel walls; a plant the map lacks.
TEST(Scenarios, OfficeFloorPlansThroughDoorways) {
  const Scenario sc = scenario("office_floor.yaml");
  const auto sm = sectors::SectorMap::build(sc.map, sc.sonar);
  const nav::Roadmap rm = roadmap_of(sc, sm);
  const Vec2 start = sc.robot.start.position();
  bool crosses_wall = false;
  for (const Ring& ring : sc.map.rings())
    for (std::size_t i = 0; i < ring.size(); ++i)
      crosses_wall |=
          segments_intersect(start, sc.robot.goal, ring[i], ring[(i + 1) % ring.size()]);
  EXPECT_TRUE(crosses_wall);
  const auto path = rm.plan(start, sc.robot.goal);
  ASSERT_TRUE(path.has_value());
  EXPECT_GT(path->length_m(), 1.2 * norm(sc.robot.goal - start));
  EXPECT_FALSE(fixes_position(sm, *sm.locate({5.0, 2.9})));  // the corridor's middle
  EXPECT_EQ(sc.world.unknown_obstacles.size(), 1u);
}

// The polished strip (friction 0.08) lies across the way from start to goal:
// the plan crosses it.
TEST(Scenarios, SlipperyFloorHasItsStripAcrossThePath) {
  const Scenario sc = scenario("slippery_floor.yaml");
  ASSERT_FALSE(sc.slip.floor_patches.empty());
  const sim::FloorPatch& strip = sc.slip.floor_patches[0];
  EXPECT_LT(strip.friction, 0.1);
  const auto sm = sectors::SectorMap::build(sc.map, sc.sonar);
  const auto path = roadmap_of(sc, sm).plan(sc.robot.start.position(), sc.robot.goal);
  ASSERT_TRUE(path.has_value());
  bool crosses = false;
  for (std::size_t i = 0; i + 1 < path->points.size(); ++i)
    for (std::size_t k = 0; k < strip.polygon.size(); ++k)
      crosses |= segments_intersect(path->points[i], path->points[i + 1], strip.polygon[k],
                                    strip.polygon[(k + 1) % strip.polygon.size()]);
  EXPECT_TRUE(crosses);
}

// The room of the paper's Fig. 11: 220 x 170.5 in, 24.2 square metres, a wall
// alcove (two more concave corners than a rectangle has) and obstacles.
TEST(Scenarios, SweepRoomIsThePapersFigure11Room) {
  const Scenario sc = scenario("sweep_room.yaml");
  const Box2 b = sc.map.bounds();
  EXPECT_NEAR((b.max.x - b.min.x) / kInch, 220.0, 1e-9);
  EXPECT_NEAR((b.max.y - b.min.y) / kInch, 170.5, 1e-9);
  EXPECT_NEAR((b.max.x - b.min.x) * (b.max.y - b.min.y), 24.2, 0.05);
  EXPECT_GE(sc.map.obstacle_count(), 2u);
  const auto sm = sectors::SectorMap::build(sc.map, sc.sonar);
  EXPECT_EQ(count_features(sm, FeatureKind::Corner, true), 6u);
}

// UMBmark (Borenstein and Feng 1996) on the hall's robot: a 4 m square driven
// counter-clockwise and clockwise on odometry. The wheelbase error Eb turns
// each true 90 degree turn into 90 / Eb, which shows with opposite signs in
// the two directions; the wheel-diameter error Ed curves every leg the same
// way in both. The mean and half-difference of the two heading residuals
// separate them (UMBmark's principle), against the analytic values.
TEST(Scenarios, UmbmarkHallSeparatesTheWheelbaseAndDiameterErrors) {
  Scenario sc = scenario("umbmark_hall.yaml");
  sc.slip.slip_noise = 0.0;
  sc.slip.floor_patches.clear();  // the polished patch is for the drive command's own tests
  double residual[2] = {0, 0};
  for (int dir = 0; dir < 2; ++dir) {
    sim::SimRobot robot(sim_robot_def(sc));
    const double turn = (dir == 0 ? 1 : -1) * 90 * kDeg;
    double odometry_turned = 0, true_turned = 0;
    double last_true = robot.true_pose().heading_rad, last_odo = robot.odometry().pose.heading_rad;
    auto accumulate = [&] {
      true_turned += wrap_angle(robot.true_pose().heading_rad - last_true);
      odometry_turned += wrap_angle(robot.odometry().pose.heading_rad - last_odo);
      last_true = robot.true_pose().heading_rad;
      last_odo = robot.odometry().pose.heading_rad;
    };
    for (int leg = 0; leg < 4; ++leg) {
      ASSERT_TRUE(robot::drive_straight(robot, 2.0).ok());
      accumulate();
      ASSERT_TRUE(robot::turn_by(robot, turn).ok());
      accumulate();
    }
    residual[dir] = true_turned - odometry_turned;
  }
  const double eb = sc.slip.wheelbase_ratio, ed = sc.slip.wheel_diameter_ratio;
  const double b = robot::amigobot().wheel_base_m;
  // Per 90 degree turn: 90 (1/Eb - 1); per 2 m leg: 2 (Ed - 1) / (Ed + 1) * 2 / b.
  const double turn_part = 4 * 90 * kDeg * (1 / eb - 1);
  const double leg_part = 4 * 2 * (ed - 1) / (ed + 1) * 2.0 / b;
  const double diameter = 0.5 * (residual[0] + residual[1]);
  const double wheelbase = 0.5 * (residual[0] - residual[1]);
  EXPECT_NEAR(wheelbase, turn_part, 0.2 * std::abs(turn_part));
  EXPECT_NEAR(diameter, leg_part, 0.2 * std::abs(leg_part));
}

// The robot disc the planner keeps clear.
double planner_radius(const Scenario& sc) {
  return robot::amigobot().radius_m + sc.planner.margin_m;
}

// The outlines of the world's unknown obstacles, for the flooded geometry.
void world_obstacles(const Scenario& sc, std::vector<Ring>& polygons,
                     std::vector<testing::Disc>& discs) {
  for (const sim::UnknownObstacle& u : sc.world.unknown_obstacles) {
    if (u.shape == sim::UnknownObstacle::Shape::Circle)
      discs.push_back({u.center, u.radius_m});
    else
      polygons.push_back(u.polygon);
  }
}

// The boxes stand on the way the known map's roadmap takes, and leave a way
// beside them (the flooded geometry): the robot must see them and go around;
// at these seeds it reaches the goal without touching anything.
TEST(Scenarios, CorridorBoxesAndDoorwayCabinetStandOnTheWayAndLeaveRoom) {
  for (const char* name : {"corridor_boxes.yaml", "doorway_cabinet.yaml"}) {
    SCOPED_TRACE(name);
    const Scenario sc = scenario(name);
    const auto sm = sectors::SectorMap::build(sc.map, sc.sonar);
    const auto path = roadmap_of(sc, sm).plan(sc.robot.start.position(), sc.robot.goal);
    ASSERT_TRUE(path.has_value());
    std::vector<Ring> polygons;
    std::vector<testing::Disc> discs;
    world_obstacles(sc, polygons, discs);
    const double r = planner_radius(sc);
    bool on_the_way = false;
    for (const Ring& box : polygons)
      for (std::size_t i = 0; i + 1 < path->points.size(); ++i)
        for (std::size_t k = 0; k < box.size(); ++k)
          on_the_way |= segment_distance(path->points[i], path->points[i + 1], box[k],
                                         box[(k + 1) % box.size()]) < r;
    EXPECT_TRUE(on_the_way);
    EXPECT_TRUE(testing::free_space_connects(sc.map, polygons, discs, r, sc.robot.start.position(),
                                             sc.robot.goal));
    for (const std::uint64_t seed : {1u, 2u, 3u}) {
      const SimRun run = run_seed(sc, seed);
      EXPECT_TRUE(run.rec.reached) << "seed " << seed << ": " << run.rec.reason;
      EXPECT_EQ(run.contacts.known.count + run.contacts.unknown.count, 0) << "seed " << seed;
      EXPECT_LT(norm(run.truth.position() - sc.robot.goal), 3 * kInch) << "seed " << seed;
    }
  }
}

// The local controller goes round the boxes between waypoints: with it the
// drives steer (VFH+) and need fewer replans on the way than with pure
// pursuit alone, and every run still reaches the goal.
TEST(Scenarios, TheLocalControllerSteersRoundTheBoxesWithFewerReplans) {
  const auto count = [](const nav::RunRecord& rec, const std::string& what) {
    int n = 0;
    for (const nav::IterationRecord& it : rec.iterations) {
      const auto at = it.note.find(what);
      if (at == std::string::npos) continue;
      n += std::atoi(it.note.c_str() + at + what.size());
    }
    return n;
  };
  Scenario with = scenario("corridor_boxes.yaml");
  Scenario without = with;
  without.navigator.local_controller = false;
  int steered = 0, replans_with = 0, replans_without = 0;
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    const SimRun a = run_seed(with, seed), b = run_seed(without, seed);
    EXPECT_TRUE(a.rec.reached) << "seed " << seed << ": " << a.rec.reason;
    EXPECT_TRUE(b.rec.reached) << "seed " << seed << ": " << b.rec.reason;
    steered += count(a.rec, "steered around obstacles for ");
    EXPECT_EQ(count(b.rec, "steered around obstacles for "), 0);
    replans_with += count(a.rec, "planned around new obstacles ");
    replans_without += count(b.rec, "planned around new obstacles ");
  }
  std::printf("steering cycles %d; replans on the way %d with VFH+, %d without\n", steered,
              replans_with, replans_without);
  EXPECT_GT(steered, 0);
  EXPECT_LT(replans_with, replans_without);
}

// The kidnapped robot: carried across the lab 20 s into the run (world.kidnap),
// its odometry unaware. With relocalization it finds itself lost, localizes
// globally and reaches the goal within 3 in; without (relocalize_after: 0)
// the same seeds go on from the old belief, and most never get there.
TEST(Scenarios, AKidnappedRobotFindsItselfLostAndRelocalizes) {
  const Scenario with = scenario("kidnapped_lab.yaml");
  ASSERT_EQ(with.world.kidnaps.size(), 1u);
  Scenario without = with;
  without.navigator.relocalize_after = 0;
  int reached_with = 0, reached_without = 0;
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    const SimRun a = run_seed(with, seed);
    // The robot was carried: its true pose jumped by the kidnap's distance.
    bool jumped = false;
    for (std::size_t i = 1; i < a.rec.trail.size(); ++i)
      jumped |= a.rec.trail[i].true_pose && a.rec.trail[i - 1].true_pose &&
                norm(a.rec.trail[i].true_pose->position() -
                     a.rec.trail[i - 1].true_pose->position()) > 1.0;
    EXPECT_TRUE(jumped) << "seed " << seed;
    EXPECT_GE(a.rec.relocalizations_found, 1) << "seed " << seed << ": " << a.rec.reason;
    if (a.rec.reached && norm(a.truth.position() - with.robot.goal) <= 3 * kInch) ++reached_with;
    const SimRun b = run_seed(without, seed);
    EXPECT_EQ(b.rec.relocalizations, 0);
    if (b.rec.reached && norm(b.truth.position() - with.robot.goal) <= 3 * kInch) ++reached_without;
  }
  std::printf("kidnapped lab, 6 seeds: reached within 3 in %d with relocalization, %d without\n",
              reached_with, reached_without);
  EXPECT_GE(reached_with, 5);
  EXPECT_LT(reached_without, reached_with);
}

// The walls a scan hears past tell a wrong belief from a right one: measured
// against the truth over the kidnapped lab (whose robot first localizes
// against the old belief, far from where it was carried) and the cluttered
// room (ghosts off boxes), every localization within 5 cm of the truth
// hears past at most Navigator::kHeardPastShare of its squarely faced
// walls, and most of those more than 0.5 m off hear past more.
TEST(Scenarios, TheWallsAScanHearsPastTellAWrongBeliefFromARightOne) {
  int right = 0, wrong = 0, wrong_caught = 0;
  double worst_right = 0.0;
  for (const char* name : {"kidnapped_lab.yaml", "cluttered_room.yaml"})
    for (std::uint64_t seed = 1; seed <= 4; ++seed)
      for (const nav::IterationRecord& it : run_seed(scenario(name), seed).rec.iterations) {
        if (!it.scanned || !it.true_at_scan ||
            it.localization.kind == nav::LocalizationKind::Failed)
          continue;
        const Pose2 localized = it.localization.belief.pose();
        const double off = norm(localized.position() - it.true_at_scan->position());
        if (off <= 0.05) {
          ++right;
          worst_right = std::max(worst_right, it.heard_past);
          EXPECT_LE(it.heard_past, nav::Navigator::kHeardPastShare)
              << name << " seed " << seed << " iteration " << it.index;
        } else if (off > 0.5) {
          ++wrong;
          wrong_caught += it.heard_past > nav::Navigator::kHeardPastShare;
        }
      }
  std::printf("heard past: right beliefs %d (worst %.2f), wrong ones caught %d of %d\n", right,
              worst_right, wrong_caught, wrong);
  ASSERT_GT(right, 20);
  ASSERT_GE(wrong, 3);
  EXPECT_GT(2 * wrong_caught, wrong);
}

// A robot that believes itself in a look-alike room: it stands in the
// goal's room, near its far corner, and the navigator is told it stands in
// the bottom-left room, which is the goal's room turned by 180 degrees about
// the corridor's centre (the same walls within the sonar's range of either
// corner; the doorways lie at different places along the corridor). Its
// localizations agree with the wrong belief; the doorway it drives to is a
// wall, and with no way to the goal left it localizes globally and reaches
// the goal. Without relocalization the same run ends "no path". (Before
// the global localizer refined only distinct proposals, two scans of a start
// anywhere left some random starts of 1-80 in such a room; none of 1-200 now.)
TEST(Scenarios, ALookAlikeRoomIsLeftByRelocalizingWhenNoWayLeadsOut) {
  Scenario with = scenario("office_floor.yaml");
  with.robot.start = {5.6, 5.4, 0.0};
  const Pose2 believed{10.0 - 5.6, 6.0 - 5.4, std::numbers::pi};
  Scenario without = with;
  without.navigator.relocalize_after = 0;
  const SimRun b = run_seed(without, 1, 0, believed);
  EXPECT_FALSE(b.rec.reached) << b.rec.reason;
  EXPECT_EQ(b.rec.reason.rfind("no path", 0), 0u) << b.rec.reason;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    const SimRun a = run_seed(with, seed, 0, believed);
    EXPECT_TRUE(a.rec.reached) << "seed " << seed << ": " << a.rec.reason;
    EXPECT_LE(norm(a.truth.position() - with.robot.goal), 3 * kInch) << "seed " << seed;
    EXPECT_GE(a.rec.relocalizations_found, 1) << "seed " << seed;
  }
}

// A start anywhere (run --start unknown) on the office floor: the start
// room's corner has a look-alike in the room across the corridor, turned
// by 180 degrees, that three scans often cannot tell apart (the robot then
// sets off from the wrong room and "reaches" the mirror of the goal, 8 m
// off). The navigator scans on until one hypothesis is decided: every run
// ends at the goal, and some needed more than three scans.
TEST(Scenarios, AStartAnywhereOnTheOfficeFloorScansOnUntilTheLookAlikesAreToldApart) {
  const Scenario sc = scenario("office_floor.yaml");
  int beyond_three = 0;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    const SimRun r = run_seed(sc, seed, nav::Navigator::kStartAnywhereScans);
    EXPECT_TRUE(r.rec.reached) << "seed " << seed << ": " << r.rec.reason;
    EXPECT_LE(norm(r.truth.position() - sc.robot.goal), 3 * kInch) << "seed " << seed;
    EXPECT_LE(r.rec.global_scans, nav::Navigator::kStartAnywhereScans) << "seed " << seed;
    beyond_three += r.rec.global_scans > 3;
  }
  EXPECT_GT(beyond_three, 0);
}

// A start anywhere in the middle of a hall far wider than twice the
// sonar's range (30 m x 26 m, 2.54 m): the first scan hears nothing, and
// the exploring drive goes on, its sonar firing, until an echo within
// 0.8 m (up to 10 m at a time): the robot crosses the hall to a wall
// without touching it (a silent scan says no wall's normal meets the robot
// within the range). There one wall is heard, which fixes no pose (poses
// along every wall fit it), and the next drive goes along that wall, on
// until an echo ahead: to a corner, where two walls and the corner fix the
// pose — up to what no scan can tell apart: with 2.54 m of range a corner
// of the hall sounds like any other turned onto it (the hall's half-turn,
// and a quarter turn with the two walls' distances swapped). Checked
// against the hall's geometry: the belief when the first cycle starts is
// where the truth is relative to its corner, relative to some corner
// (each corner's frame along one wall, the other wall counter-clockwise).
// (Before the drives along a wall, every round ended with poses along
// the walls and no precise one, and the run with "no pose"; before the
// exploring drives, 2.04 m moves kept the robot in the silent middle for
// the whole first round.)
TEST(Scenarios, AStartAnywhereThatHearsNothingCrossesTheHallToACorner) {
  constexpr double kW = 30.0, kH = 26.0;
  Scenario sc = parse_scenario(R"(units: m
map: {boundary: [[0,0],[30,0],[30,26],[0,26]]}
robot: {start: [14.5, 13, 0], goal: [20, 20]}
sonar: {min_range: 0.127, max_range: 2.54, max_incidence: 15}
navigator: {max_time: 900}
)",
                               "hall.yaml");
  const SimRun r = run_seed(sc, 1, nav::Navigator::kStartAnywhereScans);
  // Found in the first round.
  EXPECT_LE(r.rec.global_scans, nav::Navigator::kStartAnywhereScans);
  ASSERT_FALSE(r.rec.iterations.empty()) << r.rec.reason;
  const nav::IterationRecord& first = r.rec.iterations.front();
  ASSERT_TRUE(first.true_at_scan.has_value());
  const Vec2 believed = first.belief_before.pose().position();
  // Where the cycle began: the truth's trail at its start.
  std::optional<Vec2> truth;
  for (const nav::TrailPoint& p : r.rec.trail)
    if (p.true_pose && p.t_s <= first.t_start_s) truth = p.true_pose->position();
  ASSERT_TRUE(truth.has_value());
  // A position in the frame of the hall's nearest corner: its origin, the
  // wall along u, the other along v = u turned a quarter counter-clockwise.
  const auto at_corner = [&](Vec2 p) {
    const std::array<std::pair<Vec2, Vec2>, 4> corners{
        {{{0, 0}, {1, 0}}, {{kW, 0}, {0, 1}}, {{kW, kH}, {-1, 0}}, {{0, kH}, {0, -1}}}};
    const auto& [c, u] = *std::min_element(
        corners.begin(), corners.end(),
        [&](const auto& a, const auto& b) { return norm(p - a.first) < norm(p - b.first); });
    const Vec2 v{-u.y, u.x};
    return Vec2{dot(p - c, u), dot(p - c, v)};
  };
  EXPECT_LT(norm(at_corner(believed) - at_corner(*truth)), 0.2)
      << "believed (" << believed.x << ", " << believed.y << "), truth (" << truth->x << ", "
      << truth->y << ")";
  // At a corner: within the sonar's range of two walls.
  const double dx = std::min(truth->x, kW - truth->x), dy = std::min(truth->y, kH - truth->y);
  EXPECT_LT(std::max(dx, dy), 2.54) << "(" << truth->x << ", " << truth->y << ")";
  EXPECT_EQ(r.contacts.known.count, 0);
}

// A goal 2.3 m from the only two walls in range, with a goal ellipse of
// 0.1 m: each fix there (two walls near the sonar's range) is about 3 cm in
// sigma, 0.1-0.13 m at 3 sigma, so that a fix alone rarely meets the
// ellipse; standing at the goal again, the robot fuses each new fix with
// the one before (Navigator::localize_here), and the belief tightens until
// it does. Before the fusion no run of seeds 1-6 reached the goal (the
// five attempts each started afresh; AMRISim's AMROffice, whose goal hears
// two short walls at 2.0 and 2.7 m, reached it in none of 20 runs, in all
// of them since, docs/maps.md).
TEST(Scenarios, AGoalWhoseFixesAreLooserThanItsEllipseIsReachedByFusingThem) {
  const Scenario sc =
      load_scenario(std::string(SECTORNAV_SOURCE_DIR) + "/tests/data/far_goal.yaml");
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    const SimRun r = run_seed(sc, seed);
    ASSERT_TRUE(r.rec.reached) << "seed " << seed << ": " << r.rec.reason;
    EXPECT_LT(norm(r.truth.position() - sc.robot.goal), 3 * kInch) << "seed " << seed;
    // Reached after more than one attempt, with a fused fix on the way.
    int fused = 0;
    for (const nav::IterationRecord& it : r.rec.iterations)
      if (it.note.find("fused with the fix before it at the goal") != std::string::npos) ++fused;
    EXPECT_GE(fused, 1) << "seed " << seed;
    EXPECT_LE(r.rec.final_belief.ellipse(sc.localizer.k).semi_major_m, 0.1) << "seed " << seed;
  }
}

// A goal by a long wall with nothing else in range (a dock in a hall): its
// scans hear that wall alone, a relaxed fix that leaves the position along
// the wall as loose as the drive there made it, and a rescan there does not
// tighten it. A box stands 1 m away, beside the wall: at the goal's first
// loose fix the robot steps to where the box's face and the wall give a
// precise fix, and comes back. Before, every run of seeds 1-6 ended "at the
// goal, but the belief did not meet the goal tolerance and ellipse in 5
// attempts" (as two of AMRISim's AMROffice's 60 runs from an unknown start
// did, docs/navigation.md).
TEST(Scenarios, AGoalWhoseFixesAreLooseIsReachedByAStepToAPreciseSpot) {
  const Scenario sc = parse_scenario(R"(units: m
map:
  boundary: [[0,0],[10,0],[10,6],[0,6]]
  obstacles: [[[8.0,1.2],[8.4,1.2],[8.4,1.6],[8.0,1.6]]]
sonar: {min_range: 0.127, max_range: 2.54, max_incidence: 15}
robot: {start: [0.6, 0.6, 0], goal: [7.0, 0.6]}
)",
                                     "dock_hall.yaml");
  const auto sm = sectors::SectorMap::build(sc.map, sc.sonar);
  // The goal's sector hears the long wall alone.
  const auto at_goal = sm.locate(sc.robot.goal);
  ASSERT_TRUE(at_goal);
  ASSERT_EQ(nav::localizability(sm, *at_goal), nav::Localizability::Relaxed);
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    const SimRun r = run_seed(sc, seed);
    ASSERT_TRUE(r.rec.reached) << "seed " << seed << ": " << r.rec.reason;
    EXPECT_LT(norm(r.truth.position() - sc.robot.goal), 3 * kInch) << "seed " << seed;
    EXPECT_EQ(r.contacts.known.count, 0) << "seed " << seed;
    // The step: after a loose fix at the goal, a cycle whose drive ends off
    // it, within 1.5 m, with a precise fix there; then the goal again.
    std::size_t stepped = r.rec.iterations.size();
    for (std::size_t i = 0; i + 1 < r.rec.iterations.size() && stepped == r.rec.iterations.size();
         ++i)
      if (r.rec.iterations[i].note.find("the goal's fix is too loose") != std::string::npos)
        stepped = i + 1;
    ASSERT_LT(stepped, r.rec.iterations.size()) << "seed " << seed;
    const nav::IterationRecord& step = r.rec.iterations[stepped];
    const double off = norm(step.subgoal.point - sc.robot.goal);
    EXPECT_GE(off, 0.3) << "seed " << seed;
    EXPECT_LE(off, 1.5) << "seed " << seed;
    EXPECT_EQ(step.localization.kind, nav::LocalizationKind::Precise) << "seed " << seed;
    EXPECT_LT(norm(r.rec.iterations.back().subgoal.point - sc.robot.goal), 0.05) << "seed " << seed;
  }
}

// A goal in a room's corner, 0.25 m from both walls (import-map's default
// goal, the reachable point farthest from the start, lies so): the belief
// the subgoal chooser predicts there does not keep its ellipse clear of the
// walls, so every subgoal is an ellipse limit at the robot, pushed on to
// the path's end. Before, a subgoal pushed on to the goal kept its reason:
// the robot stood within a centimetre of the goal, scanning, until the
// 1200 s limit (seeds 1-3, 33-34 cycles each; a ROS map of a small arena
// imported with its farthest point as the goal reached it in 6 of 10
// runs). Pushed on to the path's end, a subgoal is the goal: its attempts
// count and the run ends there.
// A 4 m x 3 m room with a box near its middle, the robot starting at
// (0.6, 0.6) m, with `goal`.
Scenario room_with_goal(const std::string& goal) {
  return parse_scenario(R"(units: m
map:
  boundary: [[0,0],[4,0],[4,3],[0,3]]
  obstacles: [[[1.8,1.2],[2.2,1.2],[2.2,1.6],[1.8,1.6]]]
sonar: {min_range: 0.127, max_range: 2.54, max_incidence: 15}
robot: {start: [0.6, 0.6, 0], goal: )" +
                            goal + "}\n",
                        "room.yaml");
}

TEST(Scenarios, ASubgoalPushedOnToThePathsEndIsTheGoal) {
  const Scenario sc = room_with_goal("[3.75, 2.75]");
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    const SimRun r = run_seed(sc, seed);
    ASSERT_TRUE(r.rec.reached) << "seed " << seed << ": " << r.rec.reason;
    EXPECT_EQ(r.rec.reason, "goal reached") << "seed " << seed;
    EXPECT_LT(norm(r.truth.position() - sc.robot.goal), 3 * kInch) << "seed " << seed;
    EXPECT_LE(r.rec.iterations.size(), 10u) << "seed " << seed;
    // The last cycle's subgoal is the goal itself.
    ASSERT_FALSE(r.rec.iterations.empty());
    EXPECT_EQ(r.rec.iterations.back().subgoal.reason, nav::SubgoalReason::Goal) << "seed " << seed;
  }
}

// A goal 0.15 m from a wall, nearer than the planner's disc (the robot's
// 0.18 m radius and the roadmap's 3 cm margin) may stand: the plans end
// where the robot fits nearest it, within the 3 in a run must come, and
// the run reaches it. Before, every run ended at once with "no path".
TEST(Scenarios, AGoalNearerAWallThanTheRobotFitsIsReachedFromBesideIt) {
  const Scenario sc = room_with_goal("[3.85, 1.5]");
  const auto sm = sectors::SectorMap::build(sc.map, sc.sonar);
  ASSERT_FALSE(roadmap_of(sc, sm).free_space().valid(sc.robot.goal));
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    const SimRun r = run_seed(sc, seed);
    ASSERT_TRUE(r.rec.reached) << "seed " << seed << ": " << r.rec.reason;
    EXPECT_LT(norm(r.truth.position() - sc.robot.goal), 3 * kInch) << "seed " << seed;
    EXPECT_EQ(r.contacts.known.count, 0) << "seed " << seed;
    ASSERT_FALSE(r.rec.iterations.empty());
    EXPECT_NE(r.rec.iterations.front().note.find("nearer than the robot fits"), std::string::npos);
  }
}

// A goal whose only echoes are two pillars' faces 2.6 m away, heard from
// the transducers (0.1-0.15 m ahead of the centre) though beyond the sonar's
// range from the centre: the map explains them there, and the robot does
// not take itself for lost. Before (only the centre's sector counted) 17 of
// seeds 1-20 relocalized at the goal, drove off and did not finish, and the
// 3 that reached it believed themselves there 0.8-0.95 m off.
TEST(Scenarios, EchoesFromBeyondTheCentresRangeDoNotMakeTheRobotLost) {
  const Scenario sc = load_scenario(std::string(SECTORNAV_SOURCE_DIR) + "/tests/data/pillars.yaml");
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    const SimRun r = run_seed(sc, seed);
    ASSERT_TRUE(r.rec.reached) << "seed " << seed << ": " << r.rec.reason;
    EXPECT_EQ(r.rec.relocalizations, 0) << "seed " << seed;
    EXPECT_LT(norm(r.truth.position() - sc.robot.goal), 3 * kInch) << "seed " << seed;
  }
}

// A start anywhere in a 10 m square room with a small triangle near its
// middle: most scans hear one wall or none, and the moves of global
// localization, chosen blind, would run the robot into the walls and the
// triangle (46, 36, 60, 57 and 41 contacts on seeds 1-5 before the guard;
// since the probe moves' summed separation, without the guard, 55 and 20 on
// seeds 2 and 7 of 1-8). The sonar, firing on the way, stops each move
// short of what it hears in the robot's way, and an exploring drive at the
// first echo within 0.8 m: no move of the start's localization touches a
// wall. The contacts counted are those before the first cycle: the room is
// fourfold symmetric but for the triangle, and a run that takes a look-alike
// pose drives on it into the triangle's silent corner (seeds 1 and 8 since
// the exploring drives, 14 and 17 contacts, all after the start).
TEST(Scenarios, TheMovesOfAStartAnywhereStopForWhatTheSonarHearsAhead) {
  const Scenario sc = parse_scenario(R"(units: m
map:
  boundary: [[0,0],[10,0],[10,10],[0,10]]
  obstacles: [[[4.8,5.6],[5.3,5.6],[5.05,6.0]]]
robot: {start: [5.0, 3.6, 60], goal: [9, 9]}
sonar: {min_range: 0.15, max_range: 2.5, max_incidence: 15}
)",
                                     "square.yaml");
  int moved = 0;
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    const SimRun r = run_seed(sc, seed, nav::Navigator::kStartAnywhereScans);
    EXPECT_GT(r.rec.global_scans, 1) << "seed " << seed;
    const double started =
        r.rec.iterations.empty() ? r.rec.robot_time_s : r.rec.iterations.front().t_start_s;
    int touched = 0;
    for (const sim::ContactEvent& c : r.contacts.events)
      touched += c.with == sim::ContactEvent::With::Known && c.t_s < started;
    std::printf("seed %d: %d contacts with walls, %d of them before the first cycle\n",
                static_cast<int>(seed), r.contacts.known.count, touched);
    EXPECT_EQ(touched, 0) << "seed " << seed;
    // The start's moves went somewhere: the truth when the first cycle
    // began is metres from the start.
    double farthest = 0.0;
    for (const nav::TrailPoint& p : r.rec.trail)
      if (p.true_pose && p.t_s < started)
        farthest = std::max(farthest, norm(p.true_pose->position() - sc.robot.start.position()));
    moved += farthest > 1.0;
  }
  EXPECT_GE(moved, 6);
}

// Three people walk across the office floor, one across the planned way.
TEST(Scenarios, OfficePeopleWalkAcrossTheWay) {
  const Scenario sc = scenario("office_people.yaml");
  ASSERT_EQ(sc.world.movers.size(), 3u);
  const auto sm = sectors::SectorMap::build(sc.map, sc.sonar);
  const auto path = roadmap_of(sc, sm).plan(sc.robot.start.position(), sc.robot.goal);
  ASSERT_TRUE(path.has_value());
  int crossing = 0;
  for (const sim::Mover& m : sc.world.movers) {
    EXPECT_TRUE(m.loop);
    bool crosses = false;
    for (std::size_t i = 0; i + 1 < m.path.size(); ++i)
      for (std::size_t j = 0; j + 1 < path->points.size(); ++j)
        crosses |=
            segments_intersect(m.path[i], m.path[i + 1], path->points[j], path->points[j + 1]);
    crossing += crosses;
  }
  EXPECT_GE(crossing, 1);
}

// Keeping out of traffic (navigator.traffic): where the obstacle layer saw
// something move on, the robot does not stop. Counted against the truth's
// lanes (each mover's path widened by its radius, the robot's and 2 cm)
// over eight seeds, with the traffic avoided and ignored (the navigator
// before it, bit for bit): the stops the navigator chooses (the cycles'
// subgoals but the goal) in a lane. The scans whose start is in a lane are
// printed beside them but not asserted: people walk into the robot
// wherever it stands, and most scans in a lane come after a push, not
// from a stop chosen there (seeds 1-8: 39 of 153 against 44 of 180; over
// seeds 1-24 before the probe moves' summed separation 20.5 % against
// 22.3 %, the comparison this test made until that change flipped it on
// seeds 1-8).
TEST(Scenarios, TheRobotStopsOutOfTheLanesPeopleWalk) {
  const Scenario avoid = scenario("office_people.yaml");
  ASSERT_TRUE(avoid.navigator.avoid_traffic);
  Scenario ignore = avoid;
  ignore.navigator.avoid_traffic = false;
  const double body = robot::amigobot().radius_m;
  constexpr double kGap_m = 0.02;  // a walker passing nearer brushes the robot as its scan slips
  const auto in_lane = [&](Vec2 p) {
    for (const sim::Mover& m : avoid.world.movers)
      for (std::size_t i = 0; i + 1 < m.path.size(); ++i)
        if (distance_to_segment(p, m.path[i], m.path[i + 1]) < m.radius_m + body + kGap_m)
          return true;
    return false;
  };
  struct Counts {
    int scans = 0, scans_in_lane = 0, stops = 0, stops_in_lane = 0;
  };
  const auto count = [&](const Scenario& sc) {
    Counts c;
    for (std::uint64_t seed = 1; seed <= 8; ++seed)
      for (const nav::IterationRecord& it : run_seed(sc, seed).rec.iterations) {
        if (it.scanned && it.true_at_scan) {
          ++c.scans;
          c.scans_in_lane += in_lane(it.true_at_scan->position());
        }
        if (it.subgoal.reason != nav::SubgoalReason::Goal) {
          ++c.stops;
          c.stops_in_lane += in_lane(it.subgoal.point);
        }
      }
    return c;
  };
  const Counts a = count(avoid), i = count(ignore);
  std::printf("stops in a lane: %d of %d avoiding traffic, %d of %d ignoring it\n", a.stops_in_lane,
              a.stops, i.stops_in_lane, i.stops);
  std::printf("scans in a lane: %d of %d avoiding traffic, %d of %d ignoring it\n", a.scans_in_lane,
              a.scans, i.scans_in_lane, i.scans);
  ASSERT_GT(a.stops, 0);
  ASSERT_GT(i.stops, 0);
  // Less than half the share (seeds 1-8: 15 of 116 against 54 of 170).
  EXPECT_LT(static_cast<double>(a.stops_in_lane) / a.stops,
            0.5 * static_cast<double>(i.stops_in_lane) / i.stops);
}

// A lane ahead (navigator.lane_wait): the robot holds at its edge and
// crosses right after someone has left it. The walker from the office's
// top-left room steps into the corridor's middle and back, and a robot that
// crosses its lane at any moment is pinned against the corridor's wall and
// scrapes it after (a sonar robot hears the walker in the doorway about a
// second before it reaches the corridor). Over seeds 1-20, against the same
// navigator crossing at once: fewer runs touch a known wall (7 against 12)
// and fewer contacts in all (97 against 202); over 300 seeds 78 against 117
// runs (docs/navigation.md). Seeds 1-12 alone, since the roadmap's way out
// of a doorway keeps its clearance, tie on runs (6 and 6).
TEST(Scenarios, ALaneIsCrossedRightAfterSomeoneLeftIt) {
  const Scenario hold = scenario("office_people.yaml");
  ASSERT_GT(hold.navigator.lane_wait_s, 0.0);
  Scenario at_once = hold;
  at_once.navigator.lane_wait_s = 0.0;
  const auto count = [](const Scenario& sc, int& runs, int& contacts) {
    for (std::uint64_t seed = 1; seed <= 20; ++seed) {
      const int k = run_seed(sc, seed).contacts.known.count;
      runs += k > 0;
      contacts += k;
    }
  };
  int runs_hold = 0, contacts_hold = 0, runs_at_once = 0, contacts_at_once = 0;
  count(hold, runs_hold, contacts_hold);
  count(at_once, runs_at_once, contacts_at_once);
  std::printf("runs touching a known wall: %d holding (%d contacts), %d crossing at once (%d)\n",
              runs_hold, contacts_hold, runs_at_once, contacts_at_once);
  EXPECT_LT(runs_hold, runs_at_once);
  EXPECT_LT(contacts_hold, contacts_at_once);
}

// navigator.max_time holds within a drive: a limit that falls while the
// robot drives to its first subgoal ends the run there, the robot stopped,
// instead of at the end of the cycle (before, runs of the office with people
// ran to 1 321 s for a 1 200 s limit: a drive, a lane hold and a scan).
// The drive's window comes from a run without the limit; the run with it is
// the same run, bit for bit, up to the limit.
TEST(Scenarios, TheTimeLimitStopsARunInTheMiddleOfADrive) {
  Scenario sc = scenario("office_floor.yaml");
  const SimRun free_run = run_seed(sc, 1);
  ASSERT_GE(free_run.rec.iterations.size(), 2u);
  const nav::IterationRecord& first = free_run.rec.iterations.front();
  ASSERT_TRUE(first.scanned);
  ASSERT_FALSE(first.scan.readings.empty());
  const double drive_end = first.scan.readings.front().reading.t_s;
  ASSERT_GT(drive_end - first.t_start_s, 4.0);
  const double limit = std::round(5.0 * (first.t_start_s + drive_end)) / 10.0;  // mid-drive, 0.1 s
  sc.navigator.max_time_s = limit;
  const SimRun r = run_seed(sc, 1);
  char want[64];
  std::snprintf(want, sizeof want, "time limit of %g s reached", limit);
  EXPECT_EQ(r.rec.reason, want);
  ASSERT_EQ(r.rec.iterations.size(), 1u);
  EXPECT_EQ(r.rec.iterations.front().drive, "interrupted");
  EXPECT_FALSE(r.rec.iterations.front().scanned);
  // Stopped within a control step and the stop's ramp down (0.3 m/s at the
  // AmigoBot's deceleration), long before the scan the free run made.
  EXPECT_GE(r.rec.robot_time_s, limit);
  EXPECT_LT(r.rec.robot_time_s, limit + 1.5);
  EXPECT_LT(r.rec.robot_time_s, drive_end);
  // The same run up to the limit.
  ASSERT_FALSE(r.rec.trail.empty());
  for (const nav::TrailPoint& p : r.rec.trail) {
    if (p.t_s > limit) break;
    const auto same = std::find_if(free_run.rec.trail.begin(), free_run.rec.trail.end(),
                                   [&](const nav::TrailPoint& q) { return q.t_s == p.t_s; });
    ASSERT_NE(same, free_run.rec.trail.end()) << p.t_s;
    EXPECT_EQ(same->odometry.x_m, p.odometry.x_m) << p.t_s;
    EXPECT_EQ(same->odometry.y_m, p.odometry.y_m) << p.t_s;
  }
}

// The time limit also holds in a start anywhere: a limit that falls during
// the first scan of the global localization ends the run when that scan
// is done, not after further rounds of an exploring move and a scan each
// (about 30 s apiece at the AmigoBot's 60 stops).
TEST(Scenarios, TheTimeLimitStopsAStartAnywhereAfterItsScan) {
  Scenario sc = scenario("paper_lab.yaml");
  const SimRun free_run = run_seed(sc, 1, 6);
  ASSERT_FALSE(free_run.rec.iterations.empty());
  ASSERT_GE(free_run.rec.global_scans, 2) << "the first scan alone decides nothing";
  const double limit = 5.0;
  sc.navigator.max_time_s = limit;
  const SimRun r = run_seed(sc, 1, 6);
  char want[64];
  std::snprintf(want, sizeof want, "time limit of %g s reached", limit);
  EXPECT_EQ(r.rec.reason, want);
  EXPECT_TRUE(r.rec.iterations.empty());
  EXPECT_EQ(r.rec.global_scans, 1);
  // One scan's turn (about 30 s), not two or three with the moves between.
  EXPECT_LT(r.rec.robot_time_s, 45.0);
}

// "No path" only when there is none: every run of these seeds that ends so
// is checked against the flooded geometry of the map and the world's
// obstacles (a proof that no way exists, see free_space_connectivity.hpp).
TEST(Scenarios, EveryNoPathIsTrue) {
  int no_path = 0;
  for (const char* name : {"cluttered_room.yaml", "corridor_boxes.yaml", "doorway_cabinet.yaml"})
    for (std::uint64_t seed = 1; seed <= 4; ++seed) {
      const Scenario sc = scenario(name);
      const SimRun run = run_seed(sc, seed);
      if (run.rec.reason.find("no path") == std::string::npos) continue;
      ++no_path;
      std::vector<Ring> polygons;
      std::vector<testing::Disc> discs;
      world_obstacles(sc, polygons, discs);
      EXPECT_FALSE(testing::free_space_connects(sc.map, polygons, discs, planner_radius(sc),
                                                run.truth.position(), sc.robot.goal))
          << name << " seed " << seed << ": " << run.rec.reason;
    }
  // And the blocked doorway, whose "no path" is real.
  Scenario blocked =
      load_scenario(std::string(SECTORNAV_SOURCE_DIR) + "/tests/data/office_blocked.yaml");
  const SimRun run = run_seed(blocked, 1);
  ASSERT_NE(run.rec.reason.find("no path"), std::string::npos) << run.rec.reason;
  std::vector<Ring> polygons;
  std::vector<testing::Disc> discs;
  world_obstacles(blocked, polygons, discs);
  EXPECT_FALSE(testing::free_space_connects(blocked.map, polygons, discs, planner_radius(blocked),
                                            run.truth.position(), blocked.robot.goal));
  std::printf("runs ending with no path: %d of 12, each confirmed\n", no_path);
}

}  // namespace
}  // namespace sectornav
