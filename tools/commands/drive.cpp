// `sectornav drive`: the UMBmark square by odometry.
#include <CLI/CLI.hpp>

#include <memory>

#include <unistd.h>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>
#include <thread>
#include "backends/robots.hpp"
#include "cli/command.hpp"
#include "cli/common.hpp"
#include "scenario/scenario.hpp"
#include "sectornav/arcos/arcos_robot.hpp"
#include "sectornav/robot/motion.hpp"
#include "sectornav/robot/scan.hpp"
#include "sectornav/sim/arcos_server.hpp"
#include "sectornav/sim/sim_robot.hpp"

namespace sectornav::tools {

struct DriveOptions {
  BackendOptions backend;
  std::string scenario;
  double square = 0.0;  // side, scenario unit
  int laps = 1;
  std::string direction = "both";  // cw, ccw or both
  bool no_noise = false;
  std::optional<std::uint64_t> seed;
  std::string json;
};

using nlohmann::json;
using sim::EchoSource;

namespace {

// Distance from p to the nearest unknown obstacle.
double unknown_clearance(const sim::WorldDef& world, Vec2 p) {
  double d = 1e300;
  for (const sim::UnknownObstacle& u : world.unknown_obstacles)
    d = std::min(d, u.shape == sim::UnknownObstacle::Shape::Circle
                        ? norm(p - u.center) - u.radius_m
                        : (inside_ring(u.polygon, p) ? 0.0 : distance_to_ring(u.polygon, p)));
  return d;
}

}  // namespace

int run_drive(const DriveOptions& o) {
  const Scenario sc = load_for_sim(o.scenario, o.no_noise, o.seed);
  const double u = sc.unit_m();
  const double side = o.square * u;
  if (!(side > 0.0)) throw UsageError("--square must be a positive length");
  if (o.laps < 1) throw UsageError("--laps must be at least 1");
  std::vector<int> turns;  // +1 counter-clockwise, -1 clockwise
  if (o.direction == "ccw" || o.direction == "both") turns.push_back(1);
  if (o.direction == "cw" || o.direction == "both") turns.push_back(-1);
  if (turns.empty()) throw UsageError("--direction must be cw, ccw or both");

  const Pose2 start = sc.robot.start;
  const bool hardware = o.backend.backend == "arcos";
  const auto robot_ptr = make_robot(sc, o.backend, start);
  robot::Robot& robot = *robot_ptr;
  auto* sim_robot = dynamic_cast<sim::SimRobot*>(robot_ptr.get());
  const double clearance = robot.description().radius_m + 0.02;
  for (const int turn : turns) {
    // The square must fit in free space with the robot's radius to spare.
    Vec2 p = start.position();
    double h = start.heading_rad;
    for (int k = 0; k < 4; ++k) {
      const Vec2 q = p + Vec2{std::cos(h), std::sin(h)} * side;
      for (int s = 0; s <= 100; ++s) {
        const Vec2 x = p + (q - p) * (s / 100.0);
        if (!sc.map.in_free_space(x) || sc.map.clearance(x) < clearance ||
            unknown_clearance(sc.world, x) < clearance)
          throw UsageError("--square " + fixed(o.square, 2) + ": the " +
                           (turn > 0 ? "counter-clockwise" : "clockwise") +
                           " square from robot.start leaves free space or comes within the "
                           "robot's radius of a wall or an obstacle");
      }
      p = q;
      h += turn * std::numbers::pi / 2;
    }
  }

  json runs = json::array();
  std::ostringstream text;
  text << "square drive in " << sc.name << ": side " << fixed(o.square, 2) << " "
       << unit_name(sc.units) << ", " << o.laps << " lap(s), "
       << (hardware ? "ARCOS robot " + o.backend.connect : "seed " + std::to_string(sc.sim.seed))
       << "\n";
  bool ok = true;
  for (const int turn : turns) {
    if (sim_robot) sim_robot->place(start);
    const Pose2 odom0 = robot.odometry().pose;
    const double t0 = robot.now();
    std::string problem;
    for (int lap = 0; lap < o.laps && problem.empty(); ++lap) {
      for (int k = 0; k < 4 && problem.empty(); ++k) {
        const robot::MotionResult d = robot::drive_straight(robot, side);
        if (!d.ok()) problem = "side " + std::to_string(k + 1) + " " + d.describe();
        const robot::MotionResult r = robot::turn_by(robot, turn * std::numbers::pi / 2);
        if (problem.empty() && !r.ok())
          problem = "turn " + std::to_string(k + 1) + " " + r.describe();
      }
    }
    const Pose2 odom = robot.odometry().pose;
    const char* name = turn > 0 ? "ccw" : "cw";
    text << "  " << name << ": odometry ends at " << fixed(odom.x_m / u, 2) << ", "
         << fixed(odom.y_m / u, 2);
    json run = {{"direction", name},
                {"odometry_start", {odom0.x_m, odom0.y_m, odom0.heading_rad}},
                {"odometry_end", {odom.x_m, odom.y_m, odom.heading_rad}},
                {"completed", problem.empty()},
                {"problem", problem},
                {"sim_time_s", robot.now() - t0}};
    if (sim_robot) {
      const Pose2 truth = sim_robot->true_pose();
      const Vec2 err = truth.position() - odom.position();
      const double herr = wrap_angle(truth.heading_rad - odom.heading_rad);
      text << "; true end " << fixed(truth.x_m / u, 2) << ", " << fixed(truth.y_m / u, 2)
           << "; error " << fixed(norm(err) / u, 2) << " " << unit_name(sc.units) << ", heading "
           << fixed(herr / kDeg, 2) << " deg";
      run["true_end"] = {truth.x_m, truth.y_m, truth.heading_rad};
      run["error"] = {err.x, err.y};
      run["error_m"] = norm(err);
      run["heading_error_rad"] = herr;
    } else {
      text << " (no ground truth on hardware: measure the robot's end position)";
      run["true_end"] = nullptr;
    }
    if (!problem.empty()) text << " (" << problem << ")";
    text << "\n";
    ok = ok && problem.empty();
    if (hardware) {
      run.erase("sim_time_s");
      run["time_s"] = robot.now() - t0;
    }
    runs.push_back(run);
  }
  (o.json == "-" ? std::cerr : std::cout) << text.str();
  if (!o.json.empty()) {
    const json out = {{"scenario", sc.name},
                      {"seed", sc.sim.seed},
                      {"side_m", side},
                      {"laps", o.laps},
                      {"runs", runs}};
    write_text(o.json, out.dump(1) + "\n");
  }
  return ok ? 0 : 1;
}

namespace {

const CommandRegistration kRegistered{
    {3, "drive", "UMBmark-style square drive by odometry; reports the true end-position error",
     [](CLI::App& c) -> Action {
       auto o = std::make_shared<DriveOptions>();
       add_scenario(c, o->scenario);
       c.add_option("--square", o->square, "Side of the square (scenario unit)")->required();
       c.add_option("--laps", o->laps, "Laps per direction")->capture_default_str();
       c.add_option("--direction", o->direction, "cw, ccw or both")->capture_default_str();
       add_no_noise(c, o->no_noise, "No random wheel slip or sonar noise");
       add_seed(c, o->seed, "Override sim.seed");
       add_json(c, o->json, "Write the result as JSON ('-': standard output)");
       add_backend(c, o->backend);
       return [o](const std::vector<std::string>&) { return run_drive(*o); };
     }}};

}  // namespace

}  // namespace sectornav::tools
