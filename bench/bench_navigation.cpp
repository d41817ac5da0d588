// Planning and navigation speed (issue targets in docs/benchmarks.md): the
// lab's roadmap in <= 100 ms, a whole lab run (sectors, roadmap, navigation
// on the simulated robot, no video) in <= 2 s of wall time.
// Run: build/release/bench/bench_navigation

#include <benchmark/benchmark.h>

#include "scenario/scenario.hpp"
#include "sectornav/nav/local_controller.hpp"
#include "sectornav/nav/navigator.hpp"
#include "sectornav/nav/obstacle_layer.hpp"
#include "sectornav/nav/roadmap.hpp"
#include "sectornav/robot/description.hpp"
#include "sectornav/sectors/sector_map.hpp"
#include "sectornav/sim/sim_robot.hpp"

namespace {

using namespace sectornav;

Scenario scenario(const char* file) {
  return load_scenario(std::string(SECTORNAV_SOURCE_DIR) + "/scenarios/" + file);
}

// Roadmap construction for the lab (sectors built once outside the loop).
void BM_RoadmapBuild(benchmark::State& state, const char* file, nav::PlannerDef::Sampler sampler) {
  const Scenario sc = scenario(file);
  const auto sm = sectors::SectorMap::build(sc.map, sc.sonar);
  nav::PlannerDef def = sc.planner;
  def.sampler = sampler;
  std::uint64_t seed = 1;
  std::size_t nodes = 0;
  for (auto _ : state) {
    const nav::Roadmap rm =
        nav::Roadmap::build(sc.map, sm, robot::amigobot().radius_m, def, seed++);
    nodes = rm.nodes().size();
    benchmark::DoNotOptimize(nodes);
  }
  state.counters["nodes"] = static_cast<double>(nodes);
}
BENCHMARK_CAPTURE(BM_RoadmapBuild, lab_medial_axis, "paper_lab.yaml",
                  nav::PlannerDef::Sampler::MedialAxis)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_RoadmapBuild, lab_uniform, "paper_lab.yaml", nav::PlannerDef::Sampler::Uniform)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_RoadmapBuild, lab_max_clearance, "paper_lab.yaml",
                  nav::PlannerDef::Sampler::MaxClearance)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_RoadmapBuild, office_medial_axis, "office_floor.yaml",
                  nav::PlannerDef::Sampler::MedialAxis)
    ->Unit(benchmark::kMillisecond);

// One query on the lab's roadmap, start to goal.
void BM_PlanQuery(benchmark::State& state) {
  const Scenario sc = scenario("paper_lab.yaml");
  const auto sm = sectors::SectorMap::build(sc.map, sc.sonar);
  const nav::Roadmap rm =
      nav::Roadmap::build(sc.map, sm, robot::amigobot().radius_m, sc.planner, 1);
  for (auto _ : state) benchmark::DoNotOptimize(rm.plan(sc.robot.start.position(), sc.robot.goal));
}
BENCHMARK(BM_PlanQuery)->Unit(benchmark::kMillisecond);

// One run as `sectornav run` does it: sectors, roadmap, navigation on the
// simulated AmigoBot, no video.
nav::RunRecord simulate(Scenario sc, std::uint64_t seed) {
  sc.sim.seed = seed;
  const auto sm = sectors::SectorMap::build(sc.map, sc.sonar);
  nav::Roadmap rm =
      nav::Roadmap::build(sc.map, sm, robot::amigobot().radius_m, sc.planner, sc.sim.seed);
  sim::SimRobot robot(sim_robot_def(sc));
  nav::Navigator navigator(robot, sc.map, navigator_setup(sc), sm, rm);
  return navigator.run();
}

