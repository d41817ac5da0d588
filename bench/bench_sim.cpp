// Simulation speed (issue target in docs/benchmarks.md): the lab scenario
// with one AmigoBot, 8 sonars at 10 Hz each with the default fan and 100 Hz
// physics must run >= 2000x faster than real time on one core.
// Run: build/release/bench/bench_sim

#include <benchmark/benchmark.h>

#include <numbers>

#include "scenario/scenario.hpp"
#include "sectornav/sim/sim_robot.hpp"

namespace {

using namespace sectornav;

Scenario lab() {
  return load_scenario(std::string(SECTORNAV_SOURCE_DIR) + "/scenarios/paper_lab.yaml");
}

// The free point farthest from every wall, on a 5 cm grid.
Vec2 roomiest_point(const Map& map) {
  const Box2 b = map.bounds();
  Vec2 best = b.min;
  double best_c = -1.0;
  for (double x = b.min.x; x <= b.max.x; x += 0.05)
    for (double y = b.min.y; y <= b.max.y; y += 0.05)
      if (map.in_free_space({x, y}) && map.clearance({x, y}) > best_c) {
        best_c = map.clearance({x, y});
        best = {x, y};
      }
  return best;
}

// The robot drives a 0.4 m circle around the roomiest point of the lab with
// all sonars firing; the counter is simulated seconds per wall-clock second.
void BM_LabRealTimeFactor(benchmark::State& state) {
  const bool sonar = state.range(0) != 0;
  const Scenario sc = lab();
  sim::SimRobot robot(sim_robot_def(sc));
  const Vec2 c = roomiest_point(sc.map);
  const double radius = 0.4, v = 0.3;
  robot.place({c.x, c.y - radius, 0.0});
  robot.set_sonar_enabled(sonar);
  robot.command_velocity(v, v / radius);
  robot.world().enable_timings(state.range(1) != 0);
  constexpr double kChunk_s = 60.0;
  for (auto _ : state) {
    robot.wait_until(robot.now() + kChunk_s);
    benchmark::DoNotOptimize(robot.take_sonar());
  }
  state.counters["realtime_factor"] = benchmark::Counter(
      kChunk_s * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  const auto& t = robot.world().timings();
  if (state.range(1) != 0) {
    const double n = static_cast<double>(state.iterations()) * kChunk_s;
    state.counters["physics_us_per_sim_s"] = t.physics_s / n * 1e6;
    state.counters["sonar_us_per_sim_s"] = t.sonar_s / n * 1e6;
  }
  const auto& k = robot.world().sonar().counters();
  if (k.firings > 0)
    state.counters["casts_per_firing"] =
        static_cast<double>(k.casts) / static_cast<double>(k.firings);
}
BENCHMARK(BM_LabRealTimeFactor)
    ->ArgsProduct({{1, 0}, {0, 1}})
    ->ArgNames({"sonar", "timed"})
    ->Unit(benchmark::kMillisecond);

// One firing of the front sonar from points along the same circle.
void BM_LabFiring(benchmark::State& state) {
  const Scenario sc = lab();
  sim::SimRobot robot(sim_robot_def(sc));
  const Vec2 c = roomiest_point(sc.map);
  int k = 0;
  for (auto _ : state) {
    const double a = 0.01 * k++;
    robot.world().place({c.x + 0.4 * std::cos(a), c.y + 0.4 * std::sin(a), a * 3.0});
    benchmark::DoNotOptimize(robot.world().fire(k % 8));
  }
}
BENCHMARK(BM_LabFiring);

}  // namespace

BENCHMARK_MAIN();
