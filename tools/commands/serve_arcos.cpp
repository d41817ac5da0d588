// `sectornav serve-arcos`: the simulator as an ARCOS robot, in real time.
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

struct ServeArcosOptions {
  std::string scenario;
  std::string tcp;  // HOST:PORT; default 127.0.0.1:8101
  bool pty = false;
  double watchdog_s = 2.0;
  double sip_ms = 100.0;                     // SIP cycle
  double latency_ms = 0.0, jitter_ms = 0.0;  // command latency and its jitter
  double drop = 0.0, corrupt = 0.0;          // packet fault probabilities
  std::string subtype;                       // empty: the scenario's robot.subtype, else amigo
  bool no_noise = false;
  std::optional<std::uint64_t> seed;
};

using nlohmann::json;
using sim::EchoSource;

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

namespace {

const CommandRegistration kRegistered{
    {4, "serve-arcos", "Run the simulation in real time as an ARCOS robot (TCP or pseudo-terminal)",
     [](CLI::App& c) -> Action {
       auto o = std::make_shared<ServeArcosOptions>();
       add_scenario(c, o->scenario);
       c.add_option("--tcp", o->tcp, "Listen on HOST:PORT (default 127.0.0.1:8101)");
       c.add_flag("--pty", o->pty, "Serve on a new pseudo-terminal and print its path");
       c.add_option("--watchdog", o->watchdog_s,
                    "Stop the robot after this many seconds without a command")
           ->capture_default_str();
       c.add_option("--sip-ms", o->sip_ms, "SIP cycle, ms")
           ->capture_default_str()
           ->check(CLI::Range(10.0, 255.0));
       c.add_option("--latency-ms", o->latency_ms,
                    "Delay between a command's arrival and its effect, ms")
           ->capture_default_str()
           ->check(CLI::Range(0.0, 5000.0));
       c.add_option("--jitter-ms", o->jitter_ms,
                    "Uniform jitter of the latency, +- ms (commands stay in order)")
           ->capture_default_str()
           ->check(CLI::Range(0.0, 5000.0));
       c.add_option("--drop", o->drop, "Probability that a packet is lost (each way)")
           ->capture_default_str()
           ->check(CLI::Range(0.0, 0.5));
       c.add_option("--corrupt", o->corrupt,
                    "Probability that a packet has a flipped bit (each way)")
           ->capture_default_str()
           ->check(CLI::Range(0.0, 0.5));
       c.add_option("--subtype", o->subtype,
                    "amigo or amigo-sh (default: robot.subtype of the scenario, else amigo)");
       add_no_noise(c, o->no_noise, "No sonar noise or dropouts, no random slip");
       add_seed(c, o->seed, "Override sim.seed");
       return [o](const std::vector<std::string>&) { return run_serve_arcos(*o); };
     }}};

}  // namespace

}  // namespace sectornav::tools
