// Maps from the field (issue targets in docs/benchmarks.md): importing a
// ~30 x 20 m scanned office .map with ~25 000 points and ~250 lines <= 5 s,
// and its sectors <= 5 s.
// Run: build/release/bench/bench_maps

#include <benchmark/benchmark.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>
#include <sstream>

#include "formats/map_io.hpp"
#include "scenario/scenario.hpp"
#include "sectornav/core/features.hpp"
#include "sectornav/sectors/sector_map.hpp"

namespace {

using namespace sectornav;
namespace fs = std::filesystem;

// A scanned 30 m x 20 m office as a laser mapper writes it: a corridor
// between two rows of six 5 m rooms with 0.9 m doors; every wall as ~1 m
// LINES pieces with 4 cm gaps, scan points every 1 cm with 1 cm of noise,
// and stray points in the rooms.
std::string scanned_office(std::size_t& lines, std::size_t& points) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> noise(-10, 10), room_x(200, 29800), room_y(200, 19800);
  std::vector<std::array<double, 4>> walls;  // mm
  walls.push_back({0, 0, 30000, 0});
  walls.push_back({30000, 0, 30000, 20000});
  walls.push_back({30000, 20000, 0, 20000});
  walls.push_back({0, 20000, 0, 0});
  for (int side = 0; side < 2; ++side) {
    const double y = side ? 11000 : 9000;
    for (int room = 0; room < 6; ++room) {
      const double x0 = room * 5000, door = x0 + 2050;
      walls.push_back({x0, y, door, y});
      walls.push_back({door + 900, y, x0 + 5000, y});
      if (room > 0) walls.push_back({x0, y, x0, side ? 20000.0 : 0.0});
    }
  }
  std::ostringstream l, d;
  lines = points = 0;
  for (const auto& w : walls) {
    const double len = std::hypot(w[2] - w[0], w[3] - w[1]);
    const double ux = (w[2] - w[0]) / len, uy = (w[3] - w[1]) / len;
    const int pieces = std::max(1, static_cast<int>(std::lround(len / 1000)));
    for (int p = 0; p < pieces; ++p) {
      const double s0 = len * p / pieces + (p ? 20 : 0),
                   s1 = len * (p + 1) / pieces - (p + 1 < pieces ? 20 : 0);
      l << std::lround(w[0] + s0 * ux) << " " << std::lround(w[1] + s0 * uy) << " "
        << std::lround(w[0] + s1 * ux) << " " << std::lround(w[1] + s1 * uy) << "\n";
      ++lines;
    }
    for (double s = 0; s <= len; s += 10) {
      d << std::lround(w[0] + s * ux + noise(rng)) << " " << std::lround(w[1] + s * uy + noise(rng))
        << "\n";
      ++points;
    }
  }
  for (int i = 0; i < 200; ++i, ++points)
    d << std::lround(room_x(rng)) << " " << std::lround(room_y(rng)) << "\n";
  std::ostringstream m;
  m << "2D-Map\nMinPos: 0 0\nMaxPos: 30000 20000\nNumPoints: " << points
    << "\nLineMinPos: 0 0\nLineMaxPos: 30000 20000\nNumLines: " << lines << "\n"
    << "Cairn: RobotHome 2500 4500 0 \"\" ICON \"home\"\n"
    << "Cairn: Goal 27500 15500 0 \"\" ICON \"far room\"\nLINES\n"
    << l.str() << "DATA\n"
    << d.str();
  return m.str();
}

const fs::path& office_file(std::size_t& lines, std::size_t& points) {
  static std::size_t l = 0, p = 0;
  static const fs::path file = [] {
    const fs::path f = fs::temp_directory_path() / "sectornav_bench_scanned_office.map";
    std::ofstream(f) << scanned_office(l, p);
    return f;
  }();
  lines = l;
  points = p;
  return file;
}

Scenario import_office(const fs::path& file) {
  const tools::ImportedMap m = tools::import_map(tools::read_map_file(file.string()), {});
  return parse_scenario(tools::scenario_yaml(m, LengthUnit::Metre, "office", "bench"), "office");
}

void BM_ImportScannedOffice(benchmark::State& state) {
  std::size_t lines = 0, points = 0;
  const fs::path& file = office_file(lines, points);
  std::size_t features = 0;
  for (auto _ : state) {
    const Scenario sc = import_office(file);
    features = extract_features(sc.map).size();
    benchmark::DoNotOptimize(features);
  }
  state.counters["lines"] = static_cast<double>(lines);
  state.counters["points"] = static_cast<double>(points);
  state.counters["features"] = static_cast<double>(features);
}
BENCHMARK(BM_ImportScannedOffice)->Unit(benchmark::kMillisecond);

void BM_SectorsOfScannedOffice(benchmark::State& state) {
  std::size_t lines = 0, points = 0;
  const Scenario sc = import_office(office_file(lines, points));
  std::size_t features = 0, sectors = 0;
  for (auto _ : state) {
    const sectors::SectorMap sm = sectors::SectorMap::build(sc.map, sc.sonar, {});
    features = sm.features().size();
    sectors = sm.sectors().size();
  }
  state.counters["features"] = static_cast<double>(features);
  state.counters["sectors"] = static_cast<double>(sectors);
}
BENCHMARK(BM_SectorsOfScannedOffice)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
