// `sectornav sweep`: sectors against the sonar's max range (the paper's Fig. 11).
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

struct SweepOptions {
  std::string scenario;
  std::vector<double> ranges;
  std::string csv, png, json;
};

using nlohmann::json;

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

namespace {

const CommandRegistration kRegistered{
    {1, "sweep", "Sectors against sonar max range, as in the paper's Fig. 11",
     [](CLI::App& c) -> Action {
       auto o = std::make_shared<SweepOptions>();
       add_scenario(c, o->scenario);
       c.add_option("--max-range", o->ranges, "Comma-separated max ranges (scenario unit)")
           ->delimiter(',')
           ->required();
       c.add_option("--csv", o->csv, "Write the table as CSV")->check(output_file({}));
       c.add_option("--png", o->png, "Write the figure")->check(output_file({".png"}));
       add_json(c, o->json, "Write the table as JSON ('-': standard output)");
       return [o](const std::vector<std::string>&) { return run_sweep(*o); };
     }}};

}  // namespace

}  // namespace sectornav::tools
