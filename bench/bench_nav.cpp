// Localization speed (issue targets in docs/benchmarks.md): the sector
// localizer <= 1 ms per scan on the lab, and >= 10x faster than MCL with
// 1000 particles and ray casting.
// Run: build/release/bench/bench_nav

#include <benchmark/benchmark.h>

#include <numbers>

#include "sectornav/core/rng.hpp"
#include "sectornav/core/scenario.hpp"
#include "sectornav/nav/mcl.hpp"
#include "sectornav/nav/sector_localizer.hpp"
#include "sectornav/sim/sim_robot.hpp"

namespace {

using namespace sectornav;

struct Case {
  nav::Belief prior;
  robot::Scan scan;
};

// Scans of the simulated AmigoBot at random poses of the lab, with beliefs
// drawn at sigma 6 in and 5 degrees.
std::vector<Case> lab_cases(const Scenario& sc, int n) {
  sim::SimRobot robot(sc);
  Rng rng(5);
  const Box2 b = sc.map.bounds();
  std::vector<Case> out;
  while (static_cast<int>(out.size()) < n) {
    const Pose2 t{b.min.x + rng.uniform() * (b.max.x - b.min.x),
                  b.min.y + rng.uniform() * (b.max.y - b.min.y), 6.283 * rng.uniform()};
    if (!sc.map.in_free_space(t.position()) || sc.map.clearance(t.position()) < 0.22) continue;
    robot.place(t);
    const double s = 6 * 0.0254, h = 5 * std::numbers::pi / 180;
    out.push_back({nav::Belief::at({t.x_m + s * rng.normal(), t.y_m + s * rng.normal(),
                                    t.heading_rad + h * rng.normal()},
                                   s, h),
                   robot::scan(robot)});
  }
  return out;
}

void BM_SectorLocalizeLab(benchmark::State& state) {
  const Scenario sc =
      load_scenario(std::string(SECTORNAV_SOURCE_DIR) + "/scenarios/paper_lab.yaml");
  const sectors::SectorMap sm = sectors::SectorMap::build(sc.map, sc.sonar);
  const nav::SectorLocalizer loc(sm);
  const std::vector<Case> cases = lab_cases(sc, 50);
  std::size_t k = 0;
  long precise = 0;
  for (auto _ : state) {
    const Case& c = cases[k++ % cases.size()];
    const nav::Localization r = loc.localize(c.prior, c.scan);
    precise += r.kind == nav::LocalizationKind::Precise;
    benchmark::DoNotOptimize(r.belief.mean.data());
  }
  state.counters["precise_fraction"] =
      static_cast<double>(precise) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_SectorLocalizeLab)->Unit(benchmark::kMicrosecond);

// The particle filter on the same cases: 1000 particles, three updates on
// the scan, with the ray-cast (range 0) or the sector (range 1) model.
void BM_MclLab(benchmark::State& state) {
  const Scenario sc =
      load_scenario(std::string(SECTORNAV_SOURCE_DIR) + "/scenarios/paper_lab.yaml");
  const sectors::SectorMap sm = sectors::SectorMap::build(sc.map, sc.sonar);
  nav::MclDef def;
  def.model = state.range(0) == 0 ? nav::MclDef::Model::RayCast : nav::MclDef::Model::Sectors;
  nav::Mcl mcl(sm, def);
  const std::vector<Case> cases = lab_cases(sc, 10);
  std::size_t k = 0;
  for (auto _ : state) {
    const Case& c = cases[k++ % cases.size()];
    benchmark::DoNotOptimize(mcl.localize(c.prior, c.scan).belief.mean.data());
  }
}
BENCHMARK(BM_MclLab)->Arg(0)->Arg(1)->ArgName("sector_model")->Unit(benchmark::kMillisecond);

void BM_ExtractFeaturesLab(benchmark::State& state) {
  const Scenario sc =
      load_scenario(std::string(SECTORNAV_SOURCE_DIR) + "/scenarios/paper_lab.yaml");
  const std::vector<Case> cases = lab_cases(sc, 20);
  std::size_t k = 0;
  for (auto _ : state) benchmark::DoNotOptimize(nav::extract_features(cases[k++ % 20].scan));
}
BENCHMARK(BM_ExtractFeaturesLab)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
