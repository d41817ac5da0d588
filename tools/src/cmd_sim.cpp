// `sectornav scan` and `sectornav drive`: the simulated AmigoBot from the
// command line.

#include <unistd.h>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>
#include <thread>

#include "commands.hpp"
#include "scenario/scenario.hpp"
#include "sectornav/arcos/arcos_robot.hpp"
#include "sectornav/robot/motion.hpp"
#include "sectornav/robot/scan.hpp"
#include "sectornav/sim/arcos_server.hpp"
#include "sectornav/sim/sim_robot.hpp"

namespace sectornav::tools {

using nlohmann::json;
using robot::EchoSource;

namespace {}  // namespace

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

namespace {

// Switches off every random part of the simulation (the systematic errors stay).
void silence(Scenario& sc) {
  sc.sonar.range_noise_m = 0.0;
  sc.sonar.range_noise_fraction = 0.0;
  sc.sonar.dropout_probability = 0.0;
  sc.slip.slip_noise = 0.0;
}

}  // namespace

Scenario load_for_sim(const std::string& path, bool no_noise, std::optional<std::uint64_t> seed,
                      const std::vector<std::string>& sets) {
  std::vector<ScenarioOverride> overrides;
  for (const std::string& s : sets) {
    const std::size_t eq = s.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == s.size())
      throw UsageError(
          "--set must be KEY=VALUE (a scenario key path such as slip.friction), got '" + s + "'");
    overrides.push_back({s.substr(0, eq), s.substr(eq + 1)});
  }
  Scenario sc = load_scenario(path, overrides);
  if (no_noise) silence(sc);
  if (seed) sc.sim.seed = *seed;
  return sc;
}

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

// The robot a command drives: the in-process simulator placed at `start`, or
// an ARCOS robot whose odometry starts at `start`.
std::unique_ptr<robot::Robot> make_robot(const Scenario& sc, const BackendOptions& b,
                                         const Pose2& start) {
  if (b.backend == "sim") {
    if (!b.connect.empty()) throw UsageError("--connect needs --backend arcos");
    auto r = std::make_unique<sim::SimRobot>(
        sim_robot_def(sc),
        robot::amigobot(sc.robot.subtype == "amigo-sh" ? robot::AmigoSubtype::AmigoSh
                                                       : robot::AmigoSubtype::Amigo));
    if (r->world().collides(start))
      throw UsageError(
          "the robot's footprint at the start pose overlaps a wall or an obstacle of " + sc.source);
    r->place(start);
    return r;
  }
  if (b.backend != "arcos") throw UsageError("--backend must be sim or arcos");
  if (b.connect.empty())
    throw UsageError("--backend arcos needs --connect tcp:HOST:PORT or serial:DEVICE[:BAUD]");
  robot::Endpoint e;
  try {
    e = robot::parse_endpoint(b.connect);
  } catch (const std::invalid_argument& err) {
    throw UsageError(std::string("--connect ") + err.what());
  }
  robot::ArcosDef def;
  def.initial_pose = start;
  def.interrupt = &interrupted();
  def.baud = e.baud;
  if (b.place_robot) def.place_at = start;
  def.log = [](const std::string& line) { std::cerr << "arcos: " << line << std::endl; };
  // --subtype, else the scenario's robot.subtype, else what the robot reports.
  const std::string subtype = !b.subtype.empty() ? b.subtype : sc.robot.subtype;
  if (!subtype.empty()) {
    def.subtype = robot::arcos::parse_subtype(subtype);
    if (!def.subtype) throw UsageError("--subtype must be amigo or amigo-sh");
  }
  return std::make_unique<robot::ArcosRobot>(e, def);
}

namespace {
bool progress_open = false;  // a progress line is on the terminal
}  // namespace

