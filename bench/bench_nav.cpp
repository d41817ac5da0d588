// Localization speed (issue targets in docs/benchmarks.md): the sector
// localizer <= 1 ms per scan on the lab, and >= 10x faster than MCL with
// 1000 particles (ray casting, or the likelihood field); global
// localization <= 50 ms per scan, against likelihood-field MCL with 5000
// particles.
// Run: build/release/bench/bench_nav

#include <benchmark/benchmark.h>

#include <numbers>

#include "../nav/src/expected_regions.hpp"
#include "scenario/scenario.hpp"
#include "sectornav/core/rng.hpp"
#include "sectornav/nav/global_localizer.hpp"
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
  sim::SimRobot robot(sim_robot_def(sc));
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

// Likelihood-field MCL (AMCL's model) on the same cases: 1000 particles,
// three updates; the field is built once, before timing.
void BM_MclFieldLab(benchmark::State& state) {
  const Scenario sc =
      load_scenario(std::string(SECTORNAV_SOURCE_DIR) + "/scenarios/paper_lab.yaml");
  const sectors::SectorMap sm = sectors::SectorMap::build(sc.map, sc.sonar);
  nav::MclDef def;
  def.model = nav::MclDef::Model::LikelihoodField;
  const nav::LikelihoodField field(sm.features());
  nav::Mcl mcl(sm, def, &field);
  const std::vector<Case> cases = lab_cases(sc, 10);
  std::size_t k = 0;
  for (auto _ : state) {
    const Case& c = cases[k++ % cases.size()];
    benchmark::DoNotOptimize(mcl.localize(c.prior, c.scan).belief.mean.data());
  }
}
BENCHMARK(BM_MclFieldLab)->Unit(benchmark::kMillisecond);

// Global localization on two scans of the lab: a scan at a random pose, a
// quarter turn and 0.4 m, a second scan. Range 0: the sector-based global
// localizer (proposals from the first scan, confirmation by the second);
// range 1: likelihood-field MCL from 5000 particles uniform over the free
// space. Per iteration: both scans (divide by 2 for per-scan figures).
void BM_GlobalLab(benchmark::State& state) {
  const Scenario sc =
      load_scenario(std::string(SECTORNAV_SOURCE_DIR) + "/scenarios/paper_lab.yaml");
  const sectors::SectorMap sm = sectors::SectorMap::build(sc.map, sc.sonar);
  const nav::GlobalLocalizer global(sm, sc.map);
  const nav::LikelihoodField field(sm.features());
  sim::SimRobot robot(sim_robot_def(sc));
  Rng rng(9);
  const Box2 b = sc.map.bounds();
  struct Pair {
    robot::Scan first, second;
  };
  std::vector<Pair> cases;
  const nav::OdometryStep step{std::numbers::pi / 2, 0.4, 0.0};
  while (cases.size() < 10) {
    const Pose2 t{b.min.x + rng.uniform() * (b.max.x - b.min.x),
                  b.min.y + rng.uniform() * (b.max.y - b.min.y), 6.283 * rng.uniform()};
    const double h = t.heading_rad + step.rot1_rad;
    const Pose2 m{t.x_m + step.trans_m * std::cos(h), t.y_m + step.trans_m * std::sin(h), h};
    if (!sc.map.in_free_space(t.position()) || sc.map.clearance(t.position()) < 0.6 ||
        sc.map.clearance(m.position()) < 0.25)
      continue;
    robot.place(t);
    Pair p{robot::scan(robot), {}};
    robot.place(m);
    p.second = robot::scan(robot);
    cases.push_back(std::move(p));
  }
  std::size_t k = 0;
  for (auto _ : state) {
    const Pair& c = cases[k++ % cases.size()];
    if (state.range(0) == 0) {
      const auto h = global.propose(c.first);
      benchmark::DoNotOptimize(global.confirm(h, step, sc.motion, c.second).size());
    } else {
      nav::MclDef def;
      def.model = nav::MclDef::Model::LikelihoodField;
      def.particles = 5000;
      def.seed = k;
      nav::Mcl mcl(sm, def, &field);
      benchmark::DoNotOptimize(
          mcl.localize_global(sc.map, {c.first, c.second}, {step}, sc.motion).belief.mean.data());
    }
  }
}
BENCHMARK(BM_GlobalLab)->Arg(0)->Arg(1)->ArgName("mcl")->Unit(benchmark::kMillisecond);

