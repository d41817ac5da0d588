// `sectornav sectors`: the features, visibility regions and sectors of a scenario.
#include <CLI/CLI.hpp>

#include <memory>

#include <unistd.h>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>
#include "cli/command.hpp"
#include "cli/common.hpp"
#include "formats/geojson.hpp"
#include "render/draw.hpp"
#include "render/opencv_canvas.hpp"

namespace sectornav::tools {

struct SectorsOptions {
  std::string scenario;
  std::optional<double> max_range;
  std::string png, geojson, json;
  bool reference = false;
};

using nlohmann::json;

namespace {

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

const CommandRegistration kRegistered{
    {0, "sectors", "Compute the features, visibility regions and scannable sectors of a scenario",
     [](CLI::App& c) -> Action {
       auto o = std::make_shared<SectorsOptions>();
       add_scenario(c, o->scenario);
       c.add_option("--max-range", o->max_range,
                    "Override sonar.max_range (in the scenario's unit)");
       c.add_option("--png", o->png, "Write a picture of the sectors")
           ->check(output_file({".png"}));
       c.add_option("--geojson", o->geojson,
                    "Write features, visibility regions and sectors (metres)")
           ->check(output_file({".geojson", ".json"}));
       add_json(c, o->json, "Write the summary as JSON ('-': standard output)");
       c.add_flag("--reference", o->reference,
                  "Use the paper's Fig. 4 Boolean-operation overlay instead of the sweep");
       return [o](const std::vector<std::string>&) { return run_sectors(*o); };
     }}};

}  // namespace

}  // namespace sectornav::tools
