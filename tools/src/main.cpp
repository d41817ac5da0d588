// sectornav: the command line (DESIGN.md, "The sectornav command line").
// Exit status: 0 success, 1 failed run, 2 bad usage or input.

#include <CLI/CLI.hpp>

#include <cstdio>
#include <fstream>
#include <iostream>
#include <stdexcept>

#include "commands.hpp"
#include "sectornav/core/scenario.hpp"

int main(int argc, char** argv) {
  using namespace sectornav::tools;
  CLI::App app{"sectornav: a testbed for sonar-based indoor navigation with scannable sectors"};
  app.require_subcommand(1);
  app.set_help_all_flag("--help-all", "Help for every subcommand");

  SectorsOptions sectors_opt;
  CLI::App* sectors = app.add_subcommand(
      "sectors", "Compute the features, visibility regions and scannable sectors of a scenario");
  sectors->add_option("scenario", sectors_opt.scenario, "Scenario file (YAML)")->required();
  sectors->add_option("--max-range", sectors_opt.max_range,
                      "Override sonar.max_range (in the scenario's unit)");
  sectors->add_option("--png", sectors_opt.png, "Write a picture of the sectors");
  sectors->add_option("--geojson", sectors_opt.geojson,
                      "Write features, visibility regions and sectors (metres)");
  sectors->add_option("--json", sectors_opt.json,
                      "Write the summary as JSON ('-': standard output)");
  sectors->add_flag("--reference", sectors_opt.reference,
                    "Use the paper's Fig. 4 Boolean-operation overlay instead of the sweep");

  SweepOptions sweep_opt;
  CLI::App* sweep =
      app.add_subcommand("sweep", "Sectors against sonar max range, as in the paper's Fig. 11");
  sweep->add_option("scenario", sweep_opt.scenario, "Scenario file (YAML)")->required();
  sweep->add_option("--max-range", sweep_opt.ranges, "Comma-separated max ranges (scenario unit)")
      ->delimiter(',')
      ->required();
  sweep->add_option("--csv", sweep_opt.csv, "Write the table as CSV");
  sweep->add_option("--png", sweep_opt.png, "Write the figure");
  sweep->add_option("--json", sweep_opt.json, "Write the table as JSON ('-': standard output)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;
  }
  try {
    if (*sectors) return run_sectors(sectors_opt);
    if (*sweep) return run_sweep(sweep_opt);
  } catch (const sectornav::ScenarioError& e) {
    std::cerr << e.what() << "\n";
    return 2;
  } catch (const UsageError& e) {
    std::cerr << "sectornav: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "sectornav: " << e.what() << "\n";
    return 1;
  }
  return 2;
}