// The probe moves after a first scan on the office floor: for each of the
// scan's hypotheses every turn and length, the part clear of the walls
// (clearance sampled every 0.1 m), and how surely each tells them apart.
// Its doorways, desks and narrow corridor put many samples near a wall.
void BM_ProbeMovesOffice(benchmark::State& state) {
  const Scenario sc =
      load_scenario(std::string(SECTORNAV_SOURCE_DIR) + "/scenarios/office_floor.yaml");
  const sectors::SectorMap sm = sectors::SectorMap::build(sc.map, sc.sonar);
  const nav::GlobalLocalizer global(sm, sc.map, sc.localizer);
  sim::SimRobot robot(sim_robot_def(sc));
  Rng rng(11);
  const Box2 b = sc.map.bounds();
  struct Case {
    robot::Scan scan;
    std::vector<nav::PoseHypothesis> hypotheses;
  };
  std::vector<Case> cases;
  while (cases.size() < 10) {
    const Pose2 t{b.min.x + rng.uniform() * (b.max.x - b.min.x),
                  b.min.y + rng.uniform() * (b.max.y - b.min.y), 6.283 * rng.uniform()};
    if (!sc.map.in_free_space(t.position()) || robot.world().collides(t)) continue;
    robot.place(t);
    Case c{robot::scan(robot), {}};
    c.hypotheses = global.propose(c.scan);
    if (c.hypotheses.size() < 2) continue;
    cases.push_back(std::move(c));
  }
  std::size_t k = 0;
  for (auto _ : state) {
    const Case& c = cases[k++ % cases.size()];
    benchmark::DoNotOptimize(global.probes(c.hypotheses, &c.scan).size());
  }
}
BENCHMARK(BM_ProbeMovesOffice)->Unit(benchmark::kMillisecond);

void BM_ExtractFeaturesLab(benchmark::State& state) {
  const Scenario sc =
      load_scenario(std::string(SECTORNAV_SOURCE_DIR) + "/scenarios/paper_lab.yaml");
  const std::vector<Case> cases = lab_cases(sc, 20);
  std::size_t k = 0;
  for (auto _ : state) benchmark::DoNotOptimize(nav::extract_features(cases[k++ % 20].scan));
}
BENCHMARK(BM_ExtractFeaturesLab)->Unit(benchmark::kMicrosecond);

// The scan expected at a pose (the belief's mean, near the truth), as the
// global localizer's confirming scans compute it for their best hypotheses:
// every reading's first echo from the sector's features, grouped into
// regions.
void BM_ExpectedRegionsLab(benchmark::State& state) {
  const Scenario sc =
      load_scenario(std::string(SECTORNAV_SOURCE_DIR) + "/scenarios/paper_lab.yaml");
  const sectors::SectorMap sm = sectors::SectorMap::build(sc.map, sc.sonar);
  const std::vector<Case> cases = lab_cases(sc, 50);
  std::vector<std::uint32_t> sector_of;
  for (const Case& c : cases)
    sector_of.push_back(sm.locate({c.prior.mean.x(), c.prior.mean.y()}).value_or(0));
  std::size_t k = 0;
  for (auto _ : state) {
    const std::size_t i = k++ % cases.size();
    benchmark::DoNotOptimize(nav::detail::expected_regions(
        sm, sm.features_of(sector_of[i]), cases[i].scan, cases[i].prior.mean, nav::RcdDef{}));
  }
}
BENCHMARK(BM_ExpectedRegionsLab)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
