// The scenario loader: unit conversion, defaults, and every rejection with
// its file:line:column.

#include <gtest/gtest.h>

#include <numbers>
#include <string>

#include "scenario/scenario.hpp"

namespace sectornav {
namespace {

const char* kValid = R"(name: room
units: cm
map:
  boundary: [[0,0],[400,0],[400,300],[0,300]]
  obstacles:
    - [[100,100],[150,100],[150,150],[100,150]]
world:
  unknown_obstacles:
    - circle: {center: [300, 200], radius: 10}
    - polygon: [[50,200],[70,200],[70,220]]
robot:
  start: [20, 20, 90]
  goal: [350, 250]
sonar:
  min_range: 10
  max_range: 250
  max_incidence: 15
)";

// Replaces the first occurrence of `from` in the valid scenario by `to`.
std::string with(const std::string& from, const std::string& to) {
  std::string s = kValid;
  const auto at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return s.replace(at, from.size(), to);
}

void expect_error(const std::string& text, int line, int column, const std::string& words) {
  try {
    parse_scenario(text, "t.yaml");
    FAIL() << "accepted; expected: " << words;
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.file(), "t.yaml");
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_EQ(e.column(), column) << e.what();
    EXPECT_NE(e.message().find(words), std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.what()).rfind("t.yaml:" + std::to_string(line) + ":", 0), 0u);
  }
}

TEST(Loader, ConvertsUnitsAndAngles) {
  const Scenario sc = parse_scenario(kValid, "t.yaml");
  EXPECT_EQ(sc.name, "room");
  EXPECT_EQ(sc.units, LengthUnit::Centimetre);
  EXPECT_DOUBLE_EQ(sc.map.boundary()[1].x, 4.0);
  EXPECT_DOUBLE_EQ(sc.sonar.min_range_m, 0.1);
  EXPECT_DOUBLE_EQ(sc.sonar.max_range_m, 2.5);
  EXPECT_DOUBLE_EQ(sc.sonar.max_incidence_rad, 15.0 * std::numbers::pi / 180.0);
  EXPECT_DOUBLE_EQ(sc.robot.start.heading_rad, std::numbers::pi / 2.0);
  EXPECT_DOUBLE_EQ(sc.robot.goal.x, 3.5);
  EXPECT_FALSE(sc.robot.goal_heading_rad.has_value());
  EXPECT_EQ(sc.robot.model, "amigobot");
  ASSERT_EQ(sc.world.unknown_obstacles.size(), 2u);
  EXPECT_DOUBLE_EQ(sc.world.unknown_obstacles[0].radius_m, 0.1);
  EXPECT_EQ(sc.map.obstacle_count(), 1u);
  EXPECT_NEAR(sc.map.free_area(), 4.0 * 3.0 - 0.5 * 0.5, 1e-12);
}

TEST(Loader, EveryUnit) {
  const std::pair<const char*, double> units[] = {
      {"m", 1.0}, {"cm", 0.01}, {"mm", 0.001}, {"inch", 0.0254}, {"ft", 0.3048}};
  for (const auto& [name, scale] : units) {
    const Scenario sc = parse_scenario(with("units: cm", std::string("units: ") + name), "t.yaml");
    EXPECT_DOUBLE_EQ(sc.map.boundary()[1].x, 400 * scale) << name;
  }
}

TEST(Loader, DefaultsAndOrientation) {
  const std::string text = R"(units: m
map:
  boundary: [[0,0],[0,3],[4,3],[4,0]]
  obstacles: [[[1,1],[2,1],[2,2],[1,2]]]
robot: {start: [0.5, 0.5, 0], goal: [3, 2, 45]}
sonar: {min_range: 0.1, max_range: 2, max_incidence: 20}
)";
  const Scenario sc = parse_scenario(text, "dir/lab_one.yaml");
  EXPECT_EQ(sc.name, "lab_one");                    // name defaults to the file stem
  EXPECT_GT(signed_area(sc.map.boundary()), 0.0);   // stored counter-clockwise
  EXPECT_LT(signed_area(sc.map.obstacle(0)), 0.0);  // stored clockwise
  ASSERT_TRUE(sc.robot.goal_heading_rad.has_value());
  EXPECT_DOUBLE_EQ(*sc.robot.goal_heading_rad, std::numbers::pi / 4.0);
}

