#pragma once
// The subcommands of the sectornav program.

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "scenario/scenario.hpp"
#include "sectornav/robot/robot.hpp"

namespace sectornav::tools {

/// Bad usage or input found after parsing (exit status 2).
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};
/// An output that cannot be written (exit status kExitIo).
struct IoError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Exit statuses (docs/runs.md): 0 every run reached its goal; 1 a run did
/// not (or a robot link failed); 2 bad usage or input; 3 an output could not
/// be written or a batch worker died; 130 interrupted (SIGINT, SIGTERM).
inline constexpr int kExitFailedRun = 1;
inline constexpr int kExitUsage = 2;
inline constexpr int kExitIo = 3;
inline constexpr int kExitInterrupted = 130;

struct SectorsOptions {
  std::string scenario;
  std::optional<double> max_range;
  std::string png, geojson, json;
  bool reference = false;
};
int run_sectors(const SectorsOptions& o);

struct SweepOptions {
  std::string scenario;
  std::vector<double> ranges;
  std::string csv, png, json;
};
int run_sweep(const SweepOptions& o);

/// Which robot a command drives (`--backend`, `--connect`, `--subtype`).
struct BackendOptions {
  std::string backend = "sim";  // sim or arcos
  std::string connect;          // tcp:HOST:PORT or serial:DEVICE[:BAUD]
  std::string subtype;          // amigo or amigo-sh; empty: what the robot reports
  bool place_robot = false;     // ARCOS simulator: SIM_SET_POSE to the start first
};

struct ScanOptions {
  BackendOptions backend;
  std::string scenario;
  std::vector<double> pose;  // x, y (scenario unit), heading (deg)
  int steps = 60;            // 0: continuous
  bool no_noise = false;
  std::optional<std::uint64_t> seed;
  std::string json;
};
int run_scan(const ScanOptions& o);
/// Progress of a scan in real time on standard error (hardware backends).
std::function<void(int, int)> scan_progress(robot::Robot& robot);
/// Ends the progress line, if one is open.
void end_progress();

struct DriveOptions {
  BackendOptions backend;
  std::string scenario;
  double square = 0.0;  // side, scenario unit
  int laps = 1;
  std::string direction = "both";  // cw, ccw or both
  bool no_noise = false;
  std::optional<std::uint64_t> seed;
  std::string json;
};
int run_drive(const DriveOptions& o);

struct ServeArcosOptions {
  std::string scenario;
  std::string tcp;  // HOST:PORT; default 127.0.0.1:8101
  bool pty = false;
  double watchdog_s = 2.0;
  double sip_ms = 100.0;                     // SIP cycle
  double latency_ms = 0.0, jitter_ms = 0.0;  // command latency and its jitter
  double drop = 0.0, corrupt = 0.0;          // packet fault probabilities
  std::string subtype;                       // empty: the scenario's robot.subtype, else amigo
  bool no_noise = false;
  std::optional<std::uint64_t> seed;
};
int run_serve_arcos(const ServeArcosOptions& o);

struct LocalizeOptions {
  std::string scenario;
  std::vector<double> truth, believed, sigma;  // scenario unit and degrees
  std::string method = "sectors";
  std::optional<std::uint64_t> seed;
  std::string json;
  bool global = false;  // no belief: global localization with probe moves
  int scans = 3;        // --global: scans at most
};
int run_localize(const LocalizeOptions& o);

struct EvalLocalizeOptions {
  std::string scenario;
  int trials = 100;
  std::vector<std::string> methods;  // none: all tracking methods, or global-sectors with --global
  std::vector<double> sigma;  // SX,SY,SHEADING (unit, unit, deg); default 0.15 m, 0.15 m, 5 deg
  int min_visibility = 0;
  bool unknown_in_view = false;  // only poses that see an unknown obstacle within range
  std::optional<std::uint64_t> seed;
  std::string csv, json;
  std::string trials_csv;  // one row per trial and method
  bool global = false;     // global localization (method global-sectors), no prior
  int scans = 3;           // --global: scans at most, with probe moves between
};
int run_eval_localize(const EvalLocalizeOptions& o);

struct PlanOptions {
  std::string scenario;
  std::optional<std::uint64_t> seed;
  std::string png, json;
};
int run_plan(const PlanOptions& o);

struct RunOptions {
  BackendOptions backend;
  std::string scenario;
  std::optional<std::uint64_t> seed;
  std::string strategy;  // empty: navigator.strategy of the scenario
  bool no_noise = false;
  std::string json;
  std::string video, png;            // MP4 of the run, PNG of its final frame
  std::optional<double> png_at;      // ...or of the frame at this robot time, s
  std::optional<double> fps, speed;  // override video.fps, video.speed
  std::string size;                  // WxH, overrides video.size
  bool no_sectors = false;           // video.sectors: false
  std::string start;                 // "unknown": global localization first
  std::vector<std::string> sets;     // KEY=VALUE: scenario keys from the command line
};
int run_run(const RunOptions& o);

