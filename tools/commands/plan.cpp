// `sectornav plan`: the roadmap and the path from start to goal, without driving.
#include <CLI/CLI.hpp>

#include <memory>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>
#include "backends/run_exec.hpp"
#include "cli/command.hpp"
#include "cli/common.hpp"
#include "formats/run_json.hpp"
#include "render/draw.hpp"
#include "render/opencv_canvas.hpp"
#include "sectornav/core/length_text.hpp"
#include "sectornav/nav/navigator.hpp"
#include "sectornav/nav/roadmap.hpp"
#include "sectornav/robot/description.hpp"
#include "sectornav/sectors/sector_map.hpp"
#include "sectornav/sim/sim_robot.hpp"

namespace sectornav::tools {

struct PlanOptions {
  std::string scenario;
  std::optional<std::uint64_t> seed;
  std::string png, json;
};

using nlohmann::json;

int run_plan(const PlanOptions& o) {
  Scenario sc = load_scenario(o.scenario);
  if (o.seed) sc.sim.seed = *o.seed;
  const sectors::SectorMap sm = sectors::SectorMap::build(sc.map, sc.sonar);
  const nav::Roadmap rm = build_roadmap(sc, sm);
  // As the navigator plans: to where the robot fits nearest a goal that
  // lies nearer a wall than the roadmap's disc may stand.
  const Vec2 to = rm.free_space()
                      .nearest_valid(sc.robot.goal, nav::Navigator::kGoalReach_m)
                      .value_or(sc.robot.goal);
  const auto path = rm.plan(sc.robot.start.position(), to);
  const nav::RoadmapStats& st = rm.stats();
  std::ostringstream text;
  text << "roadmap of " << sc.name << ": " << rm.nodes().size() << " nodes, " << rm.edges().size()
       << " edges, " << st.components << " component(s), " << nav::sampler_name(sc.planner.sampler)
       << " sampler, sector weight " << fixed(sc.planner.sector_weight, 2) << ", seed "
       << sc.planner.seed.value_or(sc.sim.seed) << "\n";
  text << "samples drawn " << st.samples_drawn << ", rejected " << st.samples_rejected << "; build "
       << fixed(st.build_s * 1e3, 1) << " ms\n";
  // Sector weighting: nodes per visibility number against the free area's share.
  std::vector<std::size_t> per_vis(sm.max_visibility_number() + 1, 0);
  std::vector<double> area(per_vis.size(), 0.0);
  for (const auto& n : rm.nodes())
    if (n.visibility >= 0) ++per_vis[static_cast<std::size_t>(n.visibility)];
  for (const auto& s : sm.sectors()) area[s.visibility_number()] += s.area_m2;
  const double free = sc.map.free_area();
  text << "visibility  nodes  share_of_nodes  share_of_area\n";
  for (std::size_t k = 0; k < per_vis.size(); ++k)
    text << "  " << k << "  " << per_vis[k] << "  "
         << fixed(100.0 * per_vis[k] / std::max<std::size_t>(1, rm.nodes().size()), 1) << " %  "
         << fixed(100.0 * area[k] / free, 1) << " %\n";
  int status = 0;
  if (path) {
    text << "path from " << format_point(sc.robot.start.position(), sc.units) << " to "
         << format_point(sc.robot.goal, sc.units) << ": " << path->points.size() << " waypoints, "
         << format_length(path->length_m(), sc.units);
    if (to != sc.robot.goal)
      text << " (ending " << format_length(norm(to - sc.robot.goal), sc.units)
           << " from the goal, which lies nearer a wall than the robot fits)";
    text << "\n";
  } else {
    text << "no path from " << format_point(sc.robot.start.position(), sc.units) << " to "
         << format_point(sc.robot.goal, sc.units) << " " << unit_name(sc.units) << "\n";
    status = 1;
  }
  (o.json == "-" ? std::cerr : std::cout) << text.str();
  if (!o.png.empty()) {
    OpenCvCanvas canvas(1300, 1000, sc.map.bounds(), 330, true, style::kTitlePx);
    draw_plan_scene(canvas, sc, sm, rm, path ? &*path : nullptr);
    canvas.write_png(o.png);
  }
  if (!o.json.empty()) {
    json j = roadmap_json(rm);
    j["scenario"] = sc.name;
    j["path"] = path ? points_json(path->points) : json(nullptr);
    write_text(o.json, j.dump(1) + "\n");
  }
  return status;
}

namespace {

const CommandRegistration kRegistered{
    {7, "plan",
     "The roadmap, its sector weighting and the path from start to goal, without driving",
     [](CLI::App& c) -> Action {
       auto o = std::make_shared<PlanOptions>();
       add_scenario(c, o->scenario);
       add_seed(c, o->seed, "Override sim.seed (and the roadmap's seed)");
       c.add_option("--png", o->png, "Draw the sectors, roadmap and path to a PNG")
           ->check(output_file({".png"}));
       add_json(c, o->json, "Write the roadmap and path as JSON ('-': stdout)");
       return [o](const std::vector<std::string>&) { return run_plan(*o); };
     }}};

}  // namespace

}  // namespace sectornav::tools