TEST(LoaderErrors, MalformedYaml) {
  expect_error("units: m\nmap: [1, 2\n", 3, 1, "malformed YAML");
}
TEST(LoaderErrors, MissingRequiredKey) {
  expect_error(with("  max_range: 250\n", ""), 15, 3, "missing required key 'max_range' in sonar");
  expect_error(with("units: cm\n", ""), 1, 1, "missing required key 'units'");
}
TEST(LoaderErrors, UnknownKey) {
  expect_error(with("  max_incidence: 15", "  max_incidence: 15\n  beam_widht: 3"), 18, 3,
               "unknown key 'beam_widht' in sonar");
  expect_error(with("name: room", "name: room\nrobto: {}"), 2, 1, "unknown key 'robto'");
}
TEST(LoaderErrors, WrongType) {
  expect_error(with("max_range: 250", "max_range: far"), 16, 14,
               "sonar.max_range must be a number");
  expect_error(with("start: [20, 20, 90]", "start: [20, 20]"), 12, 10, "must have 3 numbers");
  expect_error(with("boundary: [[0,0],[400,0],[400,300],[0,300]]", "boundary: 7"), 4, 13,
               "must be a list");
}
TEST(Loader, TheLocalControllerIsVfhUnlessSwitchedOff) {
  EXPECT_TRUE(parse_scenario(kValid, "t.yaml").navigator.local_controller);
  const std::string off = std::string(kValid) + "navigator:\n  local_controller: none\n";
  EXPECT_FALSE(parse_scenario(off, "t.yaml").navigator.local_controller);
  expect_error(std::string(kValid) + "navigator:\n  local_controller: dwa\n", 19, 21,
               "unknown navigator.local_controller 'dwa' (expected vfh or none)");
}
TEST(Loader, TrafficIsAvoidedUnlessIgnored) {
  EXPECT_TRUE(parse_scenario(kValid, "t.yaml").navigator.avoid_traffic);
  EXPECT_FALSE(parse_scenario(std::string(kValid) + "navigator:\n  traffic: ignore\n", "t.yaml")
                   .navigator.avoid_traffic);
  expect_error(std::string(kValid) + "navigator:\n  traffic: dodge\n", 19, 12,
               "unknown navigator.traffic 'dodge' (expected avoid or ignore)");
}
TEST(LoaderErrors, FewerThanThreeVertices) {
  expect_error(with("[[0,0],[400,0],[400,300],[0,300]]", "[[0,0],[400,0]]"), 4, 13,
               "at least 3 vertices");
}
TEST(LoaderErrors, RepeatedVertex) {
  expect_error(
      with("[[0,0],[400,0],[400,300],[0,300]]", "[[0,0],[400,0],[400,300],[400,0],[0,300]]"), 4, 38,
      "repeats vertex 1");
}
TEST(LoaderErrors, CollinearVertex) {
  expect_error(
      with("[[0,0],[400,0],[400,300],[0,300]]", "[[0,0],[200,0],[400,0],[400,300],[0,300]]"), 4, 20,
      "collinear");
}
TEST(LoaderErrors, SelfIntersecting) {
  expect_error(with("[[0,0],[400,0],[400,300],[0,300]]", "[[0,0],[400,300],[400,0],[0,300]]"), 4,
               14, "intersects itself");
}
TEST(LoaderErrors, ObstacleOutsideBoundary) {
  expect_error(with("[[100,100],[150,100],[150,150],[100,150]]",
                    "[[500,100],[550,100],[550,150],[500,150]]"),
               6, 8, "outside the boundary");
}
TEST(LoaderErrors, ObstacleTouchingBoundary) {
  expect_error(
      with("[[100,100],[150,100],[150,150],[100,150]]", "[[0,100],[150,100],[150,150],[0,150]]"), 6,
      7, "touches or crosses the boundary");
}
TEST(LoaderErrors, ObstaclesOverlapping) {
  expect_error(with("    - [[100,100],[150,100],[150,150],[100,150]]",
                    "    - [[100,100],[150,100],[150,150],[100,150]]\n"
                    "    - [[140,140],[200,140],[200,200],[140,200]]"),
               7, 7, "overlaps obstacle 0");
  // One obstacle strictly inside another overlaps it too.
  expect_error(with("    - [[100,100],[150,100],[150,150],[100,150]]",
                    "    - [[100,100],[150,100],[150,150],[100,150]]\n"
                    "    - [[110,110],[120,110],[120,120],[110,120]]"),
               7, 7, "overlaps obstacle 0");
}
TEST(LoaderErrors, StartOrGoalOutsideFreeSpace) {
  expect_error(with("start: [20, 20, 90]", "start: [120, 120, 90]"), 12, 10,
               "robot.start lies outside free space");
  expect_error(with("goal: [350, 250]", "goal: [450, 250]"), 13, 9, "robot.goal lies outside");
}
TEST(LoaderErrors, MinRangeNotBelowMaxRange) {
  expect_error(with("min_range: 10", "min_range: 250"), 15, 14, "smaller than sonar.max_range");
}
TEST(LoaderErrors, NonPositiveRanges) {
  expect_error(with("min_range: 10", "min_range: 0"), 15, 14, "min_range must be positive");
  expect_error(with("min_range: 10", "min_range: -5"), 15, 14, "min_range must be positive");
  expect_error(with("max_range: 250", "max_range: -1"), 16, 14, "max_range must be positive");
}
TEST(LoaderErrors, IncidenceOutsideOpenRange) {
  for (const char* v : {"0", "90", "-3", "120"})
    expect_error(with("max_incidence: 15", std::string("max_incidence: ") + v), 17, 18,
                 "strictly between 0 and 90");
}
TEST(LoaderErrors, UnknownUnit) {
  expect_error(with("units: cm", "units: furlong"), 2, 8, "unknown unit 'furlong'");
}
TEST(LoaderErrors, UnknownObstacleShapes) {
  expect_error(with("radius: 10", "radius: 0"), 9, 44, "radius must be positive");
  expect_error(with("center: [300, 200]", "center: [900, 200]"), 9, 15, "inside the boundary");
}
TEST(LoaderErrors, MissingFile) {
  try {
    load_scenario("no/such/file.yaml");
    FAIL() << "a missing file was accepted";
  } catch (const ScenarioError& e) {
    EXPECT_STREQ(e.what(),
                 "no/such/file.yaml: cannot open the scenario file: No such file or directory");
  }
}
TEST(LoaderErrors, DirectoryIsNoScenario) {
  try {
    load_scenario(".");
    FAIL() << "a directory was accepted";
  } catch (const ScenarioError& e) {
    EXPECT_STREQ(e.what(), ".: is a directory, not a scenario file");
  }
}
// Every number is finite and within its key's range, wherever it is read:
// YAML's .inf and .nan parse as doubles, and 1e308 is finite but no length.
TEST(LoaderErrors, NonFiniteAndHugeNumbers) {
  for (const char* v : {".inf", "-.inf", ".nan", ".NaN"}) {
    const std::string value = v;
    expect_error(with("max_range: 250", "max_range: " + value), 16, 14,
                 "sonar.max_range must be a finite number, got '" + value + "'");
    expect_error(with("[400,0]", "[400," + value + "]"), 4, 25, "must be a finite number");
    expect_error(with("goal: [350, 250]", "goal: [350, " + value + "]"), 13, 15,
                 "robot.goal [x, y (, heading)] must be a finite number");
    expect_error(with("radius: 10", "radius: " + value), 9, 44, "must be a finite number");
  }
  expect_error(with("[400,0]", "[400,1e308]"), 4, 25, "beyond the 10 km a scenario may span");
  expect_error(with("[400,0]", "[2e6,0]"), 4, 21, "beyond the 10 km");
  expect_error(with("max_range: 250", "max_range: 1e9"), 16, 14, "beyond the 10 km");
  expect_error(std::string(kValid) + "sim: {seed: .inf}\n", 18, 13, "must be a finite number");
  expect_error(std::string(kValid) + "localizer: {alpha1: 1e300}\n", 18, 21,
               "must be zero or positive (at most 1e6), got 1e300");
}