struct ImportMapOptions {
  std::string file;  // an ArMap .map or a ROS map_server YAML
  std::string out;   // the scenario to write
  std::string units = "m";
  double resolution_m = 0.025;
  double close_m = 0.4;
  double simplify_m = 0.05;
  double min_area_m2 = 0.02;
  std::vector<double> start;  // X,Y,H in `units` and degrees
  std::vector<double> goal;   // X,Y in `units`
  std::string name;           // default: the file's stem
};
/// sectornav import-map: a map from the field as a scenario (docs/maps.md).
int run_import_map(const ImportMapOptions& o);

struct ExportMapOptions {
  std::string scenario;
  std::string out;  // FILE.map
  bool with_unknown = false;
};
/// sectornav export-map: a scenario as a MobileRobots ArMap.
int run_export_map(const ExportMapOptions& o);

/// "0.1.0 (COMMIT)": the project's version and the git commit it was built
/// from ("-dirty" with uncommitted changes; "no git" outside a clone).
const char* program_version();

struct BatchOptions {
  std::vector<std::string> scenarios;
  int seeds = 10;
  std::uint64_t first_seed = 1;
  int jobs = 1;
  std::string shard;                    // K/M
  std::vector<std::string> strategies;  // empty: each scenario's navigator.strategy
  std::string out;
  int video_every = 0;
  bool video_failures = false;  // a video of every run that did not succeed
  double success_error_m = 3 * 0.0254;
  std::vector<std::string> sets;     // KEY=V1,V2,...: each value its own group (every combination)
  std::string start;                 // "unknown": every run localizes globally first
  std::vector<std::string> command;  // the command line, recorded in DIR/study.json
  std::string resume;                // a study folder: run only its tasks without a record
  // Instead of running: a job script of `shards` shards, each its own folder
  // DIR/shard-K (merge them with `sectornav merge`).
  bool slurm = false;     // DIR/batch.sbatch, a Slurm job array (with `submit`: sbatch it)
  bool parallel = false;  // DIR/batch.parallel, one command line per shard (GNU parallel)
  bool submit = false;
  int shards = 0;
  std::string time_limit = "01:00:00";  // #SBATCH --time
  std::string mem = "2G";               // #SBATCH --mem
  int cpus_per_task = 2;                // #SBATCH --cpus-per-task (and each shard's --jobs)
};
int run_batch(const BatchOptions& o);

struct MergeOptions {
  std::vector<std::string> dirs;  // shard folders of one study
  std::string out;
  bool quiet = false;  // no table on standard output
};
/// Shard folders of one study into one: records in task order, the CSVs
/// recomputed, videos linked; refuses (UsageError) what does not make one study.
int run_merge(const MergeOptions& o);

struct ReportOptions {
  std::string dir;                     // a batch output directory...
  std::vector<std::string> more_dirs;  // ...or, with these, shard folders of one study
  std::string out = "report.html";
  double success_error_m = 3 * 0.0254;
};
int run_report(const ReportOptions& o);

/// Loads a scenario for the simulator: `no_noise` switches off every random
/// part (the systematic errors stay), `seed` overrides sim.seed.
/// `sets`: "KEY=VALUE" scenario keys applied by the loader (run --set);
/// throws UsageError for one without "=".
Scenario load_for_sim(const std::string& path, bool no_noise, std::optional<std::uint64_t> seed,
                      const std::vector<std::string>& sets = {});
/// The robot a command drives: the in-process simulator placed at `start`,
/// or an ARCOS robot whose odometry starts at `start`. Throws UsageError.
std::unique_ptr<robot::Robot> make_robot(const Scenario& sc, const BackendOptions& b,
                                         const Pose2& start);
/// The JSON name of an echo source (wall, corner, unknown_obstacle, ghost, none).
const char* source_name(robot::EchoSource s);

/// Runs one of the Python scripts of tools/ ($SECTORNAV_PYTHON, else the
/// system's python3, which has matplotlib); returns its exit status.
int run_python(const std::string& script, const std::vector<std::string>& args);

/// Runs a program (searched in PATH) without a shell; returns its exit
/// status, 127 when it cannot be started, -1 when it was killed by a signal.
int run_command(const std::vector<std::string>& argv);

/// Set by SIGINT and SIGTERM; long-running commands stop cleanly when it is.
std::atomic<bool>& interrupted();

/// A number with `precision` digits after the point, for text meant for people.
std::string fixed(double v, int precision);
/// A word for the shell, in single quotes where it needs them.
std::string shell_word(const std::string& w);

/// Writes text to a file, or to standard output for "-". Throws UsageError.
void write_text(const std::string& path, const std::string& text);

}  // namespace sectornav::tools
