// sectornav batch: every scenario x strategy x seed run in worker processes,
// one JSON Lines record per run, a per-run CSV and an aggregate table.
#include <poll.h>
#include <sys/wait.h>
#include <unistd.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <regex>
#include <set>
#include <sstream>

#include "backends/robots.hpp"
#include "batch/study.hpp"

#include "backends/run_exec.hpp"
#include "batch/run_stats.hpp"
#include "cli/common.hpp"
#include "sectornav/core/length_text.hpp"
#include "sectornav/nav/navigator.hpp"

namespace sectornav::tools {

using nlohmann::json;
namespace fs = std::filesystem;

namespace {

struct Task {
  std::size_t index = 0;     // Global index over every scenario x values x strategy x seed.
  std::size_t scenario = 0;  // Into the loaded scenarios: file x values of --set.
  std::size_t variant = 0;   // Which values of --set (0 without --set).
  std::string strategy;      // Empty: the scenario's.
  std::uint64_t seed = 0;
  std::size_t seed_index = 0;  // 0 for the first seed.
};

// One combination of the values of --set: what is put into each scenario.
struct Variant {
  std::vector<ScenarioOverride> set;
  json values = json::object();  // key -> the value as a number, a boolean or text
  std::string tag;               // for file names: "v1", "v2", ...
};

// A value of --set as the records carry it: a number where it reads as one.
json value_of(const std::string& text) {
  if (text == "true" || text == "false") return text == "true";
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size() || !std::isfinite(v) ||
      text.find_first_of("xXpP") != std::string::npos)
    return text;
  // Whole numbers written without a point or exponent stay whole (5, not 5.0).
  if (text.find_first_of(".eE") == std::string::npos && std::abs(v) < 9007199254740992.0)
    return static_cast<std::int64_t>(v);
  return v;
}

// "KEY=V1,V2,...": the key and its values, split at the commas outside
// brackets, braces and quotes (a value may be a YAML list: [1, 2, 0]).
std::pair<std::string, std::vector<std::string>> parse_set(const std::string& text) {
  const std::size_t eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw UsageError(
        "--set must be KEY=V1,V2,... (a scenario key path such as slip.friction), "
        "got '" +
        text + "'");
  const std::string key = text.substr(0, eq);
  std::vector<std::string> values;
  std::string cur;
  int depth = 0;
  char quote = 0;
  const auto trimmed = [](const std::string& v) {
    const std::size_t a = v.find_first_not_of(" \t"), b = v.find_last_not_of(" \t");
    return a == std::string::npos ? std::string() : v.substr(a, b - a + 1);
  };
  for (const char c : text.substr(eq + 1)) {
    if (quote) {
      if (c == quote) quote = 0;
    } else if (c == '"' || c == '\'') {
      quote = c;
    } else if (c == '[' || c == '{') {
      ++depth;
    } else if (c == ']' || c == '}') {
      --depth;
    } else if (c == ',' && depth == 0) {
      values.push_back(trimmed(cur));
      cur.clear();
      continue;
    }
    cur += c;
  }
  values.push_back(trimmed(cur));
  for (const std::string& v : values)
    if (v.empty()) throw UsageError("--set " + text + ": an empty value");
  return {key, values};
}

// Every combination of the values of `sets`, the first --set varying
// slowest; one empty variant without --set.
std::vector<Variant> variants_of(const std::vector<std::string>& sets) {
  std::vector<Variant> out(1);
  std::set<std::string> keys;
  for (const std::string& text : sets) {
    const auto [key, values] = parse_set(text);
    if (!keys.insert(key).second) throw UsageError("--set " + key + " is given twice");
    std::vector<Variant> next;
    for (const Variant& v : out)
      for (const std::string& value : values) {
        Variant w = v;
        w.set.push_back({key, value});
        w.values[key] = value_of(value);
        next.push_back(std::move(w));
      }
    out = std::move(next);
  }
  for (std::size_t i = 0; i < out.size(); ++i)
    out[i].tag = sets.empty() ? "" : "v" + std::to_string(i + 1);
  return out;
}

std::string record_path(const fs::path& dir, std::size_t index) {
  char name[32];
  std::snprintf(name, sizeof name, "%07zu.json", index);
  return (dir / "runs" / name).string();
}

// What a worker needs besides its tasks.
struct WorkDef {
  fs::path dir;
  int video_every = 0;
  bool video_failures = false;
  double success_error_m = 0.0;
  int global_scans = 0;
};

// The record without what differs between two runs of one seed (wall time).
json comparable(json record) {
  record.erase("wall_time_s");
  record.erase("video");
  return record;
}

// Runs `tasks` one after the other in this process; reports each on `fd`.
void work(const std::vector<Scenario>& scenarios, const std::vector<Variant>& variants,
          const std::vector<Task>& tasks, const WorkDef& w, int fd) {
  for (const Task& t : tasks) {
    if (interrupted()) return;
    Scenario sc = scenarios[t.scenario];
    sc.sim.seed = t.seed;
    json line;
    try {
      apply_strategy(sc, t.strategy);
      VideoOutput video;
      video.def = sc.video;
      const std::string& tag = variants[t.variant].tag;
      video.mp4 =
          (w.dir / "videos" /
           (sc.name + (tag.empty() ? "" : "-" + tag) + "-" +
            nav::strategy_name(sc.navigator.strategy) + "-" + std::to_string(t.seed) + ".mp4"))
              .string();
      // Every video_every-th seed of each scenario and strategy gets a video.
      const bool every =
          w.video_every > 0 && t.seed_index % static_cast<std::size_t>(w.video_every) == 0;
      const RunOutcome r = execute_run(sc, BackendOptions{}, nullptr, false,
                                       every ? &video : nullptr, w.global_scans);
      line = run_summary(sc, r);
      if (every) {
        line["video"] = fs::relative(video.mp4, w.dir).string();
      } else if (w.video_failures && !run_succeeded(line, w.success_error_m) && !interrupted()) {
        // Run again from its seed, now with a video: the same run, bit for
        // bit (the record says so if it ever were not).
        const RunOutcome again =
            execute_run(sc, BackendOptions{}, nullptr, false, &video, w.global_scans);
        line["video"] = fs::relative(video.mp4, w.dir).string();
        if (comparable(run_summary(sc, again)) != comparable(line)) line["video_differs"] = true;
      }
    } catch (const std::exception& e) {
      line = {{"scenario", sc.name},
              {"file", sc.source},
              {"seed", t.seed},
              {"strategy", t.strategy},
              {"reached", false},
              {"reason", std::string("error: ") + e.what()},
              {"final_true_error_m", nullptr}};
    }
    // A run that the interruption cut short is no result: no record.
    if (interrupted()) return;
    if (!variants[t.variant].set.empty()) line["set"] = variants[t.variant].values;
    line["task"] = t.index;
    const std::string path = record_path(w.dir, t.index);
    {
      std::ofstream out(path + ".part");
      out << line.dump() << "\n";
    }
    fs::rename(path + ".part", path);
    const char ok = line["reached"].get<bool>() ? 'y' : 'n';
    if (::write(fd, &ok, 1) != 1) return;
  }
}

// "K/M" with 1 <= K <= M.
bool parse_shard(const std::string& text, int& k, int& m) {
  char slash = 0;
  std::istringstream in(text);
  return (in >> k >> slash >> m) && slash == '/' && in.eof() && m >= 1 && k >= 1 && k <= m;
}

// FNV-1a over a file's bytes: tells a scenario file that changed.
std::string file_hash(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw UsageError("cannot open " + path);
  std::uint64_t h = 1469598103934665603ull;
  char c;
  while (in.get(c)) {
    h ^= static_cast<unsigned char>(c);
    h *= 1099511628211ull;
  }
  char buf[20];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

// How the study was made (DIR/study.json): what --resume repeats and checks.
json study_of(const BatchOptions& o) {
  json files = json::array();
  for (const std::string& f : o.scenarios) files.push_back({{"file", f}, {"fnv1a", file_hash(f)}});
  return {{"made_by", "sectornav batch"},
          {"version", program_version()},
          {"command", o.command},
          {"scenarios", files},
          {"set", o.sets},
          {"start", o.start},
          {"strategies", o.strategies},
          {"seeds", o.seeds},
          {"first_seed", o.first_seed},
          {"shard", o.shard},
          {"video_every", o.video_every},
          {"video_failures", o.video_failures},
          {"success_error_m", o.success_error_m}};
}

// The options of the study in `dir`, for --resume; a scenario file that
// changed since is refused.
BatchOptions resumed(const std::string& dir, int jobs) {
  const fs::path file = fs::path(dir) / "study.json";
  std::ifstream in(file);
  if (!in) throw UsageError("--resume: " + file.string() + " not found (not a batch folder?)");
  json j;
  try {
    j = json::parse(in);
  } catch (const json::exception& e) {
    throw UsageError("--resume: " + file.string() + ": " + e.what());
  }
  BatchOptions o;
  try {
    for (const json& f : j.at("scenarios")) {
      const std::string path = f.at("file").get<std::string>();
      if (file_hash(path) != f.at("fnv1a").get<std::string>())
        throw UsageError("--resume: " + path + " changed since the study in " + dir + " began");
      o.scenarios.push_back(path);
    }
    o.sets = j.value("set", std::vector<std::string>{});
    o.start = j.value("start", std::string());
    o.strategies = j.at("strategies").get<std::vector<std::string>>();
    o.seeds = j.at("seeds").get<int>();
    o.first_seed = j.at("first_seed").get<std::uint64_t>();
    o.shard = j.at("shard").get<std::string>();
    o.video_every = j.at("video_every").get<int>();
    o.video_failures = j.value("video_failures", false);
    o.success_error_m = j.at("success_error_m").get<double>();
    const std::string made_by = j.value("version", std::string("an unknown version"));
    if (made_by != program_version())
      throw UsageError("--resume: the study in " + dir + " was made by sectornav " + made_by +
                       ", this is " + program_version() +
                       "; its runs and new ones would not be comparable");
  } catch (const json::exception& e) {
    throw UsageError("--resume: " + file.string() + ": " + e.what());
  }
  o.out = dir;
  o.jobs = jobs;
  o.command = j.value("command", std::vector<std::string>{});
  return o;
}

// A whole record of task `index` (a run that finished).
bool has_record(const fs::path& dir, std::size_t index) {
  std::ifstream in(record_path(dir, index));
  std::string text;
  if (!in || !std::getline(in, text)) return false;
  try {
    const json r = json::parse(text);
    return r.value("task", std::size_t{0}) == index && r.contains("reached");
  } catch (const json::exception&) {
    return false;
  }
}

std::string csv_field(const json& v) {
  if (v.is_null()) return "";
  if (v.is_string()) {
    std::string s = v.get<std::string>();
    std::string out = "\"";
    for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
    return out + "\"";
  }
  if (v.is_boolean()) return v.get<bool>() ? "1" : "0";
  if (v.is_number_float()) {
    std::ostringstream o;
    o.precision(9);
    o << v.get<double>();
    return o.str();
  }
  return v.dump();
}

// Writes runs.jsonl (the lines as they are), summary.csv (with its header
// when `header`) and aggregate.csv in `dir`, and prints the table; returns
// how many runs did not reach the goal.
std::size_t write_outputs(const fs::path& dir, const std::vector<std::string>& lines,
                          double success_error_m, bool header, bool quiet = false) {
  std::ofstream jsonl(dir / "runs.jsonl");
  std::ofstream csv(dir / "summary.csv");
  const std::vector<std::string> cols{"scenario",
                                      "file",
                                      "strategy",
                                      "seed",
                                      "reached",
                                      "reason",
                                      "final_true_error_m",
                                      "final_believed_error_m",
                                      "path_length_m",
                                      "iterations",
                                      "precise",
                                      "relaxed",
                                      "failed",
                                      "collisions_known",
                                      "sim_time_s",
                                      "wall_time_s",
                                      "video",
                                      "collisions_unknown",
                                      "collisions_mover",
                                      "contact_known_s",
                                      "contact_unknown_s",
                                      "max_penetration_known_m",
                                      "max_penetration_unknown_m",
                                      "global_scans",
                                      "relocalizations"};
  // Parameter values (batch --set) go in one column per key, after the rest.
  GroupedRuns groups;
  std::vector<json> records;
  records.reserve(lines.size());
  for (const std::string& text : lines) {
    records.push_back(json::parse(text));
    groups.add(records.back(), success_error_m);
  }
  const std::vector<std::string> keys = groups.set_keys();
  const auto value_at = [](const json& values, const std::string& key) {
    return values.is_object() && values.contains(key) ? csv_field(values[key]) : std::string();
  };
  if (header) {
    for (std::size_t i = 0; i < cols.size(); ++i) csv << (i ? "," : "") << cols[i];
    for (const std::string& k : keys) csv << "," << k;
    csv << "\n";
  }
  std::size_t not_reached = 0;
  for (std::size_t n = 0; n < lines.size(); ++n) {
    const json& r = records[n];
    jsonl << lines[n] << "\n";
    not_reached += !r.value("reached", false);
    json flat = r;
    if (r.contains("localizations"))
      for (const char* k : {"precise", "relaxed", "failed"}) flat[k] = r["localizations"][k];
    for (std::size_t i = 0; i < cols.size(); ++i)
      csv << (i ? "," : "") << (flat.contains(cols[i]) ? csv_field(flat[cols[i]]) : "");
    for (const std::string& k : keys) csv << "," << value_at(r.value("set", json()), k);
    csv << "\n";
  }
  std::ofstream agg(dir / "aggregate.csv");
  agg << "scenario,strategy,runs,reached,success,collided,median_error_m,p95_error_m,max_error_m,"
         "mean_localizations,mean_sim_time_s,collided_unknown,mean_contact_known_s,"
         "mean_contact_unknown_s";
  for (const std::string& k : keys) agg << "," << k;
  agg << "\n";
  // The values' column, as wide as its longest label.
  int set_width = 0;
  for (const GroupedRuns::Group& gr : groups.groups())
    if (!gr.set.empty()) set_width = std::max(set_width, static_cast<int>(gr.set.size()) + 1);
  if (set_width > 0) set_width = std::max(set_width, 7);
  // Lengths in the scenarios' unit (metres when they differ).
  const LengthUnit unit = study_unit(records);
  const std::string median_head = std::string("median_err_") + unit_name(unit);
  const std::string p95_head = std::string("p95_err_") + unit_name(unit);
  const int err_width = std::max(11, length_decimals(unit) + 7);
  if (!quiet)
    std::printf("%-16s %-15s %-*s%5s %8s %8s %-14s %8s %*s %*s %8s %8s\n", "scenario", "strategy",
                set_width, set_width ? "values" : "", "runs", "reached", "success", "(95% Wilson)",
                "collided", err_width, median_head.c_str(), err_width, p95_head.c_str(), "locs",
                "sim_s");
  for (const std::size_t i : groups.order()) {
    const GroupedRuns::Group& gr = groups.groups()[i];
    const RunGroup& g = gr.stats;
    const double max_err =
        g.error_m.empty() ? std::nan("") : *std::max_element(g.error_m.begin(), g.error_m.end());
    if (!quiet) {
      const auto [lo, hi] = wilson_interval(g.succeeded, g.runs);
      char ci[32];
      std::snprintf(ci, sizeof ci, "[%.1f, %.1f]", 100 * lo, 100 * hi);
      const int d = length_decimals(unit);
      std::printf("%-16s %-15s %-*s%5d %7.1f%% %7.1f%% %-14s %8d %*.*f %*.*f %8.1f %8.1f\n",
                  gr.scenario.c_str(), gr.strategy.c_str(), set_width, gr.set.c_str(), g.runs,
                  100.0 * g.reached / g.runs, 100.0 * g.succeeded / g.runs, ci, g.collided,
                  err_width, d + 1, sample_quantile(g.error_m, 0.5) / metres_per(unit), err_width,
                  d + 1, sample_quantile(g.error_m, 0.95) / metres_per(unit), mean(g.localizations),
                  mean(g.sim_s));
    }
    agg << gr.scenario << "," << gr.strategy << "," << g.runs << "," << g.reached << ","
        << g.succeeded << "," << g.collided << "," << sample_quantile(g.error_m, 0.5) << ","
        << sample_quantile(g.error_m, 0.95) << "," << max_err << "," << mean(g.localizations) << ","
        << mean(g.sim_s) << "," << g.collided_unknown << "," << mean(g.contact_known_s) << ","
        << mean(g.contact_unknown_s);
    for (const std::string& k : keys) agg << "," << value_at(gr.values, k);
    agg << "\n";
  }
  if (!quiet)
    std::printf(
        "success: reached, no contact with a known wall, at most one contact with an unknown "
        "obstacle of at most %.1f s, true final error <= %s\n",
        kBriefContactS, format_length(success_error_m, unit).c_str());
  if (!jsonl || !csv || !agg) throw IoError("cannot write the outputs in " + dir.string());
  return not_reached;
}

// The job script of --slurm or --parallel: the batch's own command, one
// shard per array task or line, each into DIR/shard-K.
int write_job_script(const BatchOptions& o) {
  if (o.slurm == o.parallel) throw UsageError("choose one of --slurm and --parallel");
  if (o.shards < 1) throw UsageError("--slurm and --parallel need --shards M with M >= 1");
  if (!o.shard.empty()) throw UsageError("--shard is set by the job script; do not give it");
  if (!o.resume.empty()) throw UsageError("--resume runs a study; it makes no job script");
  if (o.cpus_per_task < 1) throw UsageError("--cpus-per-task must be at least 1");
  if (o.submit && !o.slurm) throw UsageError("--submit goes with --slurm");
  const std::regex time_re("^([0-9]+-)?[0-9]+(:[0-9]{2}){0,2}$");
  if (!std::regex_match(o.time_limit, time_re))
    throw UsageError("--time must be a Slurm time (MM, HH:MM:SS or D-HH:MM:SS), got '" +
                     o.time_limit + "'");
  if (!std::regex_match(o.mem, std::regex("^[0-9]+[KMGT]?$")))
    throw UsageError("--mem must be a Slurm size such as 2G or 500M, got '" + o.mem + "'");
  std::error_code ec;
  const fs::path dir = fs::absolute(o.out);
  fs::create_directories(dir, ec);
  if (ec) throw IoError("cannot create " + dir.string() + ": " + ec.message());
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw IoError("cannot find this program's path: " + ec.message());
  // The command, common to every shard (absolute paths: jobs start elsewhere).
  std::string common = shell_word(exe.string()) + " batch";
  for (const std::string& f : o.scenarios) common += " " + shell_word(fs::absolute(f).string());
  common += " --seeds " + std::to_string(o.seeds) + " --first-seed " + std::to_string(o.first_seed);
  if (!o.strategies.empty()) {
    std::string list;
    for (const std::string& st : o.strategies) list += (list.empty() ? "" : ",") + st;
    common += " --strategies " + shell_word(list);
  }
  for (const std::string& set : o.sets) common += " --set " + shell_word(set);
  if (!o.start.empty()) common += " --start " + shell_word(o.start);
  if (o.video_every > 0) common += " --video-every " + std::to_string(o.video_every);
  if (o.video_failures) common += " --video-failures";
  char err[32];
  std::snprintf(err, sizeof err, "%.17g", o.success_error_m);
  common += std::string(" --success-error ") + err;
  const std::string m = std::to_string(o.shards);
  const std::string merge = shell_word(exe.string()) + " merge " +
                            shell_word((dir / "shard-").string()) + "* --out " +
                            shell_word((dir / "study").string());
  if (o.slurm) {
    const fs::path script = dir / "batch.sbatch";
    std::ofstream out(script);
    out << "#!/bin/bash\n"
        << "# A Slurm job array written by sectornav batch --slurm: shard K of " << m
        << " runs as array task K\n"
        << "# into " << (dir / "shard-K").string() << ". When all are done:\n"
        << "#   " << merge << "\n"
        << "#SBATCH --job-name=sectornav-batch\n"
        << "#SBATCH --array=1-" << m << "\n"
        << "#SBATCH --time=" << o.time_limit << "\n"
        << "#SBATCH --mem=" << o.mem << "\n"
        << "#SBATCH --cpus-per-task=" << o.cpus_per_task << "\n"
        << "#SBATCH --output=" << (dir / "slurm-%A_%a.out").string() << "\n"
        << "set -euo pipefail\n"
        << "K=${SLURM_ARRAY_TASK_ID:?run by sbatch as a job array (or set SLURM_ARRAY_TASK_ID)}\n"
        << "exec " << common << " --jobs ${SLURM_CPUS_PER_TASK:-" << o.cpus_per_task << "}"
        << " --shard \"$((K))/" << m << "\" --out " << shell_word((dir / "shard-").string())
        << "\"$((K))\"\n";
    if (!out) throw IoError("cannot write " + script.string());
    out.close();
    fs::permissions(script, fs::perms::owner_exec | fs::perms::group_exec, fs::perm_options::add,
                    ec);
    std::printf("wrote %s (%s shards); when they are done: %s\n", script.string().c_str(),
                m.c_str(), merge.c_str());
    if (o.submit) {
      std::fflush(stdout);
      const int rc = run_command({"sbatch", script.string()});
      if (rc != 0) {
        const std::string why = rc == 127 ? "sbatch could not be started (is Slurm installed?)"
                                : rc < 0  ? "sbatch was killed by a signal"
                                          : "sbatch exited with status " + std::to_string(rc);
        std::fprintf(stderr, "batch: the job array was not submitted: %s; the script is %s\n",
                     why.c_str(), script.string().c_str());
        return kExitIo;
      }
    }
    return 0;
  }
  const fs::path list = dir / "batch.parallel";
  std::ofstream out(list);
  for (int k = 1; k <= o.shards; ++k)
    out << common << " --jobs " << o.cpus_per_task << " --shard " << k << "/" << m << " --out "
        << shell_word((dir / ("shard-" + std::to_string(k))).string()) << "\n";
  if (!out) throw IoError("cannot write " + list.string());
  std::printf(
      "wrote %s (%s shards): parallel < %s (add --sshloginfile HOSTS for several machines); "
      "then: %s\n",
      list.string().c_str(), m.c_str(), list.string().c_str(), merge.c_str());
  return 0;
}

// The options' own checks (the scenarios are read after them); the shard
// as K of M.
void check_options(const BatchOptions& o, const BatchOptions& given, int& shard_k, int& shard_m) {
  if (!given.resume.empty() && (!given.scenarios.empty() || !given.out.empty()))
    throw UsageError(
        "--resume DIR takes the study's own scenarios, options and folder; give no "
        "scenarios and no --out");
  if (o.scenarios.empty()) throw UsageError("batch needs at least one scenario file");

  if (o.seeds < 1) throw UsageError("--seeds must be at least 1");
  if (o.jobs < 1) throw UsageError("--jobs must be at least 1");
  if (o.video_every < 0) throw UsageError("--video-every must be 0 (none) or positive");
  if (o.out.empty()) throw UsageError("--out DIR is required");
  if (!o.start.empty() && o.start != "unknown")
    throw UsageError("--start takes 'unknown' (every run localizes globally first), got '" +
                     o.start + "'");
  shard_k = shard_m = 1;
  if (!o.shard.empty() && !parse_shard(o.shard, shard_k, shard_m))
    throw UsageError("--shard must be K/M with 1 <= K <= M, got '" + o.shard + "'");
  for (const std::string& s : o.strategies)
    if (!s.empty() && !nav::parse_strategy(s))
      throw UsageError("--strategies: unknown strategy '" + s +
                       "' (expected sectors, fixed-interval or dead-reckoning)");
}

// Every scenario x values of --set x strategy x seed, and of them the tasks
// of shard K of M.
std::vector<Task> shard_tasks(const BatchOptions& o, std::size_t scenarios, std::size_t variants,
                              int shard_k, int shard_m) {
  std::vector<std::string> strategies = o.strategies;
  if (strategies.empty()) strategies.push_back("");
  std::vector<Task> all;
  for (std::size_t s = 0; s < scenarios; ++s)
    for (const std::string& st : strategies)
      for (int k = 0; k < o.seeds; ++k)
        all.push_back({all.size(), s, s % variants, st,
                       o.first_seed + static_cast<std::uint64_t>(k), static_cast<std::size_t>(k)});
  std::vector<Task> mine;
  for (const Task& t : all)
    if (static_cast<int>(t.index % static_cast<std::size_t>(shard_m)) == shard_k - 1)
      mine.push_back(t);
  return mine;
}

// The study's folder made ready: the tasks still to run (a new study starts
// clean; a resumed one keeps every whole record and runs only the tasks
// without one) and study.json written.
std::vector<Task> prepare_folder(const fs::path& dir, const std::vector<Task>& mine,
                                 const BatchOptions& o, const BatchOptions& given) {
  std::error_code ec;
  fs::create_directories(dir / "runs", ec);
  if (!ec && (o.video_every > 0 || o.video_failures)) fs::create_directories(dir / "videos", ec);
  if (ec) throw UsageError("cannot create " + (dir / "runs").string() + ": " + ec.message());
  std::vector<Task> todo;
  for (const Task& t : mine) {
    if (!given.resume.empty() && has_record(dir, t.index)) continue;
    fs::remove(record_path(dir, t.index), ec);
    todo.push_back(t);
  }
  // A resumed study keeps how it was made and adds how it was resumed.
  json made = study_of(o);
  if (!given.resume.empty()) {
    std::ifstream in(dir / "study.json");
    made = json::parse(in);
    made["resumed_by"].push_back(given.command);
  }
  std::ofstream study(dir / "study.json");
  study << made.dump(2) << "\n";
  if (!study) throw IoError("cannot write " + (dir / "study.json").string());
  return todo;
}

// Worker processes for `todo`: task i goes to worker i mod `jobs`; each
// writes one byte per finished run to `fd` ('y' when reached).
std::vector<pid_t> start_workers(const std::vector<Scenario>& scenarios,
                                 const std::vector<Variant>& variants,
                                 const std::vector<Task>& todo, int jobs, const WorkDef& def,
                                 const int pipe_fd[2]) {
  std::vector<pid_t> workers;
  std::cout.flush();
  std::cerr.flush();
  for (int j = 0; j < jobs; ++j) {
    std::vector<Task> share;
    for (std::size_t i = static_cast<std::size_t>(j); i < todo.size();
         i += static_cast<std::size_t>(jobs))
      share.push_back(todo[i]);
    const pid_t pid = ::fork();
    if (pid < 0) throw std::runtime_error("cannot start a worker process");
    if (pid == 0) {
      ::close(pipe_fd[0]);
      int status = 0;
      try {
        work(scenarios, variants, share, def, pipe_fd[1]);
      } catch (...) {
        status = 1;
      }
      ::close(pipe_fd[1]);
      std::fflush(nullptr);
      ::_exit(status);
    }
    workers.push_back(pid);
  }
  return workers;
}

// Follows the workers' news on `fd` until they close it, with progress (a
// bar on a terminal, plain lines otherwise), and reaps them; true when a
// worker failed.
bool watch_workers(int fd, const std::vector<pid_t>& workers, std::size_t runs,
                   std::chrono::steady_clock::time_point t0) {
  const bool tty = ::isatty(STDERR_FILENO) == 1;
  std::size_t done = 0, failures = 0, last_line = 0;
  char c;
  bool forwarded = false;
  while (true) {
    // Waits for a worker's news a fifth of a second at a time, so that an
    // interruption of this process alone (SIGINT to its pid) reaches the
    // workers too: each finishes nothing more and records nothing cut short.
    pollfd pfd{fd, POLLIN, 0};
    const int ready = ::poll(&pfd, 1, 200);
    if (interrupted() && !forwarded) {
      forwarded = true;
      for (const pid_t pid : workers) ::kill(pid, SIGINT);
    }
    if (ready == 0 || (ready < 0 && errno == EINTR)) continue;
    if (ready < 0 || ::read(fd, &c, 1) != 1) break;
    ++done;
    if (c != 'y') ++failures;
    const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double left = el / static_cast<double>(done) * static_cast<double>(runs - done);
    if (tty) {
      const int width = 30;
      const int fill = static_cast<int>(width * done / runs);
      std::fprintf(stderr, "\r[%s%s] %zu/%zu runs, %zu not reached, %.0f s left   ",
                   std::string(static_cast<std::size_t>(fill), '#').c_str(),
                   std::string(static_cast<std::size_t>(width - fill), '.').c_str(), done, runs,
                   failures, left);
    } else if (done == runs || done - last_line >= std::max<std::size_t>(1, runs / 20)) {
      std::fprintf(stderr,
                   "batch: %zu/%zu runs done, %zu not reached, %.0f s elapsed, %.0f s left\n", done,
                   runs, failures, el, left);
      last_line = done;
    }
  }
  if (tty) std::fprintf(stderr, "\n");
  bool worker_failed = false;
  for (const pid_t pid : workers) {
    int status = 0;
    ::waitpid(pid, &status, 0);
    worker_failed = worker_failed || !WIFEXITED(status) || WEXITSTATUS(status) != 0;
  }
  return worker_failed;
}

}  // namespace

int run_batch(const BatchOptions& given) {
  const BatchOptions o = given.resume.empty() ? given : resumed(given.resume, given.jobs);
  int shard_k = 1, shard_m = 1;
  check_options(o, given, shard_k, shard_m);
  // Every scenario is read with every value of --set before any run starts:
  // a bad file, key or value stops the batch at once.
  const std::vector<Variant> variants = variants_of(o.sets);
  std::vector<Scenario> scenarios;
  for (const std::string& f : o.scenarios)
    for (const Variant& v : variants) scenarios.push_back(load_scenario(f, v.set));
  if (o.slurm || o.parallel) return write_job_script(o);

  const std::vector<Task> mine =
      shard_tasks(o, scenarios.size(), variants.size(), shard_k, shard_m);
  const fs::path dir(o.out);
  const std::vector<Task> todo = prepare_folder(dir, mine, o, given);

  const int jobs = std::min<int>(o.jobs, static_cast<int>(std::max<std::size_t>(1, todo.size())));
  int pipe_fd[2];
  if (::pipe(pipe_fd) != 0) throw std::runtime_error("cannot create a pipe");
  const WorkDef def{dir, o.video_every, o.video_failures, o.success_error_m,
                    o.start.empty() ? 0 : nav::Navigator::kStartAnywhereScans};
  const std::vector<pid_t> workers = start_workers(scenarios, variants, todo, jobs, def, pipe_fd);
  ::close(pipe_fd[1]);
  const auto t0 = std::chrono::steady_clock::now();
  const bool worker_failed = watch_workers(pipe_fd[0], workers, todo.size(), t0);
  ::close(pipe_fd[0]);

  // Outputs in task order, whatever the number of workers.
  std::vector<std::string> lines;
  std::size_t missing = 0;
  for (const Task& t : mine) {
    std::ifstream in(record_path(dir, t.index));
    std::string text;
    if (!in || !std::getline(in, text)) {
      ++missing;
      continue;
    }
    lines.push_back(std::move(text));
  }
  const std::size_t not_reached = write_outputs(dir, lines, o.success_error_m, shard_k == 1);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("%zu runs in %.1f s with %d worker(s)%s\n", lines.size(), wall, jobs,
              o.shard.empty() ? "" : (", shard " + o.shard).c_str());
  if (interrupted()) {
    std::fprintf(stderr,
                 "batch: interrupted after %zu of %zu runs; the rest have no record "
                 "(sectornav batch --resume %s runs them)\n",
                 mine.size() - missing, mine.size(), dir.string().c_str());
    return kExitInterrupted;
  }
  if (missing || worker_failed) {
    std::fprintf(stderr, "batch: %zu run(s) left no record%s\n", missing,
                 worker_failed ? "; a worker failed" : "");
    return kExitIo;
  }
  return not_reached ? kExitFailedRun : 0;
}

namespace {

// One shard folder of a study, read for merge.
struct ShardFolder {
  std::string dir;
  json study;
  int k = 1, m = 1;
  std::map<std::size_t, std::string> records;  // task -> its line
  std::vector<std::string> videos;             // the records' videos, relative to `dir`
};

ShardFolder read_shard(const std::string& dir) {
  ShardFolder f;
  f.dir = dir;
  const fs::path study = fs::path(dir) / "study.json";
  std::ifstream in(study);
  if (!in) throw UsageError(dir + ": no study.json (not a batch folder)");
  try {
    f.study = json::parse(in);
  } catch (const json::exception& e) {
    throw UsageError(study.string() + ": " + e.what());
  }
  const std::string shard = f.study.value("shard", std::string());
  if (!shard.empty() && !parse_shard(shard, f.k, f.m))
    throw UsageError(study.string() + ": bad shard '" + shard + "'");
  const fs::path runs = fs::path(dir) / "runs.jsonl";
  std::ifstream r(runs, std::ios::binary);
  if (!r) throw UsageError(dir + ": no runs.jsonl");
  const std::string text((std::istreambuf_iterator<char>(r)), std::istreambuf_iterator<char>());
  std::size_t line_no = 0, at = 0;
  while (at < text.size()) {
    ++line_no;
    const std::size_t end = text.find('\n', at);
    const std::string where = runs.string() + ":" + std::to_string(line_no);
    if (end == std::string::npos)
      throw UsageError(where + ": torn last line (no newline: the shard did not finish writing)");
    const std::string line = text.substr(at, end - at);
    at = end + 1;
    json rec;
    try {
      rec = json::parse(line);
    } catch (const json::exception& e) {
      throw UsageError(where + ": not a whole record: " + e.what());
    }
    if (!rec.contains("task") || !rec["task"].is_number_unsigned())
      throw UsageError(where + ": a record without its task index");
    const std::size_t task = rec["task"].get<std::size_t>();
    if (task % static_cast<std::size_t>(f.m) != static_cast<std::size_t>(f.k - 1))
      throw UsageError(where + ": task " + std::to_string(task) + " is not of shard " + shard);
    if (!f.records.emplace(task, line).second)
      throw UsageError(where + ": task " + std::to_string(task) + " repeated");
    if (rec.contains("video") && rec["video"].is_string())
      f.videos.push_back(rec["video"].get<std::string>());
  }
  return f;
}

// The study without its shard and the commands that ran it: what every
// shard of one study shares.
json whole_study(json study) {
  for (const char* k : {"shard", "command", "resumed_by", "merged_from"}) study.erase(k);
  return study;
}

}  // namespace

int run_merge(const MergeOptions& o) {
  if (o.dirs.empty()) throw UsageError("merge needs shard folders");
  if (o.out.empty()) throw UsageError("--out DIR is required");
  std::vector<ShardFolder> shards;
  for (const std::string& d : o.dirs) shards.push_back(read_shard(d));
  const json study = whole_study(shards.front().study);
  const int m = shards.front().m;
  std::map<int, const ShardFolder*> by_k;
  for (const ShardFolder& f : shards) {
    if (f.study.value("version", "") != study.value("version", ""))
      throw UsageError("shards made by different versions: " + shards.front().dir + " by " +
                       study.value("version", "an unknown version") + ", " + f.dir + " by " +
                       f.study.value("version", "an unknown version"));
    if (whole_study(f.study) != study || f.m != m)
      throw UsageError("shards of different studies: " + shards.front().dir + " and " + f.dir +
                       " (their study.json differ)");
    const auto [it, fresh] = by_k.emplace(f.k, &f);
    if (!fresh)
      throw UsageError("shard " + std::to_string(f.k) + "/" + std::to_string(m) +
                       " is repeated: " + it->second->dir + " and " + f.dir);
  }
  std::string absent;
  for (int k = 1; k <= m; ++k)
    if (!by_k.count(k))
      absent += (absent.empty() ? "" : ", ") + std::to_string(k) + "/" + std::to_string(m);
  if (!absent.empty()) throw UsageError("missing shard(s) " + absent);

  // Every task of the study, from the one shard that holds it.
  std::size_t per_scenario = 0, seeds = 0;
  std::vector<std::string> files, strategies;
  std::vector<Variant> variants;
  try {
    for (const json& f : study.at("scenarios")) files.push_back(f.at("file").get<std::string>());
    strategies = study.at("strategies").get<std::vector<std::string>>();
    seeds = study.at("seeds").get<std::size_t>();
    variants = variants_of(study.value("set", std::vector<std::string>{}));
  } catch (const json::exception& e) {
    throw UsageError(shards.front().dir + "/study.json: " + e.what());
  }
  // Tasks run over files, then values of --set, then strategies, then seeds.
  per_scenario = std::max<std::size_t>(1, strategies.size()) * seeds;
  const std::size_t total = files.size() * variants.size() * per_scenario;
  const std::uint64_t first_seed = study.value("first_seed", std::uint64_t{1});
  std::vector<std::string> lines;
  std::string missing;
  std::size_t n_missing = 0;
  for (std::size_t task = 0; task < total; ++task) {
    const ShardFolder& f = *by_k.at(static_cast<int>(task % static_cast<std::size_t>(m)) + 1);
    const auto it = f.records.find(task);
    if (it != f.records.end()) {
      lines.push_back(it->second);
      continue;
    }
    if (++n_missing <= 10) {
      const std::size_t s = task / per_scenario, j = task % per_scenario;
      const std::string strategy = strategies.empty() ? "" : strategies[j / seeds];
      std::string values;
      for (const ScenarioOverride& set : variants[s % variants.size()].set)
        values += " " + set.text();
      missing += "\n  task " + std::to_string(task) + ": " + files[s / variants.size()] + values +
                 (strategy.empty() ? "" : " " + strategy) + " seed " +
                 std::to_string(first_seed + j % seeds) + " (in " + f.dir + ")";
    }
  }
  if (n_missing)
    throw UsageError(std::to_string(n_missing) + " of " + std::to_string(total) +
                     " runs are missing (sectornav batch --resume SHARD runs them):" + missing +
                     (n_missing > 10 ? "\n  ..." : ""));
  const fs::path out(o.out);
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec) throw IoError("cannot create " + out.string() + ": " + ec.message());
  // Videos: linked from the merged folder under the same relative names.
  for (const ShardFolder& f : shards)
    for (const fs::path rel : f.videos) {
      fs::create_directories((out / rel).parent_path(), ec);
      fs::remove(out / rel, ec);
      fs::create_symlink(fs::absolute(fs::path(f.dir) / rel), out / rel, ec);
      if (ec) throw IoError("cannot link " + (out / rel).string() + ": " + ec.message());
    }
  json merged = study;
  merged["shard"] = "";
  merged["merged_from"] = o.dirs;
  {
    std::ofstream st(out / "study.json");
    st << merged.dump(2) << "\n";
    if (!st) throw IoError("cannot write " + (out / "study.json").string());
  }
  write_outputs(out, lines, study.value("success_error_m", 3 * 0.0254), true);
  std::printf("%zu runs from %zu shards in %s\n", lines.size(), shards.size(),
              out.string().c_str());
  return 0;
}

}  // namespace sectornav::tools
