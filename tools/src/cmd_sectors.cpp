// `sectornav sectors` and `sectornav sweep`.

#include <unistd.h>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <sstream>

#include "commands.hpp"
#include "draw.hpp"
#include "geojson.hpp"
#include "opencv_canvas.hpp"

namespace sectornav::tools {

using nlohmann::json;

std::string fixed(double v, int precision) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*f", precision, v);
  return buf;
}

void write_text(const std::string& path, const std::string& text) {
  if (path == "-") {
    std::cout << text;
    return;
  }
  std::ofstream out(path, std::ios::binary);
  if (!out) throw UsageError(path + ": cannot open for writing");
  out << text;
  if (!out) throw UsageError(path + ": write failed");
}

namespace {

std::string number_text(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

Scenario load_with_range(const std::string& path, std::optional<double> max_range) {
  Scenario sc = load_scenario(path);
  if (max_range) {
    const double r = *max_range * sc.unit_m();
    if (!(r > sc.sonar.min_range_m))
      throw UsageError("--max-range " + number_text(*max_range) +
                       " must exceed sonar.min_range of " + sc.source);
    sc.sonar.max_range_m = r;
  }
  return sc;
}

std::string histogram_text(const std::vector<std::size_t>& h) {
  std::string s;
  for (std::size_t k = 0; k < h.size(); ++k)
    s += (k ? " " : "") + std::to_string(k) + ":" + std::to_string(h[k]);
  return s;
}

}  // namespace

int run_sectors(const SectorsOptions& o) {
  const Scenario sc = load_with_range(o.scenario, o.max_range);
  sectors::SectorMapDef def;
  if (o.reference) def.overlay = sectors::SectorMapDef::Overlay::BooleanFig4;
  const sectors::SectorMap sm = sectors::SectorMap::build(sc.map, sc.sonar, def);

  std::size_t walls = 0, corners = 0;
  for (const auto& f : sm.features()) (f.kind == sectors::FeatureKind::Wall ? walls : corners)++;
  const auto hist = sm.visibility_histogram();
  const auto& t = sm.timings();
  // With --json -, standard output carries the JSON alone; the summary goes to stderr.
  FILE* text = o.json == "-" ? stderr : stdout;
  std::fprintf(text, "scenario %s: max range %g %s\n", sc.name.c_str(),
               sc.sonar.max_range_m / sc.unit_m(), unit_name(sc.units));
  std::fprintf(text, "walls %zu, corners %zu, sectors %zu, largest visibility number %zu\n", walls,
               corners, sm.sectors().size(), sm.max_visibility_number());
  std::fprintf(text, "visibility histogram (number:sectors) %s\n", histogram_text(hist).c_str());
  std::size_t slivers = 0;
  for (const auto& s : sm.sectors()) slivers += s.area_m2 < 1e-9;
  if (slivers)
    std::fprintf(text,
                 "of which %zu slivers below 1e-9 m2 (rounding artefacts between nearly coincident "
                 "limits)\n",
                 slivers);
  std::fprintf(
      text,
      "build time %.1f ms (visibility %.1f ms, overlay %.1f ms, point location %.1f ms, %s)\n",
      t.total_s() * 1e3, t.visibility_s * 1e3, t.overlay_s * 1e3, t.locator_s * 1e3,
      o.reference ? "Fig. 4 reference" : "sweep");

  if (!o.geojson.empty()) write_text(o.geojson, sectors_geojson(sm).dump() + "\n");
  if (!o.png.empty()) {
    OpenCvCanvas canvas(1300, 1000, sc.map.bounds(), 330, true, style::kTitlePx);
    draw_sector_scene(canvas, sc, sm);
    canvas.write_png(o.png);
  }
  if (!o.json.empty()) {
    json sectors = json::array();
    for (const auto& s : sm.sectors())
      sectors.push_back({{"id", s.id}, {"features", s.features}, {"area_m2", s.area_m2}});
    const json j = {{"scenario", sc.name},
                    {"max_range_m", sc.sonar.max_range_m},
                    {"walls", walls},
                    {"corners", corners},
                    {"sectors", sm.sectors().size()},
                    {"max_visibility_number", sm.max_visibility_number()},
                    {"histogram", hist},
                    {"slivers", slivers},
                    {"build_time_s", t.total_s()},
                    {"visibility_time_s", t.visibility_s},
                    {"overlay_time_s", t.overlay_s},
                    {"locator_time_s", t.locator_s},
                    {"overlay", o.reference ? "fig4" : "sweep"},
                    {"sector_list", sectors}};
    write_text(o.json, j.dump(2) + "\n");
  }
  return 0;
}

namespace {

struct SweepRow {
  double range;
  std::size_t sectors;
  std::vector<std::size_t> hist;
  std::size_t max_vis;
  std::size_t at_max;
  double seconds;
};

std::string sweep_csv(const std::vector<SweepRow>& rows, std::size_t width,
                      const std::string& unit) {
  std::ostringstream csv;
  csv << "max_range_" << unit << ",sectors,max_visibility_number,sectors_at_max";
  for (std::size_t k = 0; k < width; ++k) csv << ",vis_" << k;
  csv << "\n";
  for (const SweepRow& r : rows) {
    csv << r.range << "," << r.sectors << "," << r.max_vis << "," << r.at_max;
    for (std::size_t k = 0; k < width; ++k) csv << "," << (k < r.hist.size() ? r.hist[k] : 0);
    csv << "\n";
  }
  return csv.str();
}

}  // namespace

int run_sweep(const SweepOptions& o) {
  const Scenario base = load_scenario(o.scenario);
  for (const double r : o.ranges)
    if (!(r * base.unit_m() > base.sonar.min_range_m))
      throw UsageError("--max-range " + number_text(r) + " must exceed sonar.min_range of " +
                       base.source);
  std::vector<SweepRow> rows;
  FILE* text = o.json == "-" ? stderr : stdout;  // keep standard output for the JSON
  std::fprintf(text, "%10s %8s %8s %8s %10s  %s\n",
               ("range_" + std::string(unit_name(base.units))).c_str(), "sectors", "max_vis",
               "at_max", "build_ms", "histogram (number:sectors)");
  for (const double r : o.ranges) {
    Scenario sc = base;
    sc.sonar.max_range_m = r * sc.unit_m();
    if (!(sc.sonar.max_range_m > sc.sonar.min_range_m))
      throw UsageError("--max-range " + number_text(r) + " must exceed sonar.min_range of " +
                       base.source);
    const auto sm = sectors::SectorMap::build(sc.map, sc.sonar);
    SweepRow row{r, sm.sectors().size(),   sm.visibility_histogram(), sm.max_visibility_number(),
                 0, sm.timings().total_s()};
    row.at_max = row.hist.back();
    std::fprintf(text, "%10g %8zu %8zu %8zu %10.1f  %s\n", r, row.sectors, row.max_vis, row.at_max,
                 row.seconds * 1e3, histogram_text(row.hist).c_str());
    rows.push_back(std::move(row));
  }
  std::size_t width = 0;
  for (const auto& r : rows) width = std::max(width, r.hist.size());
  if (!o.csv.empty()) write_text(o.csv, sweep_csv(rows, width, unit_name(base.units)));
  if (!o.json.empty()) {
    json j = json::array();
    for (const auto& r : rows)
      j.push_back({{"max_range", r.range},
                   {"sectors", r.sectors},
                   {"max_visibility_number", r.max_vis},
                   {"sectors_at_max", r.at_max},
                   {"histogram", r.hist},
                   {"build_time_s", r.seconds}});
    write_text(
        o.json,
        json{{"scenario", base.name}, {"unit", unit_name(base.units)}, {"rows", j}}.dump(2) + "\n");
  }
  if (!o.png.empty()) {
    // The figure comes from the same matplotlib tooling as the batch report.
    std::string csv_path = o.csv;
    const bool temporary = csv_path.empty() || csv_path == "-";
    if (temporary) {
      csv_path = (std::filesystem::temp_directory_path() /
                  ("sectornav_sweep_" + std::to_string(::getpid()) + ".csv"))
                     .string();
      write_text(csv_path, sweep_csv(rows, width, unit_name(base.units)));
    }
    const int rc = run_python("sweep_plot.py", {csv_path, o.png});
    if (temporary) std::filesystem::remove(csv_path);
    if (rc != 0)
      throw std::runtime_error("the plotting script sweep_plot.py failed (exit status " +
                               std::to_string(rc) + ") writing " + o.png +
                               "; it needs python3 with matplotlib (Debian: python3-matplotlib)");
  }
  return 0;
}

}  // namespace sectornav::tools
