// `sectornav scan` and `sectornav drive`: the simulated AmigoBot from the
// command line.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>

#include "commands.hpp"
#include "sectornav/core/scenario.hpp"
#include "sectornav/robot/motion.hpp"
#include "sectornav/robot/scan.hpp"
#include "sectornav/sim/sim_robot.hpp"

namespace sectornav::tools {

using nlohmann::json;
using robot::EchoSource;

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

const char* source_name(EchoSource s) {
  switch (s) {
    case EchoSource::Wall:
      return "wall";
    case EchoSource::Corner:
      return "corner";
    case EchoSource::UnknownObstacle:
      return "unknown_obstacle";
    case EchoSource::Ghost:
      return "ghost";
    case EchoSource::None:
      return "none";
  }
  return "none";
}

// Switches off every random part of the simulation (the systematic errors stay).
void silence(Scenario& sc) {
  sc.sonar.range_noise_m = 0.0;
  sc.sonar.range_noise_fraction = 0.0;
  sc.sonar.dropout_probability = 0.0;
  sc.slip.slip_noise = 0.0;
}

Scenario load_for_sim(const std::string& path, bool no_noise, std::optional<std::uint64_t> seed) {
  Scenario sc = load_scenario(path);
  if (no_noise) silence(sc);
  if (seed) sc.sim.seed = *seed;
  return sc;
}

std::string fmt(double v, int precision = 3) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*f", precision, v);
  return buf;
}

// Distance from p to the nearest unknown obstacle.
double unknown_clearance(const WorldDef& world, Vec2 p) {
  double d = 1e300;
  for (const UnknownObstacle& u : world.unknown_obstacles)
    d = std::min(d, u.shape == UnknownObstacle::Shape::Circle
                        ? norm(p - u.center) - u.radius_m
                        : (inside_ring(u.polygon, p) ? 0.0 : distance_to_ring(u.polygon, p)));
  return d;
}

}  // namespace

int run_scan(const ScanOptions& o) {
  const Scenario sc = load_for_sim(o.scenario, o.no_noise, o.seed);
  if (o.pose.size() != 3) throw UsageError("--pose needs X,Y,HEADING");
  if (o.steps < 0) throw UsageError("--steps must be 0 (continuous) or positive");
  const double u = sc.unit_m();
  const Pose2 pose{o.pose[0] * u, o.pose[1] * u, wrap_angle(o.pose[2] * kDeg)};
  if (!sc.map.in_free_space(pose.position()))
    throw UsageError("--pose " + fmt(o.pose[0], 2) + "," + fmt(o.pose[1], 2) +
                     " lies outside the free space of " + sc.source);
  sim::SimRobot robot(sc);
  if (robot.world().collides(pose))
    throw UsageError("--pose: the robot's footprint there overlaps a wall or an obstacle of " +
                     sc.source);
  robot.place(pose);
  robot::ScanDef def;
  def.steps = o.steps;
  const robot::Scan scan = robot::scan(robot, def);

  json readings = json::array();
  std::ostringstream text;
  text << "scan of " << sc.name << " from " << fmt(o.pose[0], 2) << ", " << fmt(o.pose[1], 2)
       << " (" << unit_name(sc.units) << "), heading " << fmt(o.pose[2], 1) << " deg, seed "
       << sc.sim.seed << ": " << scan.readings.size() << " readings\n";
  text << "sonar  bearing_deg  range_" << unit_name(sc.units) << "  source\n";
  int echoes = 0;
  for (const robot::ScanReading& r : scan.readings) {
    const robot::EchoTruth truth = r.reading.truth.value_or(robot::EchoTruth{});
    json source = {{"kind", source_name(truth.source)}, {"id", nullptr}};
    if (truth.feature_id >= 0) source["id"] = truth.feature_id;
    json item = {{"sonar", r.reading.sonar},
                 {"bearing", r.bearing_rad},
                 {"range", nullptr},
                 {"source", source}};
    std::string range_text = "-";
    if (r.reading.range_m) {
      item["range"] = *r.reading.range_m;
      range_text = fmt(*r.reading.range_m / u, 2);
      ++echoes;
    }
    readings.push_back(item);
    text << "  " << r.reading.sonar << "    " << fmt(r.bearing_rad / kDeg, 1) << "    "
         << range_text << "    " << source_name(truth.source);
    if (truth.feature_id >= 0) text << " " << truth.feature_id;
    text << "\n";
  }
  text << echoes << " echoes; simulated time " << fmt(robot.time_s(), 2) << " s\n";
  if (!scan.complete) text << "scan incomplete: " << scan.problem << "\n";
  (o.json == "-" ? std::cerr : std::cout) << text.str();
  if (!o.json.empty()) {
    const json out = {{"pose", {pose.x_m, pose.y_m, pose.heading_rad}},
                      {"seed", sc.sim.seed},
                      {"complete", scan.complete},
                      {"readings", readings}};
    write_text(o.json, out.dump(1) + "\n");
  }
  return scan.complete ? 0 : 1;
}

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
  sim::SimRobot robot(sc);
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
          throw UsageError("--square " + fmt(o.square, 2) + ": the " +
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
  text << "square drive in " << sc.name << ": side " << fmt(o.square, 2) << " "
       << unit_name(sc.units) << ", " << o.laps << " lap(s), seed " << sc.sim.seed << "\n";
  bool ok = true;
  for (const int turn : turns) {
    robot.place(start);
    const double t0 = robot.time_s();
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
    const Pose2 truth = robot.true_pose();
    const Vec2 err = truth.position() - odom.position();
    const double herr = wrap_angle(truth.heading_rad - odom.heading_rad);
    const char* name = turn > 0 ? "ccw" : "cw";
    text << "  " << name << ": odometry ends at " << fmt(odom.x_m / u, 2) << ", "
         << fmt(odom.y_m / u, 2) << "; true end " << fmt(truth.x_m / u, 2) << ", "
         << fmt(truth.y_m / u, 2) << "; error " << fmt(norm(err) / u, 2) << " "
         << unit_name(sc.units) << ", heading " << fmt(herr / kDeg, 2) << " deg";
    if (!problem.empty()) text << " (" << problem << ")";
    text << "\n";
    ok = ok && problem.empty();
    runs.push_back({{"direction", name},
                    {"odometry_end", {odom.x_m, odom.y_m, odom.heading_rad}},
                    {"true_end", {truth.x_m, truth.y_m, truth.heading_rad}},
                    {"error", {err.x, err.y}},
                    {"error_m", norm(err)},
                    {"heading_error_rad", herr},
                    {"completed", problem.empty()},
                    {"problem", problem},
                    {"sim_time_s", robot.time_s() - t0}});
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

}  // namespace sectornav::tools
