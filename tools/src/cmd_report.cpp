// sectornav report: a self-contained HTML page of a batch directory — the
// summary table, success per scenario and strategy, error distributions
// (PNG plots from tools/report_plots.py, embedded), links to the videos.
#include <sys/wait.h>
#include <unistd.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "commands.hpp"
#include "run_stats.hpp"

#ifndef SECTORNAV_TOOLS_DIR
#define SECTORNAV_TOOLS_DIR "tools"
#endif

namespace sectornav::tools {

using nlohmann::json;
namespace fs = std::filesystem;

namespace {

std::string html_escape(const std::string& s) {
  std::string out;
  for (const char c : s) {
    switch (c) {
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '&':
        out += "&amp;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string base64(const std::string& bytes) {
  static const char* t = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned v = (unsigned char)bytes[i] << 16 | (unsigned char)bytes[i + 1] << 8 |
                       (unsigned char)bytes[i + 2];
    out += {t[v >> 18], t[(v >> 12) & 63], t[(v >> 6) & 63], t[v & 63]};
  }
  if (i + 1 == bytes.size()) {
    const unsigned v = (unsigned char)bytes[i] << 16;
    out += {t[v >> 18], t[(v >> 12) & 63], '=', '='};
  } else if (i + 2 == bytes.size()) {
    const unsigned v = (unsigned char)bytes[i] << 16 | (unsigned char)bytes[i + 1] << 8;
    out += {t[v >> 18], t[(v >> 12) & 63], t[(v >> 6) & 63], '='};
  }
  return out;
}

std::string read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

// The Python with matplotlib: $SECTORNAV_PYTHON, else the system's.
std::string python() {
  if (const char* p = std::getenv("SECTORNAV_PYTHON")) return p;
  return fs::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
}

// Runs a command without a shell; returns its exit status.
int run_command(const std::vector<std::string>& argv) {
  const pid_t pid = ::fork();
  if (pid < 0) return -1;
  if (pid == 0) {
    std::vector<char*> args;
    for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    ::execvp(args[0], args.data());
    ::_exit(127);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

int run_python(const std::string& script, const std::vector<std::string>& args) {
  std::vector<std::string> argv{python(), (fs::path(SECTORNAV_TOOLS_DIR) / script).string()};
  argv.insert(argv.end(), args.begin(), args.end());
  return run_command(argv);
}

namespace {

std::string num(double v, int precision) {
  if (std::isnan(v)) return "–";
  std::ostringstream o;
  o.setf(std::ios::fixed);
  o.precision(precision);
  o << v;
  return o.str();
}

// How the study was made, from its study.json (none: "").
std::string provenance(const fs::path& dir) {
  std::ifstream in(dir / "study.json");
  if (!in) return "";
  json st;
  try {
    st = json::parse(in);
  } catch (const json::exception&) {
    return "";
  }
  std::ostringstream h;
  h << "<h2>How the study was made</h2>\n<table>\n";
  const auto row = [&](const std::string& what, const std::string& value) {
    h << "<tr><th class=l>" << what << "</th><td class=l><code>" << html_escape(value)
      << "</code></td></tr>\n";
  };
  const auto words = [](const json& argv) {
    std::string line;
    if (argv.is_array())
      for (const json& w : argv) line += (line.empty() ? "" : " ") + w.get<std::string>();
    return line;
  };
  row("program", "sectornav " + st.value("version", std::string("(version not recorded)")));
  if (st.contains("command")) row("command", words(st["command"]));
  if (st.contains("resumed_by"))
    for (const json& c : st["resumed_by"]) row("resumed by", words(c));
  if (st.contains("merged_from")) row("merged from", words(st["merged_from"]));
  if (st.contains("scenarios"))
    for (const json& f : st["scenarios"])
      row("scenario",
          f.value("file", std::string()) + "  (FNV-1a " + f.value("fnv1a", std::string()) + ")");
  if (st.contains("set"))
    for (const json& v : st["set"]) row("--set", v.get<std::string>());
  h << "</table>\n";
  return h.str();
}

}  // namespace

int run_report(const ReportOptions& o) {
  // Shard folders of one study: merged (checked as `merge` checks them) into
  // a folder of their own for this report, whose video links lead to the shards.
  fs::path merged;
  if (!o.more_dirs.empty()) {
    MergeOptions m;
    m.dirs.push_back(o.dir);
    m.dirs.insert(m.dirs.end(), o.more_dirs.begin(), o.more_dirs.end());
    merged = fs::temp_directory_path() / ("sectornav_report_study_" + std::to_string(::getpid()));
    fs::remove_all(merged);
    m.out = merged.string();
    m.quiet = true;
    run_merge(m);
  }
  struct Cleanup {
    fs::path p;
    ~Cleanup() {
      std::error_code ec;
      if (!p.empty()) fs::remove_all(p, ec);
    }
  } cleanup{merged};
  const fs::path dir = merged.empty() ? fs::path(o.dir) : merged;
  const fs::path runs_path = dir / "runs.jsonl";
  std::ifstream in(runs_path);
  if (!in)
    throw UsageError("cannot open " + runs_path.string() + " (is " + o.dir +
                     " a batch output directory?)");
  std::vector<json> runs;
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    if (line.empty()) continue;
    try {
      runs.push_back(json::parse(line));
    } catch (const json::parse_error& e) {
      throw UsageError(runs_path.string() + ":" + std::to_string(n) + ":" + std::to_string(e.byte) +
                       ": not a JSON record");
    }
    if (!runs.back().is_object() || !runs.back().contains("scenario") ||
        !runs.back().contains("reached"))
      throw UsageError(runs_path.string() + ":" + std::to_string(n) +
                       ":1: a run record needs 'scenario' and 'reached'");
  }
  if (runs.empty()) throw UsageError(runs_path.string() + " holds no runs");

  // Plots: PNGs from the matplotlib script, embedded as data URIs.
  const fs::path plots =
      fs::temp_directory_path() / ("sectornav_report_" + std::to_string(::getpid()));
  fs::create_directories(plots);
  const std::string script = (fs::path(SECTORNAV_TOOLS_DIR) / "report_plots.py").string();
  const int rc = run_command({python(), script, runs_path.string(), plots.string(),
                              std::to_string(o.success_error_m), std::to_string(kBriefContactS)});
  if (rc != 0) {
    fs::remove_all(plots);
    throw std::runtime_error("the plotting script " + script + " failed (exit status " +
                             std::to_string(rc) + "); it needs python3 with matplotlib " +
                             "(Debian: python3-matplotlib), or set SECTORNAV_PYTHON");
  }

  // Per scenario, strategy and parameter values: the statistics and up to six videos.
  GroupedRuns groups;
  std::map<std::size_t, std::vector<std::pair<std::uint64_t, std::string>>> videos;
  std::map<std::string, int> reasons;
  for (const json& r : runs) {
    const std::size_t g = groups.add(r, o.success_error_m);
    const bool reached = r.value("reached", false);
    if (r.contains("video") && r["video"].is_string())
      videos[g].emplace_back(r.value("seed", std::uint64_t{0}), r["video"].get<std::string>());
    if (!reached) ++reasons[r.value("reason", std::string("?")).substr(0, 60)];
  }
  const bool with_values = !groups.set_keys().empty();
  const auto group_name = [&](std::size_t i) {
    const GroupedRuns::Group& g = groups.groups()[i];
    return g.scenario + ", " + g.strategy + (g.set.empty() ? "" : ", " + g.set);
  };

  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>sectornav report: "
    << html_escape(o.dir) << "</title>\n<style>body{font-family:sans-serif;max-width:1100px;"
    << "margin:2em auto;color:#222}table{border-collapse:collapse}td,th{border:1px solid #ccc;"
    << "padding:4px 8px;text-align:right}th{background:#f3f3f3}td.l,th.l{text-align:left}"
    << "img{max-width:100%}</style></head><body>\n";
  h << "<h1>sectornav batch report</h1>\n<p>" << runs.size() << " runs from <code>"
    << html_escape(runs_path.string()) << "</code>. A run <b>succeeds</b> when it reached the goal "
    << "without touching a known wall, with at most one contact with an unknown obstacle of at "
    << "most " << num(kBriefContactS, 1) << " s, and ends within "
    << num(o.success_error_m * 100, 1)
    << " cm of the goal (true position). Contacts are counted from the physics at every "
       "step.</p>\n";
  h << provenance(dir);
  h << "<h2>Summary</h2>\n<table><tr><th class=l>scenario</th><th "
       "class=l>strategy</th>"
    << (with_values ? "<th class=l>values (--set)</th>" : "") << "<th>runs</th>"
    << "<th>reached</th><th>success</th><th>runs touching a known wall</th>"
    << "<th>runs touching an unknown obstacle</th><th>time touching (s per run: known, "
       "unknown)</th><th>median error (cm)</th>"
    << "<th>95th percentile (cm)</th><th>max (cm)</th><th>localizations per run</th>"
    << "<th>simulated time per run (s)</th></tr>\n";
  for (const std::size_t i : groups.order()) {
    const GroupedRuns::Group& gr = groups.groups()[i];
    const RunGroup& g = gr.stats;
    h << "<tr><td class=l>" << html_escape(gr.scenario) << "</td><td class=l>"
      << html_escape(gr.strategy) << "</td>"
      << (with_values ? "<td class=l>" + html_escape(gr.set) + "</td>" : "") << "<td>" << g.runs
      << "</td><td>" << num(100.0 * g.reached / g.runs, 1) << " %</td><td><b>"
      << num(100.0 * g.succeeded / g.runs, 1) << " %</b></td><td>" << g.collided << "</td><td>"
      << g.collided_unknown << "</td><td>" << num(mean(g.contact_known_s), 2) << ", "
      << num(mean(g.contact_unknown_s), 2) << "</td><td>"
      << num(100 * sample_quantile(g.error_m, 0.5), 2) << "</td><td>"
      << num(100 * sample_quantile(g.error_m, 0.95), 2) << "</td><td>"
      << num(g.error_m.empty() ? std::nan("")
                               : 100 * *std::max_element(g.error_m.begin(), g.error_m.end()),
             2)
      << "</td><td>" << num(mean(g.localizations), 1) << "</td><td>" << num(mean(g.sim_s), 1)
      << "</td></tr>\n";
  }
  h << "</table>\n";
  std::vector<std::pair<std::string, std::string>> figures{
      {"success.png", "Success per scenario and strategy"},
      {"errors.png", "True final error"},
      {"effort.png", "Localizations and time per run"}};
  if (with_values)
    figures.insert(figures.begin() + 1, {"values.png", "Success against the values"});
  for (const auto& [file, title] : figures)
    h << "<h2>" << title << "</h2>\n<img alt=\"" << title << "\" src=\"data:image/png;base64,"
      << base64(read_file(plots / file)) << "\">\n";
  if (!reasons.empty()) {
    h << "<h2>Why runs did not reach the goal</h2>\n<table><tr><th "
         "class=l>reason</th><th>runs</th></tr>\n";
    for (const auto& [reason, n] : reasons)
      h << "<tr><td class=l>" << html_escape(reason) << "</td><td>" << n << "</td></tr>\n";
    h << "</table>\n";
  }
  bool any_video = false;
  for (const auto& [key, list] : videos) any_video = any_video || !list.empty();
  if (any_video) {
    h << "<h2>Videos</h2>\n<ul>\n";
    const fs::path report_dir = fs::absolute(fs::path(o.out)).parent_path();
    for (const auto& [group, list] : videos)
      for (std::size_t i = 0; i < list.size() && i < 6; ++i) {
        // Through the merged folder's links to the shard's own file.
        const fs::path target =
            fs::relative(fs::weakly_canonical(fs::absolute(dir / list[i].second)), report_dir);
        h << "<li><a href=\"" << html_escape(target.string()) << "\">"
          << html_escape(group_name(group)) << ", seed " << list[i].first << "</a></li>\n";
      }
    h << "</ul>\n";
  }
  h << "</body></html>\n";
  fs::remove_all(plots);
  write_text(o.out, h.str());
  std::printf("report %s: %zu runs, %zu groups\n", o.out.c_str(), runs.size(),
              groups.groups().size());
  return 0;
}

}  // namespace sectornav::tools
