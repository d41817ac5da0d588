// sectornav: the command line (DESIGN.md, "The sectornav command line").
// Exit status: 0 success, 1 failed run, 2 bad usage or input, 3 an output
// that cannot be written, 130 interrupted (batch; commands.hpp).

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cctype>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <stdexcept>

#include "commands.hpp"
#include "scenario/scenario.hpp"
#include "sectornav/arcos/transport.hpp"
#include "sectornav/robot/robot.hpp"

extern "C" void on_signal(int) {
  sectornav::tools::interrupted().store(true);
}

namespace {

// An output file checked when the command line is read, before any work:
// its folder exists, and its extension is one the writer supports (any, if
// `extensions` is empty); '-' is standard output where `stdout_ok`.
CLI::Validator output_file(std::vector<std::string> extensions, bool stdout_ok = false) {
  std::string desc = "FILE";
  return CLI::Validator(
      [extensions, stdout_ok](std::string& value) -> std::string {
        if (stdout_ok && value == "-") return {};
        const std::filesystem::path p(value);
        if (p.filename().empty()) return "'" + value + "' names a folder, not a file";
        std::error_code ec;
        if (std::filesystem::is_directory(p, ec)) return "'" + value + "' is a folder, not a file";
        const std::filesystem::path dir = p.parent_path();
        if (!dir.empty() && !std::filesystem::is_directory(dir, ec))
          return "cannot write '" + value + "': the folder '" + dir.string() + "' does not exist";
        if (extensions.empty()) return {};
        std::string ext = p.extension().string();
        for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
        for (const std::string& e : extensions)
          if (ext == e) return {};
        std::string list;
        for (const std::string& e : extensions) list += (list.empty() ? "" : ", ") + e;
        return "cannot write '" + value + "': the extension must be " + list;
      },
      desc);
}

// Levenshtein distance, for the nearest subcommand to a mistyped one.
std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

}  // namespace