// Whole runs of a scenario, seeds 1, 2, 3, ... in turn.
void BM_Run(benchmark::State& state, const char* file) {
  const Scenario sc = scenario(file);
  std::uint64_t seed = 1;
  double sim_s = 0.0;
  int reached = 0, runs = 0;
  for (auto _ : state) {
    const nav::RunRecord rec = simulate(sc, seed++);
    sim_s += rec.robot_time_s;
    reached += rec.reached;
    ++runs;
  }
  state.counters["sim_s_per_run"] = sim_s / runs;
  state.counters["reached"] = static_cast<double>(reached) / runs;
}
BENCHMARK_CAPTURE(BM_Run, lab, "paper_lab.yaml")->Unit(benchmark::kMillisecond)->Iterations(10);
// The cluttered room: six objects the map lacks (the obstacle layer,
// replanning around it and the grid search at work).
BENCHMARK_CAPTURE(BM_Run, cluttered_room, "cluttered_room.yaml")
    ->Unit(benchmark::kMillisecond)
    ->Iterations(10);

// The obstacle layer's cost per SIP cycle: the eight readings an AmigoBot
// reports in one, recorded by the simulated robot driving through the
// cluttered room, fed in order with the evidence of what came before.
void BM_ObstacleLayerPerSipCycle(benchmark::State& state) {
  Scenario sc = scenario("cluttered_room.yaml");
  sim::SimRobot robot(sim_robot_def(sc));
  robot.command_velocity(0.25, 0.05);
  std::vector<robot::SonarReading> readings;
  while (readings.size() < 8000) {
    robot.wait_until(robot.now() + 0.1);
    for (const robot::SonarReading& r : robot.take_sonar()) readings.push_back(r);
    if (robot.odometry().stalled())
      robot.command_velocity(-0.2, 0.6);
    else
      robot.command_velocity(0.25, 0.05);
  }
  nav::ObstacleLayer layer(sc.map, sc.sonar);
  const auto& mounts = robot.description().sonars;
  std::size_t i = 0;
  for (auto _ : state) {
    for (int k = 0; k < 8; ++k, i = (i + 1) % readings.size()) {
      const robot::SonarReading& r = readings[i];
      layer.add_reading(robot::compose(r.odometry, mounts[static_cast<std::size_t>(r.sonar)]),
                        r.range_m, r.t_s, 0.02);
    }
  }
  state.counters["unexplained_share"] =
      static_cast<double>(layer.unexplained()) / std::max(1L, layer.readings());
  state.counters["confirmed_cells"] =
      static_cast<double>(layer.confirmed(readings.back().t_s).size());
}
BENCHMARK(BM_ObstacleLayerPerSipCycle)->Unit(benchmark::kMicrosecond);

// One decision of the local controller (every 20 ms while obstacle evidence
// is near): the window's cells and the walls near the robot gathered, then
// VFH+. In corridor_boxes.yaml, 0.6 m before the first box, with the box's
// face confirmed in the layer and the corridor's lower wall 0.5 m away.
void BM_LocalControllerDecision(benchmark::State& state) {
  const Scenario sc = scenario("corridor_boxes.yaml");
  nav::ObstacleLayer layer(sc.map, sc.sonar);
  for (int k = -2; k <= 2; ++k) layer.add_region({2.7, 0.5}, 0.12 * k, 0.6, 0.0, 0.0);
  nav::VfhPlus vfh(robot::amigobot().radius_m);
  const Pose2 pose{2.7, 0.5, 0.0};
  std::size_t points = 0, steered = 0;
  for (auto _ : state) {
    const auto obstacles = nav::local_obstacles(layer, sc.map, pose.position(), 0.0, 1.2);
    const auto choice = vfh.choose(pose, 0.0, obstacles);
    points = obstacles.size();
    steered += choice && !choice->target_free;
    benchmark::DoNotOptimize(choice);
  }
  state.counters["points"] = static_cast<double>(points);
  state.counters["steered_share"] =
      static_cast<double>(steered) /
      static_cast<double>(std::max<std::int64_t>(1, state.iterations()));
}
BENCHMARK(BM_LocalControllerDecision)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