// The simulator's sections: units, degrees and defaults.
TEST(Loader, SimulatorSections) {
  const Scenario d = parse_scenario(kValid, "room.yaml");
  EXPECT_DOUBLE_EQ(d.slip.friction, sim::SlipDef{}.friction);
  EXPECT_EQ(d.sim.seed, 1u);
  EXPECT_DOUBLE_EQ(d.sim.time_step_s, 0.01);
  EXPECT_EQ(d.sonar.fan_rays, 9);
  EXPECT_NEAR(d.sonar.beam_half_angle_rad, 15 * std::numbers::pi / 180, 1e-12);
  const Scenario sc = parse_scenario(std::string(kValid) + R"(  beam_half_angle: 10
  fan_rays: 5
  firing_rate: 20
  firing_order: [7, 0, 1]
  range_noise: 2
  range_noise_fraction: 0.02
  dropout: 0.1
  max_bounces: 3
  echo_resolution: 4
slip:
  friction: 0.5
  floor_patches:
    - {polygon: [[200,0],[300,0],[300,100],[200,100]], friction: 0.1}
  wheel_diameter_ratio: 1.01
  wheelbase_ratio: 0.98
  slip_noise: 0.002
  payload_offset: [2, -1]
sim: {seed: 42, time_step: 0.005}
)",
                                     "room.yaml");
  EXPECT_NEAR(sc.sonar.beam_half_angle_rad, 10 * std::numbers::pi / 180, 1e-12);
  EXPECT_EQ(sc.sonar.fan_rays, 5);
  EXPECT_DOUBLE_EQ(sc.sonar.firing_rate_hz, 20);
  EXPECT_EQ(sc.sonar.firing_order, (std::vector<int>{7, 0, 1}));
  EXPECT_DOUBLE_EQ(sc.sonar.range_noise_m, 0.02);  // centimetres
  EXPECT_DOUBLE_EQ(sc.sonar.echo_resolution_m, 0.04);
  EXPECT_EQ(sc.sonar.max_bounces, 3);
  EXPECT_DOUBLE_EQ(sc.slip.friction, 0.5);
  ASSERT_EQ(sc.slip.floor_patches.size(), 1u);
  EXPECT_DOUBLE_EQ(sc.slip.floor_patches[0].polygon[2].x, 3.0);
  EXPECT_DOUBLE_EQ(sc.slip.floor_patches[0].friction, 0.1);
  EXPECT_DOUBLE_EQ(sc.slip.wheel_diameter_ratio, 1.01);
  EXPECT_DOUBLE_EQ(sc.slip.wheelbase_ratio, 0.98);
  EXPECT_DOUBLE_EQ(sc.slip.payload_offset.x, 0.02);
  EXPECT_DOUBLE_EQ(sc.slip.payload_offset.y, -0.01);
  EXPECT_EQ(sc.sim.seed, 42u);
  EXPECT_DOUBLE_EQ(sc.sim.time_step_s, 0.005);
}

