// `sectornav export-map`: a scenario as a MobileRobots ArMap.
#include <CLI/CLI.hpp>

#include <memory>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include "cli/command.hpp"
#include "cli/common.hpp"
#include "formats/map_io.hpp"
#include "sectornav/core/features.hpp"

namespace sectornav::tools {

struct ExportMapOptions {
  std::string scenario;
  std::string out;  // FILE.map
  bool with_unknown = false;
};

int run_export_map(const ExportMapOptions& o) {
  const Scenario sc = load_scenario(o.scenario);
  write_text(o.out, armap_text(sc, o.with_unknown));
  std::size_t lines = 0;
  for (const Ring& r : sc.map.rings()) lines += r.size();
  const std::size_t boxes = o.with_unknown ? sc.world.unknown_obstacles.size() : 0;
  std::printf(
      "export-map %s: %zu LINES (every wall), RobotHome, %s, %zu Sim.BoxObstacle boxes; wrote "
      "%s\n",
      o.scenario.c_str(), lines, sc.robot.goal_heading_rad ? "GoalWithHeading" : "Goal", boxes,
      o.out.c_str());
  return 0;
}

namespace {

const CommandRegistration kRegistered{
    {11, "export-map", "A scenario as a MobileRobots ArMap for MobileSim and AMRISim",
     [](CLI::App& c) -> Action {
       auto o = std::make_shared<ExportMapOptions>();
       add_scenario(c, o->scenario);
       c.add_option("--out", o->out, "The map to write (FILE.map)")
           ->required()
           ->check(output_file({".map"}));
       c.add_flag("--with-unknown", o->with_unknown,
                  "Also the world's obstacles, as Sim.BoxObstacle boxes");
       return [o](const std::vector<std::string>&) { return run_export_map(*o); };
     }}};

}  // namespace

}  // namespace sectornav::tools
