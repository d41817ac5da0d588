// Sector preprocessing speed (issue targets in docs/benchmarks.md):
//   the lab <= 50 ms in total; a 100-room floor (~2000 features) <= 3 s on one
//   core; >= 50x faster than the Fig. 4 baseline at 400 features; locate <= 10 us.
// Run: build/release/bench/bench_sectors

#include <benchmark/benchmark.h>

#include <numbers>
#include <random>

#include "scenario/scenario.hpp"
#include "sectornav/core/floorplan.hpp"
#include "sectornav/sectors/sector_map.hpp"

namespace {

using namespace sectornav;
using sectors::SectorMap;
using sectors::SectorMapDef;

// The lab's sonar: 5 / 100 in, 15 degrees.
const SonarDef kSonar = SonarDef::limits(5 * 0.0254, 100 * 0.0254, 15 * std::numbers::pi / 180);

void build(benchmark::State& state, const Map& map, const SonarDef& sonar,
           SectorMapDef::Overlay o) {
  double vis = 0, ov = 0, loc = 0;
  std::size_t features = 0, sectors = 0;
  for (auto _ : state) {
    SectorMap sm = SectorMap::build(map, sonar, {o});
    vis += sm.timings().visibility_s;
    ov += sm.timings().overlay_s;
    loc += sm.timings().locator_s;
    features = sm.features().size();
    sectors = sm.sectors().size();
    benchmark::DoNotOptimize(sm.sectors().data());
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["features"] = static_cast<double>(features);
  state.counters["sectors"] = static_cast<double>(sectors);
  state.counters["visibility_ms"] = vis / n * 1e3;
  state.counters["overlay_ms"] = ov / n * 1e3;
  state.counters["locator_ms"] = loc / n * 1e3;
}

void BM_Scenario(benchmark::State& state, const char* file, SectorMapDef::Overlay o) {
  const Scenario sc = load_scenario(std::string(SECTORNAV_SOURCE_DIR "/scenarios/") + file);
  build(state, sc.map, sc.sonar, o);
}
BENCHMARK_CAPTURE(BM_Scenario, lab_sweep, "paper_lab.yaml", SectorMapDef::Overlay::Sweep)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Scenario, lab_fig4, "paper_lab.yaml", SectorMapDef::Overlay::BooleanFig4)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);
BENCHMARK_CAPTURE(BM_Scenario, sweep_room_sweep, "sweep_room.yaml", SectorMapDef::Overlay::Sweep)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Scenario, sweep_room_fig4, "sweep_room.yaml",
                  SectorMapDef::Overlay::BooleanFig4)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

void BM_FloorSweep(benchmark::State& state) {
  build(state, generate_floor(static_cast<int>(state.range(0))), kSonar,
        SectorMapDef::Overlay::Sweep);
}
BENCHMARK(BM_FloorSweep)->DenseRange(1, 10)->Unit(benchmark::kMillisecond)->Iterations(1);

void BM_FloorFig4(benchmark::State& state) {
  build(state, generate_floor(static_cast<int>(state.range(0))), kSonar,
        SectorMapDef::Overlay::BooleanFig4);
}
// The baseline is quadratic: the 5 x 5 floor (460 features, past the 400 of
// the target) takes over a minute; larger sizes are left out (see
// docs/benchmarks.md).
BENCHMARK(BM_FloorFig4)->DenseRange(1, 5)->Unit(benchmark::kMillisecond)->Iterations(1);

void BM_Locate(benchmark::State& state, int rooms) {
  const Map map = rooms == 0 ? load_scenario(SECTORNAV_SOURCE_DIR "/scenarios/paper_lab.yaml").map
                             : generate_floor(rooms);
  const SectorMap sm = SectorMap::build(map, kSonar);
  std::mt19937_64 rng(1);
  const Box2 b = map.bounds();
  std::uniform_real_distribution<double> ux(b.min.x, b.max.x), uy(b.min.y, b.max.y);
  std::vector<Vec2> pts(4096);
  for (Vec2& p : pts) p = {ux(rng), uy(rng)};
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(sm.locate(pts[i++ & 4095]));
  state.counters["sectors"] = static_cast<double>(sm.sectors().size());
}
BENCHMARK_CAPTURE(BM_Locate, lab, 0)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Locate, floor_10x10, 10)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
