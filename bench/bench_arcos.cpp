// The ARCOS link in real time against serve-arcos's server with a real
// robot's timing: 100 ms SIPs, commands acting 100 +- 50 ms after they
// arrive, 3 % of the packets lost and 1 % corrupted each way. Each
// benchmark runs SECTORNAV_BENCH_SCANS 60-stop scans (default 3; the figures
// in docs/benchmarks.md use 100) and reports how many completed, the wall
// time of a scan, and its ratio to the time the stops need at the robot's
// limits: each 6-degree turn at the maximum rotational acceleration and one
// sonar cycle of listening. Real time: a scan takes about 40 s.
//
//   SECTORNAV_BENCH_SCANS=100 build/release/bench/bench_arcos

#include <benchmark/benchmark.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <numbers>
#include <thread>

#include "scenario/scenario.hpp"
#include "sectornav/arcos/arcos_robot.hpp"
#include "sectornav/robot/scan.hpp"
#include "sectornav/sim/arcos_server.hpp"

namespace sectornav {
namespace {

Scenario room() {
  return parse_scenario(R"(units: m
map: {boundary: [[0,0],[6,0],[6,5],[0,5]], obstacles: [[[3.5,3],[4.5,3],[4.5,4],[3.5,4]]]}
robot: {start: [2, 2, 0], goal: [5, 1]}
sonar: {min_range: 0.1, max_range: 3, max_incidence: 15}
)",
                        "bench_room.yaml");
}

int scans_to_run() {
  const char* n = std::getenv("SECTORNAV_BENCH_SCANS");
  return n ? std::max(1, std::atoi(n)) : 3;
}

// serve-arcos's server with realistic timing, in a thread, on loopback.
class Server {
 public:
  explicit Server(const Scenario& sc)
      : robot_(sim_robot_def(sc), robot::amigobot()), server_(robot_, def()) {
    thread_ = std::thread([this] {
      while (!stop_) {
        auto c = listener_.accept(0.05);
        if (c) server_.serve(*c, &stop_);
      }
    });
  }
  ~Server() {
    stop_ = true;
    thread_.join();
  }
  robot::Endpoint endpoint() const {
    return robot::parse_endpoint("tcp:127.0.0.1:" + std::to_string(listener_.port()));
  }

 private:
  static sim::ArcosServerDef def() {
    sim::ArcosServerDef d;
    d.sip_period_s = 0.1;
    d.faults = {0.1, 0.05, 0.03, 0.01, 11};
    return d;
  }
  sim::SimRobot robot_;
  sim::ArcosServer server_;
  robot::TcpListener listener_{"127.0.0.1", 0};
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

void scans(benchmark::State& state, bool position_control) {
  const Scenario sc = room();
  Server server(sc);
  robot::ArcosDef def;
  def.initial_pose = sc.robot.start;
  def.position_control = position_control;
  robot::ArcosRobot r(server.endpoint(), def);
  const robot::RobotDescription& d = r.description();
  robot::ScanDef sd;
  sd.steps = 60;
  // The stops at the robot's limits: a 6-degree turn accelerating and then
  // braking at the maximum rotational acceleration (never reaching the
  // cruise speed), and one sonar cycle of listening.
  const double step = 2.0 * std::numbers::pi / sd.steps;
  const double ideal =
      sd.steps * (2.0 * std::sqrt(step / d.max_rot_accel_radps2) + d.sonar_cycle_s);
  const int n = scans_to_run();
  int complete = 0;
  double total = 0.0;
  std::size_t readings = 0;
  int unheard = 0;
  for (auto _ : state) {
    for (int k = 0; k < n; ++k) {
      const double t0 = r.now();
      const robot::Scan s = robot::scan(r, sd);
      total += r.now() - t0;
      readings += s.readings.size();
      unheard += s.stops_unheard;
      complete += s.complete ? 1 : 0;
    }
  }
  const robot::ArcosStats st = r.stats();
  state.counters["scans"] = n;
  state.counters["complete_pct"] = 100.0 * complete / n;
  state.counters["scan_s"] = total / n;
  state.counters["ideal_s"] = ideal;
  state.counters["ratio"] = total / n / ideal;
  state.counters["readings_per_scan"] = static_cast<double>(readings) / n;
  state.counters["unheard_stops_per_scan"] = static_cast<double>(unheard) / n;
  state.counters["corrupted"] = static_cast<double>(st.reader.bad_checksum + st.reader.bad_length);
  state.counters["late_sips"] = static_cast<double>(st.late_sips);
}

void BM_ScanFirmwarePositionControl(benchmark::State& state) {
  scans(state, true);
}
BENCHMARK(BM_ScanFirmwarePositionControl)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();

// The same with our own turn controller closing the loop over the SIPs.
void BM_ScanOwnTurnController(benchmark::State& state) {
  scans(state, false);
}
BENCHMARK(BM_ScanOwnTurnController)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();

}  // namespace
}  // namespace sectornav

BENCHMARK_MAIN();
