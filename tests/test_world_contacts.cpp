// Contacts counted from the physics at every step (known walls, unknown
// obstacles, movers that run into the robot), and the movers themselves:
// their motion along the path against hand-worked positions, their bodies in
// the physics and their outlines heard by the sonar.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "scenario/scenario.hpp"
#include "sectornav/sim/sim_robot.hpp"

namespace sectornav::sim {
namespace {

// A 20 m hall; `extra` adds sections.
Scenario hall(const std::string& extra = "") {
  return parse_scenario(R"(units: m
map: {boundary: [[0,0],[20,0],[20,6],[0,6]]}
robot: {start: [2, 3, 0], goal: [18, 3]}
sonar: {min_range: 0.1, max_range: 3, max_incidence: 15}
slip: {slip_noise: 0}
)" + extra,
                        "hall.yaml");
}

// Drives forward at `speed` for `seconds`, then stops and waits a second.
void push(SimRobot& r, double speed, double seconds) {
  r.command_velocity(speed, 0.0);
  r.wait_until(r.now() + seconds);
  r.stop();
  r.wait_until(r.now() + 1.0);
}

TEST(Contacts, NoneInFreeSpace) {
  SimRobot r(sim_robot_def(hall()));
  push(r, 0.3, 5.0);
  const Contacts& c = r.world().contacts();
  EXPECT_EQ(c.known.count + c.unknown.count + c.mover.count, 0);
  EXPECT_EQ(c.known.duration_s, 0.0);
}

// Into the far wall: one contact with a known wall, that lasts from the
// moment the front reaches the wall (165 mm ahead of the axle, 1.835 m from
// x = 18 at 0.3 m/s plus the ramp) for as long as the robot pushes and then
// rests against it.
TEST(Contacts, AKnownWallIsOneContactForAsLongAsTheRobotPushes) {
  SimRobot r(sim_robot_def(hall()));
  r.place({18.0, 3.0, 0.0});
  push(r, 0.3, 10.0);
  const Contacts& c = r.world().contacts();
  EXPECT_EQ(c.known.count, 1);
  EXPECT_EQ(c.unknown.count, 0);
  // Contact from about 1.835 / 0.3 = 6.1 s (plus the start ramp) to 10 s,
  // and the second of rest against the wall: 4.4 to 4.9 s.
  EXPECT_GT(c.known.duration_s, 4.4);
  EXPECT_LT(c.known.duration_s, 4.9);
  EXPECT_LT(c.known.max_penetration_m, 0.01);  // Box2D keeps bodies apart
}

TEST(Contacts, AnUnknownObstacleIsCountedApartFromTheWalls) {
  SimRobot r(sim_robot_def(
      hall("world: {unknown_obstacles: [{circle: {center: [4, 3], radius: 0.2}}]}\n")));
  push(r, 0.3, 8.0);
  const Contacts& c = r.world().contacts();
  EXPECT_EQ(c.known.count, 0);
  EXPECT_EQ(c.unknown.count, 1);
  EXPECT_GT(c.unknown.duration_s, 1.0);
  // Backing off and driving in again is a second contact.
  r.command_velocity(-0.2, 0.0);
  r.wait_until(r.now() + 2.0);
  push(r, 0.3, 3.0);
  EXPECT_EQ(r.world().contacts().unknown.count, 2);
}

// A mover that walks into the robot standing still is the mover's contact,
// not the navigator's; the robot that drives into a mover standing still is
// the navigator's (unknown).
TEST(Contacts, AMoverThatRunsIntoTheRobotIsTheMoversContact) {
  SimRobot r(sim_robot_def(
      hall("world: {movers: [{circle: {radius: 0.25}, path: [[8, 3], [1.5, 3]], speed: 0.5}]}\n")));
  r.wait_until(14.0);
  const Contacts& c = r.world().contacts();
  EXPECT_GE(c.mover.count, 1);
  EXPECT_EQ(c.unknown.count, 0);
  EXPECT_EQ(c.known.count, 0);
  // It pushed the robot back: the truth moved, the wheels did not turn.
  EXPECT_LT(r.true_pose().x_m, 2.0);

  SimRobot s(sim_robot_def(
      hall("world: {movers: [{circle: {radius: 0.25}, path: [[4, 3]], speed: 0}]}\n")));
  push(s, 0.3, 8.0);
  EXPECT_EQ(s.world().contacts().unknown.count, 1);
  EXPECT_EQ(s.world().contacts().mover.count, 0);
}

// A mover that shoves the robot into a wall: the wall contact is the mover's
// doing too, not a contact of the navigator with a known wall.
TEST(Contacts, AWallAMoverPushedTheRobotIntoIsTheMoversContact) {
  SimRobot r(sim_robot_def(
      hall("world: {movers: [{circle: {radius: 0.25}, path: [[8, 3], [0.5, 3]], speed: 0.5}]}\n")));
  r.wait_until(20.0);
  const Contacts& c = r.world().contacts();
  EXPECT_LT(r.true_pose().x_m, 0.5);  // shoved against the wall at x = 0
  EXPECT_EQ(c.known.count, 0);
  EXPECT_GE(c.mover.count, 2);  // the mover, then the wall
  ASSERT_GE(c.events.size(), 2u);
  EXPECT_EQ(c.events.back().with, ContactEvent::With::Mover);
}

// Positions along the path, worked by hand: 4 m out, 3 m up; at 1 m/s.
TEST(Movers, FollowTheirPathBackAndForthOrStopAtTheEnd) {
  sim::Mover m;
  m.path = {{0, 0}, {4, 0}, {4, 3}};
  m.speed_mps = 1.0;
  auto near = [](Vec2 a, Vec2 b) { return norm(a - b) < 1e-12; };
  EXPECT_TRUE(near(m.position_at(0.0), {0, 0}));
  EXPECT_TRUE(near(m.position_at(2.5), {2.5, 0}));
  EXPECT_TRUE(near(m.position_at(5.0), {4, 1}));
  EXPECT_TRUE(near(m.position_at(9.0), {4, 3}));  // stopped at the end
  m.loop = true;
  EXPECT_TRUE(near(m.position_at(9.0), {4, 1}));   // 7 out, 2 back
  EXPECT_TRUE(near(m.position_at(14.0), {0, 0}));  // back at the start
  EXPECT_TRUE(near(m.position_at(16.5), {2.5, 0}));
  m.polygon = {{-0.2, -0.1}, {0.2, -0.1}, {0.2, 0.1}, {-0.2, 0.1}};
  EXPECT_TRUE(near(m.polygon_at(2.5)[2], {2.7, 0.1}));
}

// The sonar hears a mover where it is now: a transducer facing along the
// hall hears the front of the mover's box, which comes nearer as it walks in.
TEST(Movers, TheSonarHearsThemWhereTheyAre) {
  SimRobot r(sim_robot_def(
      hall("world: {movers: [{polygon: [[-0.2,-0.3],[0.2,-0.3],[0.2,0.3],[-0.2,0.3]], "
           "path: [[5, 3], [3.5, 3]], speed: 0.3}]}\n")));
  // A ray along the hall from (3, 3) meets the box's front face at x = 4.8.
  const auto hit = r.world().scene().cast({3, 3}, {1, 0}, 10.0);
  ASSERT_TRUE(hit.has_value());
  EXPECT_NEAR(hit->distance_m, 1.8, 1e-9);
  EXPECT_EQ(hit->source, EchoSource::UnknownObstacle);
  // The transducer nearest the front: its echo is the face's distance along
  // the fan ray nearest the face's normal, between the perpendicular
  // distance and that over the cosine of the transducer's heading.
  int ahead = 0;
  const auto& sonars = r.description().sonars;
  for (std::size_t i = 0; i < sonars.size(); ++i)
    if (std::abs(sonars[i].heading_rad) < std::abs(sonars[ahead].heading_rad))
      ahead = static_cast<int>(i);
  auto expect_face_at = [&](double face_x) {
    const Pose2 mount = robot::compose(r.true_pose(), sonars[ahead]);
    const Echo e = r.world().fire(ahead, true);
    ASSERT_TRUE(e.range_m.has_value());
    EXPECT_EQ(e.truth.source, EchoSource::UnknownObstacle);
    EXPECT_GE(*e.range_m, face_x - mount.x_m - 1e-3);  // the pose is single precision
    EXPECT_LE(*e.range_m, (face_x - mount.x_m) / std::cos(sonars[ahead].heading_rad) + 1e-3);
  };
  expect_face_at(4.8);
  r.wait_until(3.0);  // 0.9 m nearer
  expect_face_at(3.9);
  EXPECT_NEAR(r.world().scene().cast({3, 3}, {1, 0}, 10.0)->distance_m, 0.9, 1e-3);
}

}  // namespace
}  // namespace sectornav::sim
