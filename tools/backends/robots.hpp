#pragma once
// The robot a command drives: the in-process simulator or an ARCOS robot
// (`--backend`, `--connect`, `--subtype`), the scenario as the simulator
// loads it, and the progress line of a scan on hardware.

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "scenario/scenario.hpp"
#include "sectornav/robot/robot.hpp"
#include "sectornav/sim/echo_truth.hpp"

namespace sectornav::tools {

/// Which robot a command drives (`--backend`, `--connect`, `--subtype`).
struct BackendOptions {
  std::string backend = "sim";  // sim or arcos
  std::string connect;          // tcp:HOST:PORT or serial:DEVICE[:BAUD]
  std::string subtype;          // amigo or amigo-sh; empty: what the robot reports
  bool place_robot = false;     // ARCOS simulator: SIM_SET_POSE to the start first
};

/// Loads a scenario for the simulator: `no_noise` switches off every random
/// part (the systematic errors stay), `seed` overrides sim.seed.
/// `sets`: "KEY=VALUE" scenario keys applied by the loader (run --set);
/// throws UsageError for one without "=".
Scenario load_for_sim(const std::string& path, bool no_noise, std::optional<std::uint64_t> seed,
                      const std::vector<std::string>& sets = {});
/// The robot a command drives: the in-process simulator placed at `start`,
/// or an ARCOS robot whose odometry starts at `start`. Throws UsageError.
std::unique_ptr<robot::Robot> make_robot(const Scenario& sc, const BackendOptions& b,
                                         const Pose2& start);
/// The JSON name of an echo source (wall, corner, unknown_obstacle, ghost, none).
const char* source_name(sim::EchoSource s);
/// Progress of a scan in real time on standard error (hardware backends).
std::function<void(int, int)> scan_progress(robot::Robot& robot);
/// Ends the progress line, if one is open.
void end_progress();

}  // namespace sectornav::tools