int main(int argc, char** argv) {
  using namespace sectornav::tools;
  // SIGINT and SIGTERM stop commands cleanly (a robot is stopped and closed).
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  CLI::App app{"sectornav: a testbed for sonar-based indoor navigation with scannable sectors"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("sectornav ") + program_version());
  app.set_help_all_flag("--help-all", "Help for every subcommand");

  SectorsOptions sectors_opt;
  CLI::App* sectors = app.add_subcommand(
      "sectors", "Compute the features, visibility regions and scannable sectors of a scenario");
  sectors->add_option("scenario", sectors_opt.scenario, "Scenario file (YAML)")->required();
  sectors->add_option("--max-range", sectors_opt.max_range,
                      "Override sonar.max_range (in the scenario's unit)");
  sectors->add_option("--png", sectors_opt.png, "Write a picture of the sectors")
      ->check(output_file({".png"}));
  sectors
      ->add_option("--geojson", sectors_opt.geojson,
                   "Write features, visibility regions and sectors (metres)")
      ->check(output_file({".geojson", ".json"}));
  sectors
      ->add_option("--json", sectors_opt.json, "Write the summary as JSON ('-': standard output)")
      ->check(output_file({}, true));
  sectors->add_flag("--reference", sectors_opt.reference,
                    "Use the paper's Fig. 4 Boolean-operation overlay instead of the sweep");

  SweepOptions sweep_opt;
  CLI::App* sweep =
      app.add_subcommand("sweep", "Sectors against sonar max range, as in the paper's Fig. 11");
  sweep->add_option("scenario", sweep_opt.scenario, "Scenario file (YAML)")->required();
  sweep->add_option("--max-range", sweep_opt.ranges, "Comma-separated max ranges (scenario unit)")
      ->delimiter(',')
      ->required();
  sweep->add_option("--csv", sweep_opt.csv, "Write the table as CSV")->check(output_file({}));
  sweep->add_option("--png", sweep_opt.png, "Write the figure")->check(output_file({".png"}));
  sweep->add_option("--json", sweep_opt.json, "Write the table as JSON ('-': standard output)")
      ->check(output_file({}, true));

  ScanOptions scan_opt;
  CLI::App* scan = app.add_subcommand(
      "scan", "Place the simulated robot at a true pose and do one 360-degree sonar scan");
  scan->add_option("scenario", scan_opt.scenario, "Scenario file (YAML)")->required();
  scan->add_option("--pose", scan_opt.pose,
                   "X,Y,HEADING (scenario unit, degrees): the true pose (sim, required) or the "
                   "initial odometry pose (arcos; default robot.start)")
      ->delimiter(',')
      ->expected(3);
  scan->add_option("--steps", scan_opt.steps, "Stops per turn (0: continuous rotation)")
      ->capture_default_str();
  scan->add_flag("--no-noise", scan_opt.no_noise,
                 "No sonar noise or dropouts, no random wheel slip");
  scan->add_option("--seed", scan_opt.seed, "Override sim.seed");
  scan->add_option("--json", scan_opt.json, "Write the readings as JSON ('-': standard output)")
      ->check(output_file({}, true));

  DriveOptions drive_opt;
  CLI::App* drive = app.add_subcommand(
      "drive", "UMBmark-style square drive by odometry; reports the true end-position error");
  drive->add_option("scenario", drive_opt.scenario, "Scenario file (YAML)")->required();
  drive->add_option("--square", drive_opt.square, "Side of the square (scenario unit)")->required();
  drive->add_option("--laps", drive_opt.laps, "Laps per direction")->capture_default_str();
  drive->add_option("--direction", drive_opt.direction, "cw, ccw or both")->capture_default_str();
  drive->add_flag("--no-noise", drive_opt.no_noise, "No random wheel slip or sonar noise");
  drive->add_option("--seed", drive_opt.seed, "Override sim.seed");
  drive->add_option("--json", drive_opt.json, "Write the result as JSON ('-': standard output)")
      ->check(output_file({}, true));

  ServeArcosOptions serve_opt;
  CLI::App* serve = app.add_subcommand(
      "serve-arcos", "Run the simulation in real time as an ARCOS robot (TCP or pseudo-terminal)");
  serve->add_option("scenario", serve_opt.scenario, "Scenario file (YAML)")->required();
  serve->add_option("--tcp", serve_opt.tcp, "Listen on HOST:PORT (default 127.0.0.1:8101)");
  serve->add_flag("--pty", serve_opt.pty, "Serve on a new pseudo-terminal and print its path");
  serve
      ->add_option("--watchdog", serve_opt.watchdog_s,
                   "Stop the robot after this many seconds without a command")
      ->capture_default_str();
  serve->add_option("--sip-ms", serve_opt.sip_ms, "SIP cycle, ms")
      ->capture_default_str()
      ->check(CLI::Range(10.0, 255.0));
  serve
      ->add_option("--latency-ms", serve_opt.latency_ms,
                   "Delay between a command's arrival and its effect, ms")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 5000.0));
  serve
      ->add_option("--jitter-ms", serve_opt.jitter_ms,
                   "Uniform jitter of the latency, +- ms (commands stay in order)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 5000.0));
  serve->add_option("--drop", serve_opt.drop, "Probability that a packet is lost (each way)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 0.5));
  serve
      ->add_option("--corrupt", serve_opt.corrupt,
                   "Probability that a packet has a flipped bit (each way)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 0.5));
  serve->add_option("--subtype", serve_opt.subtype,
                    "amigo or amigo-sh (default: robot.subtype of the scenario, else amigo)");
  serve->add_flag("--no-noise", serve_opt.no_noise, "No sonar noise or dropouts, no random slip");
  serve->add_option("--seed", serve_opt.seed, "Override sim.seed");

  LocalizeOptions loc_opt;
  CLI::App* loc = app.add_subcommand(
      "localize", "One simulated scan at a true pose, one localization from a belief");
  loc->add_option("scenario", loc_opt.scenario, "Scenario file (YAML)")->required();
  loc->add_option("--true", loc_opt.truth, "X,Y,HEADING of the robot (scenario unit, degrees)")
      ->delimiter(',')
      ->expected(3)
      ->required();
  loc->add_option("--believed", loc_opt.believed,
                  "X,Y,HEADING the robot believes (required unless --global)")
      ->delimiter(',')
      ->expected(3);
  loc->add_option("--sigma", loc_opt.sigma,
                  "SX,SY,SHEADING of the belief (unit, unit, degrees; required unless --global)")
      ->delimiter(',')
      ->expected(3);
  loc->add_flag("--global", loc_opt.global,
                "No belief: global localization from the sectors, confirmed by scans after "
                "probe moves");
  loc->add_option("--scans", loc_opt.scans, "--global: scans at most")->capture_default_str();
  loc->add_option("--method", loc_opt.method,
                  "sectors (the paper's localizer), mcl (particle filter, sector model), "
                  "mcl-raycast (particle filter, ray casting), mcl-field (particle filter, "
                  "likelihood field, as AMCL) or ekf")
      ->check(CLI::IsMember({"sectors", "mcl", "mcl-raycast", "mcl-field", "ekf"}))
      ->capture_default_str();
  loc->add_option("--seed", loc_opt.seed, "Override sim.seed");
  loc->add_option("--json", loc_opt.json, "Write the result as JSON ('-': standard output)")
      ->check(output_file({}, true));

  EvalLocalizeOptions eval_opt;
  CLI::App* eval = app.add_subcommand(
      "eval-localize", "Localization methods side by side on random true poses and beliefs");
  eval->add_option("scenario", eval_opt.scenario, "Scenario file (YAML)")->required();
  eval->add_option("--trials", eval_opt.trials, "Number of random true poses")
      ->check(CLI::Range(1, 1000000))
      ->capture_default_str();
  eval->add_option("--methods", eval_opt.methods,
                   "Comma-separated: sectors, ekf, mcl, mcl-raycast, mcl-field (default: all "
                   "five); with --global: global-sectors (default), global-mcl-field (5000 "
                   "particles uniform over the free space, on the same scans and moves)")
      ->delimiter(',')
      ->check(CLI::IsMember({"sectors", "mcl", "mcl-raycast", "mcl-field", "ekf", "global-sectors",
                             "global-mcl-field"}));
  eval->add_option("--sigma", eval_opt.sigma,
                   "SX,SY,SHEADING of the beliefs (scenario unit, degrees; default 0.15 m, 5 deg)")
      ->delimiter(',')
      ->expected(3);
  eval->add_option("--min-visibility", eval_opt.min_visibility,
                   "Only true poses in sectors of at least this visibility number")
      ->capture_default_str();
  eval->add_flag("--unknown-in-view", eval_opt.unknown_in_view,
                 "Only true poses that see an unknown obstacle within sonar range");
  eval->add_option("--seed", eval_opt.seed, "Override sim.seed (poses, beliefs, noise)");
  eval->add_option("--csv", eval_opt.csv, "Write the table as CSV")->check(output_file({}));
  eval->add_option("--trials-csv", eval_opt.trials_csv,
                   "Write one row per trial and method (poses, sector, kind, errors, matches)");
  eval->add_option("--json", eval_opt.json, "Write the table as JSON ('-': standard output)")
      ->check(output_file({}, true));
  eval->add_flag("--global", eval_opt.global,
                 "Global localization from no prior (method global-sectors): hypotheses from "
                 "the sectors, confirmed by scans after probe moves");
  eval->add_option("--scans", eval_opt.scans, "--global: scans at most per trial")
      ->capture_default_str();

  PlanOptions plan_opt;
  CLI::App* plan = app.add_subcommand(
      "plan", "The roadmap, its sector weighting and the path from start to goal, without driving");
  plan->add_option("scenario", plan_opt.scenario, "Scenario file (YAML)")->required();
  plan->add_option("--seed", plan_opt.seed, "Override sim.seed (and the roadmap's seed)");
  plan->add_option("--png", plan_opt.png, "Draw the sectors, roadmap and path to a PNG")
      ->check(output_file({".png"}));
  plan->add_option("--json", plan_opt.json, "Write the roadmap and path as JSON ('-': stdout)")
      ->check(output_file({}, true));

  RunOptions run_opt;
  CLI::App* run = app.add_subcommand(
      "run", "One navigation run: plan, drive to localizable subgoals, scan, localize, repeat");
  run->add_option("scenario", run_opt.scenario, "Scenario file (YAML)")->required();
  run->add_option("--seed", run_opt.seed, "Override sim.seed");
  run->add_option("--start", run_opt.start,
                  "unknown: the navigator does not take robot.start; it localizes globally "
                  "(up to 3 scans with probe moves) before it plans");
  run->add_option("--strategy", run_opt.strategy,
                  "sectors, fixed-interval or dead-reckoning (default: navigator.strategy)");
  run->add_flag("--no-noise", run_opt.no_noise, "No sonar noise or dropouts, no random slip");
  run->add_option("--json", run_opt.json, "Write the run record as JSON ('-': standard output)")
      ->check(output_file({}, true));
  run->add_option("--video", run_opt.video,
                  "Write an MP4 video (H.264) of the run in simulated time")
      ->check(output_file({".mp4"}));
  run->add_option("--fps", run_opt.fps, "Frames per second of the video (default video.fps, 30)");
  run->add_option("--speed", run_opt.speed,
                  "Simulated seconds per second of video (default video.speed, 10)");
  run->add_option("--size", run_opt.size,
                  "WIDTHxHEIGHT of the video (default video.size, 1280x720)");
  run->add_option("--png", run_opt.png, "Write the final frame as PNG")
      ->check(output_file({".png"}));
  run->add_option("--png-at", run_opt.png_at,
                  "With --png: write the frame at this robot time (s, as the frames' t) instead");
  run->add_flag("--no-sectors", run_opt.no_sectors, "Do not tint the sectors in the video");
  run->add_option("--set", run_opt.sets,
                  "KEY=VALUE: a scenario key from the command line, as batch --set with one "
                  "value (repeatable; replays a run of a parameter study)");
  BatchOptions batch_opt;
  CLI::App* batch = app.add_subcommand(
      "batch", "Every scenario x strategy x seed run in parallel worker processes, with records");
  batch->add_option("scenarios", batch_opt.scenarios, "Scenario files (YAML)");
  batch->add_option("--resume", batch_opt.resume,
                    "A study folder: run only its tasks without a record (after an interruption "
                    "or a lost node), with the options it was made with");
  batch->add_option("--seeds", batch_opt.seeds, "Seeds per scenario and strategy")
      ->capture_default_str();
  batch->add_option("--first-seed", batch_opt.first_seed, "The first seed")->capture_default_str();
  batch->add_option("--jobs", batch_opt.jobs, "Worker processes")->capture_default_str();
  batch->add_option("--shard", batch_opt.shard,
                    "K/M: run only the K-th of M slices (job arrays; outputs concatenate)");
  batch
      ->add_option("--strategies", batch_opt.strategies,
                   "sectors, fixed-interval, dead-reckoning (default: each scenario's)")
      ->delimiter(',');
  batch
      ->add_option("--set", batch_opt.sets,
                   "KEY=V1,V2,...: a parameter study, every value of the scenario key "
                   "(slip.friction, sonar.max_incidence, world.movers.0.speed) its own group; "
                   "repeat for every combination")
      ->take_all()
      ->expected(1)
      ->allow_extra_args(false);
  batch->add_option("--start", batch_opt.start,
                    "unknown: every run localizes globally first (as run --start unknown)");
  batch->add_option("--out", batch_opt.out, "Output directory (required unless --resume)");
  batch
      ->add_option("--video-every", batch_opt.video_every,
                   "Write a video of every N-th seed of each scenario and strategy (0: none)")
      ->capture_default_str();
  batch->add_flag("--video-failures", batch_opt.video_failures,
                  "Write a video of every run that did not succeed (run again from its seed)");
  batch->add_option("--success-error", batch_opt.success_error_m,
                    "A run succeeds within this true final error, metres (default 3 in)");
  batch->add_flag(
      "--slurm", batch_opt.slurm,
      "Write DIR/batch.sbatch, a Slurm job array of --shards shards, instead of running");
  batch->add_flag("--parallel", batch_opt.parallel,
                  "Write DIR/batch.parallel, one command line per shard for GNU parallel");
  batch->add_flag("--submit", batch_opt.submit, "With --slurm: submit the script with sbatch");
  batch->add_option("--shards", batch_opt.shards, "Shards of --slurm or --parallel");
  batch->add_option("--time", batch_opt.time_limit, "--slurm: time limit of a shard")
      ->capture_default_str();
  batch->add_option("--mem", batch_opt.mem, "--slurm: memory of a shard")->capture_default_str();
  batch
      ->add_option("--cpus-per-task", batch_opt.cpus_per_task,
                   "--slurm, --parallel: CPUs (worker processes) of a shard")
      ->capture_default_str();

  ImportMapOptions import_opt;
  CLI::App* import_map = app.add_subcommand(
      "import-map",
      "A MobileRobots/MobileSim .map or a ROS map_server map as a scenario (docs/maps.md)");
  import_map->add_option("file", import_opt.file, "The map: FILE.map (ArMap) or FILE.yaml (ROS)")
      ->required();
  import_map->add_option("--out", import_opt.out, "The scenario to write (YAML)")
      ->required()
      ->check(output_file({".yaml", ".yml"}));
  import_map->add_option("--units", import_opt.units, "Units of the scenario: m, cm, mm, inch, ft")
      ->capture_default_str();
  import_map
      ->add_option("--resolution", import_opt.resolution_m,
                   "Raster cell of the map's lines and points, m (a ROS map keeps its own)")
      ->capture_default_str();
  import_map
      ->add_option("--close", import_opt.close_m,
                   "Gaps narrower than this are closed, m (the robot cannot pass them)")
      ->capture_default_str();
  import_map
      ->add_option("--simplify", import_opt.simplify_m,
                   "Douglas-Peucker tolerance, m: a straight wall becomes one wall")
      ->capture_default_str();
  import_map
      ->add_option("--min-area", import_opt.min_area_m2,
                   "Obstacles smaller than this are dropped, m^2 (stray points)")
      ->capture_default_str();
  import_map
      ->add_option("--start", import_opt.start,
                   "X,Y,H: the start, in --units and degrees (default: the map's RobotHome, "
                   "else Dock)")
      ->delimiter(',');
  import_map
      ->add_option("--goal", import_opt.goal,
                   "X,Y: the goal, in --units (default: the map's first Goal, else the "
                   "reachable point farthest from the start)")
      ->delimiter(',');
  import_map->add_option("--name", import_opt.name, "The scenario's name (default: the file's)");
  ExportMapOptions export_opt;
  CLI::App* export_map = app.add_subcommand(
      "export-map", "A scenario as a MobileRobots ArMap for MobileSim and AMRISim");
  export_map->add_option("scenario", export_opt.scenario, "Scenario file (YAML)")->required();
  export_map->add_option("--out", export_opt.out, "The map to write (FILE.map)")
      ->required()
      ->check(output_file({".map"}));
  export_map->add_flag("--with-unknown", export_opt.with_unknown,
                       "Also the world's obstacles, as Sim.BoxObstacle boxes");

  ReportOptions report_opt;
  MergeOptions merge_opt;
  CLI::App* merge = app.add_subcommand(
      "merge", "Shard folders of one study (batch --shard K/M) into one study folder");
  merge->add_option("dirs", merge_opt.dirs, "Shard folders")->required();
  merge->add_option("--out", merge_opt.out, "Output directory")->required();
  CLI::App* report = app.add_subcommand(
      "report", "A self-contained HTML page of a batch: summary, success, errors, videos");
  report->add_option("dir", report_opt.dir, "Batch output directory (with runs.jsonl)")->required();
  report->add_option("more", report_opt.more_dirs,
                     "More shard folders: DIR and these are the shards of one study, merged");
  report->add_option("--out", report_opt.out, "HTML file to write")
      ->check(output_file({".html", ".htm"}))
      ->capture_default_str();
  report->add_option("--success-error", report_opt.success_error_m,
                     "A run succeeds within this true final error, metres (default 3 in)");

  for (auto [sub, b] : {std::pair{scan, &scan_opt.backend}, std::pair{drive, &drive_opt.backend},
                        std::pair{run, &run_opt.backend}}) {
    sub->add_option("--backend", b->backend, "sim (in-process simulator) or arcos")
        ->capture_default_str();
    sub->add_option("--connect", b->connect, "ARCOS robot: tcp:HOST:PORT or serial:DEVICE[:BAUD]");
    sub->add_option("--subtype", b->subtype,
                    "ARCOS robot subtype, amigo or amigo-sh (default: as the robot reports)");
    sub->add_flag("--place-robot", b->place_robot,
                  "ARCOS simulator: move the simulated robot to the start (SIM_SET_POSE) first");
  }

  // A mistyped subcommand is told the nearest one, not "a subcommand is required".
  if (argc > 1 && argv[1][0] != '-') {
    const std::string given = argv[1];
    std::string nearest;
    std::size_t best = std::string::npos;
    for (const CLI::App* s : app.get_subcommands([](CLI::App*) { return true; })) {
      if (s->get_name() == given) {
        best = 0;
        nearest.clear();
        break;
      }
      const std::size_t d = edit_distance(given, s->get_name());
      if (d < best) best = d, nearest = s->get_name();
    }
    if (!nearest.empty()) {
      std::cerr << "sectornav: unknown subcommand '" << given << "'";
      if (best <= 3) std::cerr << "; did you mean '" << nearest << "'?";
      std::cerr << " ('sectornav --help' lists them)\n";
      return 2;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;
  }
  try {
    if (*sectors) return run_sectors(sectors_opt);
    if (*sweep) return run_sweep(sweep_opt);
    if (*scan) return run_scan(scan_opt);
    if (*drive) return run_drive(drive_opt);
    if (*serve) return run_serve_arcos(serve_opt);
    if (*loc) return run_localize(loc_opt);
    if (*eval) return run_eval_localize(eval_opt);
    if (*plan) return run_plan(plan_opt);
    if (*run) return run_run(run_opt);
    if (*batch) {
      batch_opt.command.assign(argv, argv + argc);
      return run_batch(batch_opt);
    }
    if (*report) return run_report(report_opt);
    if (*merge) return run_merge(merge_opt);
    if (*import_map) return run_import_map(import_opt);
    if (*export_map) return run_export_map(export_opt);
  } catch (const sectornav::ScenarioError& e) {
    std::cerr << e.what() << "\n";
    return 2;
  } catch (const UsageError& e) {
    std::cerr << "sectornav: " << e.what() << "\n";
    return 2;
  } catch (const IoError& e) {
    std::cerr << "sectornav: " << e.what() << "\n";
    return kExitIo;
  } catch (const sectornav::robot::RobotError& e) {
    std::cerr << "sectornav: robot: " << e.what() << "\n";
    return 1;
  } catch (const sectornav::robot::TransportError& e) {
    std::cerr << "sectornav: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "sectornav: " << e.what() << "\n";
    return 1;
  }
  return 2;
}
