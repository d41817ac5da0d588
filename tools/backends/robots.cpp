// The robot a command drives (the in-process simulator or an ARCOS robot),
// the scenario as the simulator loads it, and a scan's progress line.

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

#include "cli/common.hpp"
#include "scenario/scenario.hpp"
#include "sectornav/arcos/arcos_robot.hpp"
#include "sectornav/robot/motion.hpp"
#include "sectornav/robot/scan.hpp"
#include "sectornav/sim/arcos_server.hpp"
#include "sectornav/sim/sim_robot.hpp"

namespace sectornav::tools {

using nlohmann::json;
using sim::EchoSource;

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

}  // namespace sectornav::tools
