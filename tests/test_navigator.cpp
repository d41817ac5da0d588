// The navigator end to end on the simulated robot: it reaches the goal on the
// lab and on a multi-room floor at fixed seeds, and ends every failure with a
// reason (an unreachable goal, a doorway blocked by an unknown obstacle).
#include <gtest/gtest.h>

#include <cmath>

#include "free_space_connectivity.hpp"
#include "scenario/scenario.hpp"
#include "sectornav/nav/navigator.hpp"
#include "sectornav/robot/description.hpp"
#include "sectornav/sectors/sector_map.hpp"
#include "sectornav/sim/sim_robot.hpp"

namespace sectornav::nav {
namespace {

std::string path_of(const std::string& rel) {
  return std::string(SECTORNAV_SOURCE_DIR) + "/" + rel;
}

struct Outcome {
  RunRecord rec;
  Pose2 truth;
  std::size_t blocked = 0;
};

Outcome navigate(Scenario sc, std::uint64_t seed) {
  sc.sim.seed = seed;
  const auto sm = sectors::SectorMap::build(sc.map, sc.sonar);
  Roadmap rm = Roadmap::build(sc.map, sm, robot::amigobot().radius_m, sc.planner, seed);
  sim::SimRobot robot(sim_robot_def(sc));
  NavigatorHooks hooks;
  hooks.true_pose = [&] { return std::optional<Pose2>(robot.true_pose()); };
  Navigator nav(robot, sc.map, navigator_setup(sc), sm, rm, hooks);
  Outcome o{nav.run(), robot.true_pose(), rm.free_space().blocked().size()};
  return o;
}

void expect_reached(const Scenario& sc, const Outcome& o) {
  EXPECT_TRUE(o.rec.reached) << o.rec.reason;
  EXPECT_EQ(o.rec.reason, "goal reached");
  // The truth, not the belief: within 3 inches of the goal.
  EXPECT_LT(norm(o.truth.position() - sc.robot.goal), 3 * 0.0254);
  const Vec2 believed{o.rec.final_belief.mean.x(), o.rec.final_belief.mean.y()};
  EXPECT_LE(norm(believed - sc.robot.goal), sc.navigator.goal_tolerance_m + 1e-9);
  EXPECT_GT(o.rec.precise, 0);
  // The record is complete: every iteration has a path and, when it scanned,
  // readings; the trail carries the truth.
  ASSERT_FALSE(o.rec.iterations.empty());
  for (const IterationRecord& it : o.rec.iterations) {
    EXPECT_FALSE(it.path.points.empty());
    if (it.scanned) {
      EXPECT_GT(it.scan.readings.size(), 100u);
    }
    EXPECT_TRUE(it.true_after.has_value());
  }
  ASSERT_FALSE(o.rec.trail.empty());
  EXPECT_TRUE(o.rec.trail.back().true_pose.has_value());
  EXPECT_GE(o.rec.travelled_m, norm(sc.robot.goal - sc.robot.start.position()));
}

TEST(Navigator, ReachesTheLabGoal) {
  const Scenario sc = load_scenario(path_of("scenarios/paper_lab.yaml"));
  for (const std::uint64_t seed : {1u, 2u, 3u}) {
    SCOPED_TRACE(seed);
    expect_reached(sc, navigate(sc, seed));
  }
}

// The navigator makes its tracking localizer by name (localizer.method):
// the EKF on the sectors' data association also brings the robot home, by a
// run of its own (other estimates, so other subgoals and scans).
TEST(Navigator, TracksWithTheLocalizerItIsGivenByName) {
  Scenario sc = load_scenario(std::string(SECTORNAV_SOURCE_DIR) + "/scenarios/paper_lab.yaml");
  const Outcome sectors_run = navigate(sc, 1);
  sc.localizer.method = "ekf";
  const Outcome ekf_run = navigate(sc, 1);
  expect_reached(sc, ekf_run);
  EXPECT_NE(ekf_run.truth.x_m, sectors_run.truth.x_m);
}

TEST(Navigator, ReachesTheGoalRoomOfTheOfficeFloor) {
  const Scenario sc = load_scenario(path_of("scenarios/office_floor.yaml"));
  for (const std::uint64_t seed : {1u, 4u}) {
    SCOPED_TRACE(seed);
    expect_reached(sc, navigate(sc, seed));
  }
}

TEST(Navigator, SameSeedSameRun) {
  const Scenario sc = load_scenario(path_of("scenarios/paper_lab.yaml"));
  const Outcome a = navigate(sc, 9), b = navigate(sc, 9);
  EXPECT_EQ(a.truth.x_m, b.truth.x_m);
  EXPECT_EQ(a.truth.y_m, b.truth.y_m);
  EXPECT_EQ(a.rec.iterations.size(), b.rec.iterations.size());
  EXPECT_EQ(a.rec.robot_time_s, b.rec.robot_time_s);
}

TEST(Navigator, AnUnreachableGoalEndsAtOnceNamingStartAndGoal) {
  // The goal room's doorway is 0.3 m wide: narrower than the robot.
  Scenario sc = parse_scenario(R"(
units: m
map:
  boundary: [[0,0],[3,0],[3,1.35],[3.1,1.35],[3.1,0],[6,0],[6,3],[3.1,3],[3.1,1.65],[3,1.65],[3,3],[0,3]]
robot: {start: [1, 1.5, 0], goal: [5, 1.5]}
sonar: {min_range: 0.1, max_range: 2, max_incidence: 15}
)",
                               "narrow_door.yaml");
  const Outcome o = navigate(sc, 1);
  EXPECT_FALSE(o.rec.reached);
  EXPECT_NE(o.rec.reason.find("no path from (1.00, 1.50) m to the goal (5.00, 1.50) m"),
            std::string::npos)
      << o.rec.reason;
  EXPECT_EQ(o.rec.iterations.size(), 1u);
  EXPECT_NEAR(o.rec.travelled_m, 0.0, 1e-9);
}

// The only doorway into the goal room is blocked by a box the map lacks. The
// robot sees it (the obstacle layer), stops short, waits for the way to clear
// and ends with "no path" — and that is true: the map and the box leave no
// way for the robot (the geometry, flooded, not the roadmap), while the map
// alone does.
TEST(Navigator, ADoorwayBlockedByAnUnknownObstacleEndsWithATrueNoPath) {
  const Scenario sc = load_scenario(path_of("tests/data/office_blocked.yaml"));
  const Outcome o = navigate(sc, 1);
  EXPECT_FALSE(o.rec.reached);
  EXPECT_NE(o.rec.reason.find("no path"), std::string::npos) << o.rec.reason;
  ASSERT_EQ(sc.world.unknown_obstacles.size(), 1u);
  const double r = robot::amigobot().radius_m + sc.planner.margin_m;
  const Vec2 at = o.truth.position();
  EXPECT_FALSE(testing::free_space_connects(sc.map, {sc.world.unknown_obstacles[0].polygon}, {}, r,
                                            at, sc.robot.goal));
  EXPECT_TRUE(testing::free_space_connects(sc.map, {}, {}, r, at, sc.robot.goal));
  // It saw the box before it touched it, and never entered the goal room.
  for (const auto& it : o.rec.iterations) EXPECT_NE(it.drive, "stalled");
  for (const auto& t : o.rec.trail) EXPECT_LT(t.true_pose->y_m, 3.6);
  // The last plan knew of the box: confirmed cells in the doorway.
  const auto& last = o.rec.iterations.back();
  int in_doorway = 0;
  for (const Vec2& c : last.obstacles)
    in_doorway += c.x > 5.9 && c.x < 7.0 && c.y > 3.1 && c.y < 3.9;
  EXPECT_GE(in_doorway, 2);
}

TEST(Navigator, TheIterationLimitEndsARunThatCannotFinish) {
  Scenario sc = load_scenario(path_of("scenarios/paper_lab.yaml"));
  sc.navigator.max_iterations = 1;
  sc.navigator.subgoal.max_distance_m = 0.5;
  const Outcome o = navigate(sc, 1);
  EXPECT_FALSE(o.rec.reached);
  EXPECT_EQ(o.rec.reason, "iteration limit of 1 reached");
}

TEST(Navigator, DeadReckoningNeverScans) {
  Scenario sc = load_scenario(path_of("scenarios/paper_lab.yaml"));
  sc.navigator.strategy = nav::NavigatorDef::Strategy::DeadReckoning;
  const Outcome o = navigate(sc, 1);
  for (const auto& it : o.rec.iterations) EXPECT_FALSE(it.scanned);
  EXPECT_EQ(o.rec.precise + o.rec.relaxed + o.rec.failed, 0);
  // It believes it arrived; the truth is off by the accumulated odometry
  // error, which the belief does not know of (seed 1: 7.9 in off, believing
  // 0.35 in).
  EXPECT_TRUE(o.rec.reached) << o.rec.reason;
  const double truly = norm(o.truth.position() - sc.robot.goal);
  EXPECT_GT(truly, 0.05);
  EXPECT_GT(truly, 5.0 * norm(o.rec.final_belief.pose().position() - sc.robot.goal));
}

}  // namespace
}  // namespace sectornav::nav