std::function<void(int, int)> scan_progress(robot::Robot& robot) {
  // On a terminal one line redrawn in place; otherwise a line every ten stops.
  const bool tty = isatty(fileno(stderr)) != 0;
  auto* arcos = dynamic_cast<robot::ArcosRobot*>(&robot);
  return [tty, arcos, &robot](int k, int n) {
    if (!tty && k % 10 != 0 && k != n) return;
    std::ostringstream line;
    line << "scan: stop " << k << " of " << n << " at " << fixed(robot.now(), 1) << " s";
    if (arcos) {
      const robot::ArcosStats st = arcos->stats();
      line << "; link: " << st.sips << " SIPs (" << st.late_sips << " late), "
           << st.reader.bad_checksum + st.reader.bad_length << " corrupted, " << st.bad_sips
           << " undecodable";
    }
    if (tty) {
      std::cerr << "\r" << line.str() << "\033[K" << std::flush;
      progress_open = true;
    } else {
      std::cerr << line.str() << std::endl;
    }
  };
}

void end_progress() {
  if (progress_open) std::cerr << std::endl;
  progress_open = false;
}

std::atomic<bool>& interrupted() {
  static std::atomic<bool> flag{false};
  return flag;
}

int run_scan(const ScanOptions& o) {
  const Scenario sc = load_for_sim(o.scenario, o.no_noise, o.seed);
  const bool hardware = o.backend.backend == "arcos";
  if (o.pose.empty() && !hardware) throw UsageError("--pose X,Y,HEADING is required");
  if (!o.pose.empty() && o.pose.size() != 3) throw UsageError("--pose needs X,Y,HEADING");
  if (o.steps < 0) throw UsageError("--steps must be 0 (continuous) or positive");
  const double u = sc.unit_m();
  const std::vector<double> pv =
      o.pose.empty() ? std::vector<double>{sc.robot.start.x_m / u, sc.robot.start.y_m / u,
                                           sc.robot.start.heading_rad / kDeg}
                     : o.pose;
  const Pose2 pose{pv[0] * u, pv[1] * u, wrap_angle(pv[2] * kDeg)};
  if (!sc.map.in_free_space(pose.position()))
    throw UsageError("--pose " + fixed(pv[0], 2) + "," + fixed(pv[1], 2) +
                     " lies outside the free space of " + sc.source);
  const auto robot = make_robot(sc, o.backend, pose);
  robot::ScanDef def;
  def.steps = o.steps;
  if (hardware) def.progress = scan_progress(*robot);
  const robot::Scan scan = robot::scan(*robot, def);
  if (hardware) end_progress();

  json readings = json::array();
  std::ostringstream text;
  text << "scan of " << sc.name << " from " << fixed(pv[0], 2) << ", " << fixed(pv[1], 2) << " ("
       << unit_name(sc.units) << "), heading " << fixed(pv[2], 1) << " deg, "
       << (hardware ? "ARCOS robot " + o.backend.connect : "seed " + std::to_string(sc.sim.seed))
       << ": " << scan.readings.size() << " readings\n";
  text << "sonar  bearing_deg  range_" << unit_name(sc.units) << "  source\n";
  int echoes = 0;
  for (const robot::ScanReading& r : scan.readings) {
    const robot::EchoTruth truth = r.reading.truth.value_or(robot::EchoTruth{});
    json source = {{"kind", source_name(truth.source)}, {"id", nullptr}};
    if (truth.feature_id >= 0) source["id"] = truth.feature_id;
    if (!r.reading.truth) source = nullptr;  // hardware: nobody knows
    json item = {{"sonar", r.reading.sonar},
                 {"bearing", r.bearing_rad},
                 {"range", nullptr},
                 {"source", source}};
    std::string range_text = "-";
    if (r.reading.range_m) {
      item["range"] = *r.reading.range_m;
      range_text = fixed(*r.reading.range_m / u, 2);
      ++echoes;
    }
    readings.push_back(item);
    text << "  " << r.reading.sonar << "    " << fixed(r.bearing_rad / kDeg, 1) << "    "
         << range_text << "    " << (r.reading.truth ? source_name(truth.source) : "?");
    if (truth.feature_id >= 0) text << " " << truth.feature_id;
    text << "\n";
  }
  text << echoes << " echoes; " << (hardware ? "time " : "simulated time ")
       << fixed(robot->now(), 2) << " s";
  if (hardware)
    text << "; " << scan.dropped_moving << " readings fired while turning dropped, "
         << scan.stops_unheard << " stops with a transducer unheard";
  text << "\n";
  if (!scan.complete) text << "scan incomplete: " << scan.problem << "\n";
  (o.json == "-" ? std::cerr : std::cout) << text.str();
  if (!o.json.empty()) {
    const json out = {{"pose", {pose.x_m, pose.y_m, pose.heading_rad}},
                      {"seed", sc.sim.seed},
                      {"complete", scan.complete},
                      {"dropped_moving", scan.dropped_moving},
                      {"stops_unheard", scan.stops_unheard},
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

int run_serve_arcos(const ServeArcosOptions& o) {
  Scenario sc = load_for_sim(o.scenario, o.no_noise, o.seed);
  const auto subtype = robot::arcos::parse_subtype(
      o.subtype.empty() ? (sc.robot.subtype.empty() ? "amigo" : sc.robot.subtype) : o.subtype);
  if (!subtype) throw UsageError("--subtype must be amigo or amigo-sh");
  if (o.pty && !o.tcp.empty()) throw UsageError("--tcp and --pty exclude each other");
  if (!(o.watchdog_s > 0)) throw UsageError("--watchdog must be positive");
  sim::SimRobot robot(sim_robot_def(sc), robot::amigobot(*subtype));
  const std::string subtype_name = robot::arcos::params(*subtype).name;
  sim::ArcosServerDef def;
  def.subtype = *subtype;
  def.watchdog_s = o.watchdog_s;
  def.sip_period_s = o.sip_ms / 1000.0;
  def.faults.latency_s = o.latency_ms / 1000.0;
  def.faults.jitter_s = o.jitter_ms / 1000.0;
  def.faults.drop = o.drop;
  def.faults.corrupt = o.corrupt;
  def.faults.seed = sc.sim.seed ^ 0xA5C05ULL;
  if (def.faults.jitter_s > def.faults.latency_s)
    throw UsageError("--jitter-ms must not exceed --latency-ms");
  sim::ArcosServer server(robot, def);
  auto log = [](const std::string& line) { std::cerr << "serve-arcos: " << line << std::endl; };
  std::atomic<bool>& stop = interrupted();
  if (o.pty) {
    robot::PseudoTerminal pt = robot::open_pseudo_terminal();
    std::cout << pt.slave_path << std::endl;
    log("simulating " + sc.name + " as an " + subtype_name + " on " + pt.slave_path);
    while (!stop.load()) {
      const std::string why = server.serve(*pt.master, &stop, log);
      // With no client on the other end the pseudo-terminal reports errors:
      // wait for the next one.
      if (!stop.load()) std::this_thread::sleep_for(std::chrono::milliseconds(200));
    }
    return 0;
  }
  std::string host = "127.0.0.1";
  int port = 8101;
  if (!o.tcp.empty()) {
    const auto colon = o.tcp.rfind(':');
    try {
      if (colon == std::string::npos) throw std::invalid_argument("no colon");
      host = o.tcp.substr(0, colon);
      std::size_t used = 0;
      port = std::stoi(o.tcp.substr(colon + 1), &used);
      if (used != o.tcp.size() - colon - 1 || port < 0 || port > 65535 || host.empty())
        throw std::invalid_argument("bad port");
    } catch (const std::exception&) {
      throw UsageError("--tcp '" + o.tcp + "': expected HOST:PORT");
    }
  }
  robot::TcpListener listener(host, port);
  std::cout << "listening on " << listener.host() << ":" << listener.port() << std::endl;
  log("simulating " + sc.name + " as an " + subtype_name);
  while (!stop.load()) {
    auto link = listener.accept(0.2);
    if (!link) continue;
    log("connection from " + link->describe());
    server.serve(*link, &stop, log);
  }
  return 0;
}

}  // namespace sectornav::tools
