// Pictures (issue targets in docs/benchmarks.md): a lab run with its video
// (1280x720, 30 fps, 10x) <= 15 s of wall time; one frame drawn; the
// trajectory map of a report group.
// Run: build/release/bench/bench_pictures

#include <benchmark/benchmark.h>

#include <filesystem>

#include "backends/robots.hpp"
#include "backends/run_exec.hpp"
#include "render/opencv_canvas.hpp"
#include "render/report_tracks.hpp"
#include "render/run_scene.hpp"
#include "scenario/scenario.hpp"
#include "sectornav/robot/description.hpp"

namespace {

using namespace sectornav;
using namespace sectornav::tools;
namespace fs = std::filesystem;

Scenario lab() {
  return load_scenario(std::string(SECTORNAV_SOURCE_DIR) + "/scenarios/paper_lab.yaml");
}

// The whole run as `sectornav run scenarios/paper_lab.yaml --video F.mp4 --png F.png`
// does it: sectors, roadmap, navigation, every frame encoded, the final PNG.
void BM_LabRunWithVideo(benchmark::State& state) {
  const Scenario sc = lab();
  const fs::path dir = fs::temp_directory_path() / "sectornav_bench_pictures";
  fs::create_directories(dir);
  VideoOutput v;
  v.mp4 = (dir / "lab.mp4").string();
  v.png = (dir / "lab.png").string();
  v.def = sc.video;
  int frames = 0;
  for (auto _ : state) {
    const RunOutcome r = execute_run(sc, BackendOptions{}, nullptr, false, &v);
    frames = r.video.frames;
    benchmark::DoNotOptimize(frames);
  }
  state.counters["frames"] = frames;
  fs::remove_all(dir);
}
BENCHMARK(BM_LabRunWithVideo)->Unit(benchmark::kSecond)->Iterations(2);

// One 1280x720 frame of the lab run mid-scan, onto the pre-drawn background.
void BM_RunFrame(benchmark::State& state) {
  const Scenario sc = lab();
  const RunOutcome r = execute_run(sc, BackendOptions{}, nullptr, false);
  const sectors::SectorMap sm = sectors::SectorMap::build(sc.map, sc.sonar);
  const nav::Roadmap rm = build_roadmap(sc, sm);
  SceneOptions o;
  o.sectors_map = &sm;
  o.echoes = r.echoes.get();
  o.title = "paper-lab, sectors strategy, seed 1";
  OpenCvCanvas c(1280, 720, sc.map.bounds(), static_cast<int>(kRunLegendPx), true, style::kTitlePx);
  draw_run_background(c, sc, sm, rm, o);
  const cv::Mat background = c.image().clone();
  const RunTimeline tl(r.rec, sc.localizer.k);
  double t = tl.end_s();
  for (const nav::IterationRecord& it : r.rec.iterations)
    if (it.scanned && !it.scan.readings.empty()) t = it.scan.readings.back().reading.t_s;
  for (auto _ : state) {
    c.set_image(background);
    draw_run_frame(c, sc, r.rec, tl, t, robot::amigobot().footprint, o);
    benchmark::DoNotOptimize(c.image().data);
  }
}
BENCHMARK(BM_RunFrame)->Unit(benchmark::kMillisecond);

// A report group's trajectory map: one lab run's track drawn N times over the map
// (the drawing cost per track, as in a group of N runs).
void BM_TracksPng(benchmark::State& state) {
  const Scenario sc = lab();
  Scenario s = sc;
  const RunOutcome r = execute_run(s, BackendOptions{}, nullptr, false);
  nlohmann::json rec = run_summary(s, r);
  std::vector<const nlohmann::json*> runs(static_cast<std::size_t>(state.range(0)), &rec);
  for (auto _ : state) {
    const std::string png = tracks_png(&sc, runs, 3 * 0.0254, "paper-lab, sectors");
    benchmark::DoNotOptimize(png.data());
  }
}
BENCHMARK(BM_TracksPng)->Arg(100)->Arg(10000)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