// alpha2 is per squared length and alpha4 a squared length: both follow the
// file's unit (here centimetres).
TEST(Loader, LocalizerSection) {
  const Scenario d = parse_scenario(kValid, "room.yaml");
  EXPECT_DOUBLE_EQ(d.localizer.k, 3.0);
  const Scenario sc = parse_scenario(
      std::string(kValid) +
          "localizer: {alpha1: 0.01, alpha2: 2, alpha3: 0.03, alpha4: 1, sigma_k: 2}\n",
      "room.yaml");
  EXPECT_DOUBLE_EQ(sc.motion.alpha1, 0.01);
  EXPECT_NEAR(sc.motion.alpha2, 2.0 / (0.01 * 0.01), 1e-9);
  EXPECT_DOUBLE_EQ(sc.motion.alpha3, 0.03);
  EXPECT_NEAR(sc.motion.alpha4, 1.0 * 0.01 * 0.01, 1e-15);
  EXPECT_DOUBLE_EQ(sc.localizer.k, 2.0);
  expect_error(std::string(kValid) + "localizer: {sigma_k: 0}\n", 18, 22,
               "positive number of sigmas");
  expect_error(std::string(kValid) + "localizer: {alpha5: 1}\n", 18, 13, "unknown key 'alpha5'");
  EXPECT_EQ(d.localizer.method, "sectors");
  EXPECT_EQ(parse_scenario(std::string(kValid) + "localizer: {method: mcl-field}\n", "room.yaml")
                .localizer.method,
            "mcl-field");
  expect_error(std::string(kValid) + "localizer: {method: magic}\n", 18, 21,
               "unknown localizer.method 'magic' (expected sectors, ekf, mcl, mcl-raycast, "
               "mcl-field)");
}

