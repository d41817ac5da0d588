// `sectornav scan`: one 360-degree sonar scan of the simulated or a real robot.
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

struct ScanOptions {
  BackendOptions backend;
  std::string scenario;
  std::vector<double> pose;  // x, y (scenario unit), heading (deg)
  int steps = 60;            // 0: continuous
  bool no_noise = false;
  std::optional<std::uint64_t> seed;
  std::string json;
};

using nlohmann::json;
using sim::EchoSource;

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
  // The simulator's truth of each reading; a real robot's have none.
  const auto* sim_robot = dynamic_cast<const sim::SimRobot*>(robot.get());
  for (const robot::ScanReading& r : scan.readings) {
    const std::optional<sim::EchoTruth> known =
        sim_robot ? sim_robot->echoes().find(r.reading) : std::nullopt;
    const sim::EchoTruth truth = known.value_or(sim::EchoTruth{});
    json source = {{"kind", source_name(truth.source)}, {"id", nullptr}};
    if (truth.feature_id >= 0) source["id"] = truth.feature_id;
    if (!known) source = nullptr;  // hardware: nobody knows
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
         << range_text << "    " << (known ? source_name(truth.source) : "?");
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

namespace {

const CommandRegistration kRegistered{
    {2, "scan", "Place the simulated robot at a true pose and do one 360-degree sonar scan",
     [](CLI::App& c) -> Action {
       auto o = std::make_shared<ScanOptions>();
       add_scenario(c, o->scenario);
       c.add_option("--pose", o->pose,
                    "X,Y,HEADING (scenario unit, degrees): the true pose (sim, required) or the "
                    "initial odometry pose (arcos; default robot.start)")
           ->delimiter(',')
           ->expected(3);
       c.add_option("--steps", o->steps, "Stops per turn (0: continuous rotation)")
           ->capture_default_str();
       add_no_noise(c, o->no_noise, "No sonar noise or dropouts, no random wheel slip");
       add_seed(c, o->seed, "Override sim.seed");
       add_json(c, o->json, "Write the readings as JSON ('-': standard output)");
       add_backend(c, o->backend);
       return [o](const std::vector<std::string>&) { return run_scan(*o); };
     }}};

}  // namespace

}  // namespace sectornav::tools