TEST(Loader, RobotSubtype) {
  EXPECT_EQ(parse_scenario(kValid, "room.yaml").robot.subtype, "");
  EXPECT_EQ(
      parse_scenario(with("  start:", "  subtype: amigo-sh\n  start:"), "room.yaml").robot.subtype,
      "amigo-sh");
  expect_error(with("  start:", "  subtype: p3dx\n  start:"), 12, 12,
               "unknown robot subtype 'p3dx'");
}

TEST(LoaderErrors, SimulatorSections) {
  const std::string v = kValid;
  expect_error(v + "  fan_rays: 0\n", 18, 13, "sonar.fan_rays must be a whole number from 1");
  expect_error(v + "  beam_half_angle: 90\n", 18, 20, "strictly between 0 and 90");
  expect_error(v + "  dropout: 1.5\n", 18, 12, "a probability in [0, 1]");
  expect_error(v + "  firing_order: [0, 3, 0]\n", 18, 24, "names transducer 0 twice");
  expect_error(v + "  firing_order: [9]\n", 18, 18, "transducer indices 0 to 7");
  expect_error(v + "slip: {friction: 0}\n", 18, 18, "friction coefficient");
  expect_error(v + "slip: {frction: 0.3}\n", 18, 8, "unknown key 'frction' in slip");
  expect_error(v + "slip:\n  floor_patches:\n    - {polygon: [[0,0],[1,0],[1,1]]}\n", 20, 7,
               "missing required key 'friction'");
  expect_error(v + "slip:\n  floor_patches:\n    - {polygon: [[0,0],[1,0]], friction: 1}\n", 20, 17,
               "at least 3");
  expect_error(v + "slip: {wheel_diameter_ratio: 3}\n", 18, 30, "between 0.5 and 2");
  expect_error(v + "slip: {payload_offset: [50, 0]}\n", 18, 24, "within 0.1 m");
  expect_error(v + "sim: {time_step: 0.5}\n", 18, 18, "(0, 0.1] seconds");
  expect_error(v + "sim: {seed: -1}\n", 18, 13, "sim.seed must be a whole number");
}

// Movers in the scenario's units (cm here): shape, path, speed and loop.
TEST(Loader, Movers) {
  const Scenario sc = parse_scenario(with("    - polygon: [[50,200],[70,200],[70,220]]\n",
                                          "    - polygon: [[50,200],[70,200],[70,220]]\n"
                                          "  movers:\n"
                                          "    - circle: {radius: 25}\n"
                                          "      path: [[200, 100], [300, 100]]\n"
                                          "      speed: 50\n"
                                          "      loop: true\n"
                                          "    - polygon: [[-20,-20],[20,-20],[20,20],[-20,20]]\n"
                                          "      path: [[100, 250]]\n"
                                          "      speed: 0\n"),
                                     "t.yaml");
  ASSERT_EQ(sc.world.movers.size(), 2u);
  const sim::Mover& m = sc.world.movers[0];
  EXPECT_EQ(m.shape, sim::UnknownObstacle::Shape::Circle);
  EXPECT_DOUBLE_EQ(m.radius_m, 0.25);
  EXPECT_DOUBLE_EQ(m.speed_mps, 0.5);
  EXPECT_TRUE(m.loop);
  EXPECT_DOUBLE_EQ(m.path[1].x, 3.0);
  EXPECT_DOUBLE_EQ(m.position_at(1.0).x, 2.5);
  EXPECT_FALSE(sc.world.movers[1].loop);
  EXPECT_DOUBLE_EQ(sc.world.movers[1].polygon[2].y, 0.2);
}

TEST(LoaderErrors, Movers) {
  const std::string at = "    - polygon: [[50,200],[70,200],[70,220]]\n";
  auto mover = [&](const std::string& body) { return with(at, at + "  movers:\n" + body); };
  expect_error(mover("    - circle: {radius: 25}\n      speed: 1\n"), 12, 7,
               "missing required key 'path' in world.movers[0]");
  expect_error(mover("    - circle: {radius: 25}\n      path: [[200, 100]]\n      speed: -1\n"), 14,
               14, "world.movers[0].speed must be from 0 to 10");
  expect_error(
      mover("    - circle: {radius: 25}\n      path: [[200, 100]]\n      speed: 1\n      loop: "
            "yes\n"),
      15, 13, "loop must be true or false");
  expect_error(mover("    - polygon: [[10,10],[30,10],[30,30]]\n      path: [[200, 100]]\n      "
                     "speed: 1\n"),
               12, 16, "must contain [0, 0]");
  expect_error(mover("    - circle: {radius: 25}\n      path: [[200, 100], [900, 100]]\n      "
                     "speed: 1\n"),
               13, 26, "world.movers[0].path[1] must lie inside the boundary");
  expect_error(mover("    - circle: {radius: 25}\n      polygon: [[-1,-1],[1,-1],[0,1]]\n      "
                     "path: [[200, 100]]\n      speed: 1\n"),
               12, 7, "exactly one of 'circle' or 'polygon'");
  expect_error(mover("    - circle: {radius: .nan}\n      path: [[200, 100]]\n      speed: 1\n"),
               12, 24, "finite number");
}

// world.kidnap: read in scenario units and degrees; located errors.
TEST(Loader, Kidnap) {
  const std::string at = "    - polygon: [[50,200],[70,200],[70,220]]\n";
  const Scenario sc = parse_scenario(
      with(at, at + "  kidnap:\n    - {at: 20, to: [200, 100, 90]}\n    - {at: 35.5, to: [100, "
                    "250, -180]}\n"),
      "t.yaml");
  ASSERT_EQ(sc.world.kidnaps.size(), 2u);
  EXPECT_DOUBLE_EQ(sc.world.kidnaps[0].at_s, 20.0);
  EXPECT_DOUBLE_EQ(sc.world.kidnaps[0].to.x_m, 2.0);
  EXPECT_NEAR(sc.world.kidnaps[0].to.heading_rad, 1.5707963, 1e-6);
  EXPECT_DOUBLE_EQ(sc.world.kidnaps[1].to.y_m, 2.5);
}

TEST(LoaderErrors, Kidnap) {
  const std::string at = "    - polygon: [[50,200],[70,200],[70,220]]\n";
  auto kidnap = [&](const std::string& body) { return with(at, at + "  kidnap:\n" + body); };
  expect_error(kidnap("    - {at: 20}\n"), 12, 7, "missing required key 'to' in world.kidnap[0]");
  expect_error(kidnap("    - {at: -1, to: [200, 100, 0]}\n"), 12, 12,
               "world.kidnap[0].at must be a robot time >= 0 s");
  expect_error(kidnap("    - {at: 1, to: [900, 100, 0]}\n"), 12, 19,
               "world.kidnap[0].to lies outside free space");
  expect_error(kidnap("    - {at: 5, to: [200, 100, 0]}\n    - {at: 4, to: [200, 100, 0]}\n"), 13,
               12, "must not be earlier than the kidnap before it");
  expect_error(kidnap("    - {at: 5, to: [200, 100, 0], when: 3}\n"), 12, 34, "unknown key 'when'");
  expect_error(kidnap("    {at: 5}\n"), 12, 5, "world.kidnap must be a list");
}

TEST(LoaderErrors, RelocalizeAfter) {
  expect_error(std::string(kValid) + "navigator:\n  relocalize_after: 1.5\n", 19, 21,
               "navigator.relocalize_after must be a whole number from 0 to 1000");
}

TEST(LoaderErrors, LaneWait) {
  EXPECT_DOUBLE_EQ(parse_scenario(std::string(kValid) + "navigator:\n  lane_wait: 0\n", "x.yaml")
                       .navigator.lane_wait_s,
                   0.0);
  EXPECT_DOUBLE_EQ(parse_scenario(kValid, "x.yaml").navigator.lane_wait_s, 15.0);
  expect_error(std::string(kValid) + "navigator:\n  lane_wait: -1\n", 19, 14,
               "navigator.lane_wait must be a time in seconds, 0 to 3600");
}

}  // namespace
}  // namespace sectornav

namespace sectornav {
namespace {

Scenario with_set(std::vector<ScenarioOverride> set) {
  return parse_scenario(kValid, "t.yaml", set);
}

// The message of the ScenarioError that `set` raises ("" if none).
std::string set_error(std::vector<ScenarioOverride> set, const std::string& text = kValid) {
  try {
    parse_scenario(text, "t.yaml", set);
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "";
}

TEST(LoaderOverrides, ReplaceAddAndIndex) {
  // A value the file has, one it lacks (its mapping made), a list entry, a list.
  const Scenario sc = with_set({{"sonar.max_incidence", "20"},
                                {"slip.friction", "0.4"},
                                {"world.unknown_obstacles.0.circle.radius", "25"},
                                {"robot.start", "[30, 40, 0]"}});
  EXPECT_DOUBLE_EQ(sc.sonar.max_incidence_rad, 20.0 * std::numbers::pi / 180.0);
  EXPECT_DOUBLE_EQ(sc.slip.friction, 0.4);
  EXPECT_DOUBLE_EQ(sc.world.unknown_obstacles[0].radius_m, 0.25);
  EXPECT_DOUBLE_EQ(sc.robot.start.x_m, 0.3);
  EXPECT_DOUBLE_EQ(sc.robot.start.heading_rad, 0.0);
  // Everything else as the file says.
  const Scenario plain = parse_scenario(kValid, "t.yaml");
  EXPECT_DOUBLE_EQ(sc.sonar.max_range_m, plain.sonar.max_range_m);
  EXPECT_DOUBLE_EQ(sc.world.unknown_obstacles[1].polygon[0].x,
                   plain.world.unknown_obstacles[1].polygon[0].x);
}

TEST(LoaderOverrides, ABadValueIsNamedByItsOverride) {
  EXPECT_EQ(set_error({{"slip.friction", "abc"}}),
            "t.yaml: --set slip.friction=abc: slip.friction must be a number, got 'abc'");
  EXPECT_EQ(set_error({{"sonar.max_incidence", "95"}}),
            "t.yaml: --set sonar.max_incidence=95: sonar.max_incidence must lie strictly between "
            "0 and 90 degrees");
  // The key the file lacks is the override's too.
  const std::string unknown = set_error({{"slip.fricton", "0.3"}});
  EXPECT_EQ(unknown.rfind("t.yaml: --set slip.fricton=0.3: unknown key 'fricton' in slip", 0), 0u)
      << unknown;
  EXPECT_NE(set_error({{"bogus", "1"}}).find("--set bogus=1: unknown key 'bogus'"),
            std::string::npos);
}

TEST(LoaderOverrides, AProblemElsewhereIsLocatedInTheFileAndNamesTheOverride) {
  // max_range below the file's min_range: the file's min_range (line 15) is
  // at fault, given the override.
  EXPECT_EQ(set_error({{"sonar.max_range", "5"}}),
            "t.yaml:15:14: sonar.min_range must be smaller than sonar.max_range (with --set "
            "sonar.max_range=5)");
}

TEST(LoaderOverrides, PathsThatLeadNowhere) {
  EXPECT_EQ(set_error({{"sonar.max_range.x", "1"}}),
            "t.yaml: --set sonar.max_range.x=1: sonar.max_range is a value, not a mapping with "
            "'x'");
  EXPECT_EQ(set_error({{"world.unknown_obstacles.7.circle.radius", "1"}}),
            "t.yaml: --set world.unknown_obstacles.7.circle.radius=1: world.unknown_obstacles is "
            "a list of 2 entries; '7' is not an index from 0 to 1");
  EXPECT_EQ(set_error({{"slip..friction", "1"}}),
            "t.yaml: --set slip..friction=1: the key must be a dotted path of names such as "
            "slip.friction");
  EXPECT_NE(set_error({{"robot.start", "[1, 2"}}).find("--set robot.start=[1, 2: malformed YAML"),
            std::string::npos);
}

}  // namespace
}  // namespace sectornav
