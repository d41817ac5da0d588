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
#include <optional>
#include <sstream>

#include "batch/report.hpp"
#include "batch/study.hpp"

#include "batch/run_stats.hpp"
#include "cli/common.hpp"
#include "render/report_tracks.hpp"
#include "sectornav/core/length_text.hpp"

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

namespace {

std::string num(double v, int precision) {
  if (std::isnan(v)) return "–";
  std::ostringstream o;
  o.setf(std::ios::fixed);
  o.precision(precision);
  o << v;
  return o.str();
}

// A --set value as the command line gives it.
std::string value_text(const json& v) {
  return v.is_string() ? v.get<std::string>() : v.dump();
}

// DIR/study.json (null when there is none or it does not parse).
json study_json(const fs::path& dir) {
  std::ifstream in(dir / "study.json");
  if (!in) return nullptr;
  try {
    return json::parse(in);
  } catch (const json::exception&) {
    return nullptr;
  }
}

std::string words(const json& argv) {
  std::string line;
  if (argv.is_array())
    for (const json& w : argv)
      if (w.is_string()) line += (line.empty() ? "" : " ") + w.get<std::string>();
  return line;
}

// How the study was made, from its study.json.
std::string provenance(const json& st) {
  std::ostringstream h;
  h << "<h2>How the study was made</h2>\n";
  if (!st.is_object()) return h.str() + "<p>The folder has no study.json.</p>\n";
  h << "<table>\n";
  const auto row = [&](const std::string& what, const std::string& value) {
    h << "<tr><th class=l>" << what << "</th><td class=l><code>" << html_escape(value)
      << "</code></td></tr>\n";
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

// Pairs of strategies on the same scenario, values and seed: who succeeded.
std::string paired_comparison(const GroupedRuns& groups,
                              std::map<std::size_t, std::vector<const json*>>& members,
                              double success_error_m) {
  std::ostringstream h;
  h << "<h2 id=\"paired\">Paired comparison of strategies</h2>\n";
  // scenario + values -> strategy -> seed -> success
  std::map<std::pair<std::string, std::string>,
           std::map<std::string, std::map<std::uint64_t, bool>>>
      by_setting;
  for (const std::size_t i : groups.order()) {
    const GroupedRuns::Group& g = groups.groups()[i];
    for (const json* r : members[i])
      by_setting[{g.scenario, g.set}][g.strategy][r->value("seed", std::uint64_t{0})] =
          run_succeeded(*r, success_error_m);
  }
  std::ostringstream rows;
  for (const auto& [setting, strategies] : by_setting)
    for (auto a = strategies.begin(); a != strategies.end(); ++a)
      for (auto b = std::next(a); b != strategies.end(); ++b) {
        int both = 0, only_a = 0, only_b = 0, neither = 0;
        for (const auto& [seed, ok_a] : a->second) {
          const auto it = b->second.find(seed);
          if (it == b->second.end()) continue;
          const bool ok_b = it->second;
          (ok_a && ok_b ? both : ok_a ? only_a : ok_b ? only_b : neither)++;
        }
        const int n = both + only_a + only_b + neither;
        if (n == 0) continue;
        const double p = mcnemar_exact_p(only_a, only_b);
        rows << "<tr><td class=l>" << html_escape(setting.first)
             << (setting.second.empty() ? "" : ", " + html_escape(setting.second))
             << "</td><td class=l>" << html_escape(a->first) << "</td><td class=l>"
             << html_escape(b->first) << "</td><td>" << n << "</td><td>" << both << "</td><td>"
             << only_a << "</td><td>" << only_b << "</td><td>" << neither << "</td><td>"
             << (p < 0.001 ? std::string("&lt; 0.001") : num(p, 3)) << "</td><td class=l>"
             << (p < 0.05 ? html_escape(only_a > only_b ? a->first : b->first) + " better"
                          : std::string("no difference shown"))
             << "</td></tr>\n";
      }
  if (rows.str().empty())
    return h.str() + "<p>One strategy per setting: nothing to pair (<code>batch --strategies " +
           "A,B</code> runs several on the same seeds).</p>\n";
  h << "<p>Each pair of strategies on the same scenario, values and seeds. A win is a seed "
       "where only that strategy succeeded; McNemar's exact test (two-sided binomial on the "
       "wins) asks whether the wins could split this unevenly by chance.</p>\n"
    << "<table><tr><th class=l>scenario</th><th class=l>A</th><th class=l>B</th><th>paired "
       "seeds</th><th>both succeeded</th><th>only A (wins of A)</th><th>only B (wins of "
       "B)</th><th>neither</th><th>McNemar p</th><th class=l>at 5 %</th></tr>\n"
    << rows.str() << "</table>\n";
  return h.str();
}

// Every group's runs over its map, the map loaded from the records' scenario
// file (with their --set values) where it still loads.
template <class Name>
std::string tracks_section(const GroupedRuns& groups,
                           std::map<std::size_t, std::vector<const json*>>& members,
                           double success_error_m, const Name& group_name) {
  std::ostringstream h;
  h << "<h2 id=\"tracks\">Trajectories</h2>\n<p>The way every run of a group took (true "
       "positions), over the map of its scenario file.</p>\n<div class=\"tracks\">\n";
  for (const std::size_t i : groups.order()) {
    const std::vector<const json*>& rs = members[i];
    std::optional<Scenario> sc;
    const std::string file = rs.front()->value("file", std::string());
    std::vector<ScenarioOverride> overrides;
    if (rs.front()->contains("set") && (*rs.front())["set"].is_object())
      for (const auto& [key, value] : (*rs.front())["set"].items())
        overrides.push_back({key, value_text(value)});
    try {
      if (!file.empty() && fs::exists(file)) sc = load_scenario(file, overrides);
    } catch (const std::exception&) {
      sc.reset();  // drawn without the map
    }
    const std::string title = group_name(i);
    h << "<img alt=\"trajectories: " << html_escape(title) << "\" src=\"data:image/png;base64,"
      << base64(tracks_png(sc ? &*sc : nullptr, rs, success_error_m, title)) << "\">\n";
  }
  h << "</div>\n";
  return h.str();
}

// The shell command that runs one record again (with a video).
std::string replay_command(const json& r, const json& study) {
  std::string cmd = "sectornav run " + shell_word(r.value("file", std::string("SCENARIO"))) +
                    " --seed " + std::to_string(r.value("seed", std::uint64_t{0})) +
                    " --strategy " + r.value("strategy", std::string("sectors"));
  if (study.is_object() && study.value("start", std::string()) == "unknown")
    cmd += " --start unknown";
  if (r.contains("set") && r["set"].is_object())
    for (const auto& [key, value] : r["set"].items())
      cmd += " --set " + shell_word(key + "=" + value_text(value));
  return cmd + " --video seed-" + std::to_string(r.value("seed", std::uint64_t{0})) + ".mp4";
}

// One table per group, folded: every run with its outcome and replay command.
template <class Link>
std::string run_tables(const GroupedRuns& groups,
                       std::map<std::size_t, std::vector<const json*>>& members, const json& study,
                       double success_error_m, LengthUnit unit, const Link& video_link) {
  const double per_unit = metres_per(unit);
  const int d = length_decimals(unit);
  const auto length = [&](const json& r, const char* key) {
    return r.contains(key) && r[key].is_number() ? num(r[key].get<double>() / per_unit, d)
                                                 : std::string("–");
  };
  const auto count = [](const json& r, const char* key) {
    return r.contains(key) && r[key].is_number() ? std::to_string(r[key].get<long long>())
                                                 : std::string("–");
  };
  std::ostringstream h;
  h << "<h2 id=\"runs\">Every run</h2>\n<p>Per group, folded; each row's command runs it "
       "again, bit for bit, and writes its video.</p>\n";
  for (const std::size_t i : groups.order()) {
    const GroupedRuns::Group& g = groups.groups()[i];
    const RunGroup& st = g.stats;
    h << "<details><summary>" << html_escape(g.scenario + ", " + g.strategy)
      << (g.set.empty() ? "" : ", " + html_escape(g.set)) << ": " << st.succeeded << " of "
      << st.runs
      << " succeeded</summary>\n<div class=scroll><table><tr><th>seed</th><th class=l>outcome</th>"
      << "<th class=l>reason</th><th>true error (" << unit_name(unit) << ")</th><th>believed ("
      << unit_name(unit) << ")</th><th>contacts known / unknown</th><th>localizations "
      << "precise / relaxed / failed</th><th>path (" << unit_name(unit)
      << ")</th><th>sim time (s)</th><th class=l>video</th><th class=l>replay</th></tr>\n";
    std::vector<const json*> rs = members[i];
    std::stable_sort(rs.begin(), rs.end(), [](const json* a, const json* b) {
      return a->value("seed", std::uint64_t{0}) < b->value("seed", std::uint64_t{0});
    });
    for (const json* r : rs) {
      const bool ok = run_succeeded(*r, success_error_m);
      const bool reached = r->value("reached", false);
      const json loc = r->value("localizations", json::object());
      h << "<tr><td>" << r->value("seed", std::uint64_t{0}) << "</td><td class=\"l "
        << (ok ? "ok" : "no") << "\">"
        << (ok        ? "succeeded"
            : reached ? "reached, not a success"
                      : "not reached")
        << "</td><td class=l>" << html_escape(r->value("reason", std::string()).substr(0, 80))
        << "</td><td>" << length(*r, "final_true_error_m") << "</td><td>"
        << length(*r, "final_believed_error_m") << "</td><td>" << count(*r, "collisions_known")
        << " / " << count(*r, "collisions_unknown") << "</td><td>" << count(loc, "precise") << " / "
        << count(loc, "relaxed") << " / " << count(loc, "failed") << "</td><td>"
        << length(*r, "path_length_m") << "</td><td>"
        << (r->contains("sim_time_s") && (*r)["sim_time_s"].is_number()
                ? num((*r)["sim_time_s"].get<double>(), 1)
                : std::string("–"))
        << "</td><td class=l>"
        << (r->contains("video") && (*r)["video"].is_string()
                ? "<a href=\"" + video_link(*r) + "\">video</a>"
                : std::string())
        << "</td><td class=l><code>" << html_escape(replay_command(*r, study))
        << "</code></td></tr>\n";
    }
    h << "</table></div></details>\n";
  }
  return h.str();
}

// The run records of runs.jsonl, each checked to be one.
std::vector<json> read_runs(const fs::path& runs_path, const std::string& dir) {
  std::ifstream in(runs_path);
  if (!in)
    throw UsageError("cannot open " + runs_path.string() + " (is " + dir +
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
  return runs;
}

// The figures, PNGs from the matplotlib script, as a section with the images
// embedded as data URIs.
std::string figures_section(const fs::path& runs_path, double success_error_m, LengthUnit unit,
                            bool with_values) {
  const fs::path plots =
      fs::temp_directory_path() / ("sectornav_report_" + std::to_string(::getpid()));
  fs::create_directories(plots);
  const std::string uname = unit_name(unit);
  const double per_unit = metres_per(unit);
  const std::string success = std::to_string(success_error_m);
  const std::string runs = runs_path.string();
  const int rc =
      run_python("report_plots.py", {runs, plots.string(), success, std::to_string(kBriefContactS),
                                     uname, std::to_string(per_unit)});
  if (rc != 0) {
    fs::remove_all(plots);
    throw std::runtime_error(
        "the plotting script " + (fs::path(SECTORNAV_TOOLS_DIR) / "report_plots.py").string() +
        " failed (exit status " + std::to_string(rc) + "); it needs python3 with matplotlib " +
        "(Debian: python3-matplotlib), or set SECTORNAV_PYTHON");
  }

  std::ostringstream h;
  std::vector<std::pair<std::string, std::string>> figures{
      {"success.png", "Success and reach per group, with 95 % Wilson intervals"},
      {"errors.png", "True final error"},
      {"effort.png", "Localizations and time per run"}};
  if (with_values)
    figures.insert(figures.begin() + 1, {"values.png", "Success against the values"});
  h << "<h2 id=\"figures\">Figures</h2>\n";
  for (const auto& [file, title] : figures)
    h << "<h3>" << title << "</h3>\n<img alt=\"" << title << "\" src=\"data:image/png;base64,"
      << base64(read_file(plots / file)) << "\">\n";
  fs::remove_all(plots);
  return h.str();
}

// The summary table: one row per group.
std::string summary_section(const GroupedRuns& groups, bool with_values, LengthUnit unit) {
  const std::string uname = unit_name(unit);
  const auto length = [&](double m) { return num(m / metres_per(unit), length_decimals(unit)); };
  std::ostringstream h;
  h << "<h2 id=\"summary\">Summary</h2>\n<div class=scroll><table><tr><th class=l>scenario</th><th "
       "class=l>strategy</th>"
    << (with_values ? "<th class=l>values (--set)</th>" : "") << "<th>runs</th>"
    << "<th>reached</th><th>success</th><th>95 % interval</th><th>runs touching a known "
       "wall</th><th>... an unknown obstacle</th><th>s touching per run (known, "
       "unknown)</th><th>median error ("
    << uname << ")</th><th>95th percentile (" << uname << ")</th><th>max (" << uname
    << ")</th><th>localizations per run</th><th>sim. time per run (s)</th></tr>\n";
  for (const std::size_t i : groups.order()) {
    const GroupedRuns::Group& gr = groups.groups()[i];
    const RunGroup& g = gr.stats;
    const auto [lo, hi] = wilson_interval(g.succeeded, g.runs);
    h << "<tr><td class=l>" << html_escape(gr.scenario) << "</td><td class=l>"
      << html_escape(gr.strategy) << "</td>"
      << (with_values ? "<td class=l>" + html_escape(gr.set) + "</td>" : "") << "<td>" << g.runs
      << "</td><td>" << num(100.0 * g.reached / g.runs, 1) << " %</td><td><b>"
      << num(100.0 * g.succeeded / g.runs, 1) << " %</b></td><td>" << num(100 * lo, 1) << " – "
      << num(100 * hi, 1) << " %</td><td>" << g.collided << "</td><td>" << g.collided_unknown
      << "</td><td>" << num(mean(g.contact_known_s), 2) << ", " << num(mean(g.contact_unknown_s), 2)
      << "</td><td>" << length(sample_quantile(g.error_m, 0.5)) << "</td><td>"
      << length(sample_quantile(g.error_m, 0.95)) << "</td><td>"
      << length(g.error_m.empty() ? std::nan("")
                                  : *std::max_element(g.error_m.begin(), g.error_m.end()))
      << "</td><td>" << num(mean(g.localizations), 1) << "</td><td>" << num(mean(g.sim_s), 1)
      << "</td></tr>\n";
  }
  h << "</table></div>\n";

  return h.str();
}

// Links to the videos: of every run that did not succeed first, then the others.
template <class Link>
std::string videos_section(const GroupedRuns& groups,
                           const std::map<std::size_t, std::vector<const json*>>& members,
                           double success_error_m,
                           const std::function<std::string(std::size_t)>& group_name,
                           const Link& video_link) {
  std::ostringstream h;
  h << "<h2 id=\"videos\">Videos</h2>\n";
  for (const bool failed : {true, false}) {
    std::ostringstream list;
    int n = 0;
    for (const std::size_t i : groups.order())
      for (const json* r : members.at(i)) {
        if (!r->contains("video") || !(*r)["video"].is_string()) continue;
        if (run_succeeded(*r, success_error_m) == failed) continue;
        list << "<li><a href=\"" << video_link(*r) << "\">" << html_escape(group_name(i))
             << ", seed " << r->value("seed", std::uint64_t{0}) << "</a>"
             << (r->value("video_differs", false) ? " (the re-run differed from the run!)" : "")
             << "</li>\n";
        ++n;
      }
    h << "<h3>" << (failed ? "Runs that did not succeed" : "Other runs") << " (" << n << ")</h3>\n";
    if (n)
      h << "<ul>\n" << list.str() << "</ul>\n";
    else
      h << "<p>None"
        << (failed ? " (a video of every run that did not succeed: <code>batch "
                     "--video-failures</code>)"
                   : "")
        << ".</p>\n";
  }

  return h.str();
}

// The page's head, style, introduction and contents.
std::string page_head(const std::string& dir, const fs::path& runs_path, std::size_t n_runs,
                      std::size_t n_groups, double success_error_m, LengthUnit unit) {
  const std::string uname = unit_name(unit);
  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>sectornav report: "
    << html_escape(dir) << "</title>\n<style>body{font-family:sans-serif;max-width:1200px;"
    << "margin:2em auto;color:#222;padding:0 1em}table{border-collapse:collapse;margin:0.5em 0;"
    << "font-size:13px}.scroll{overflow-x:auto}"
    << "td,th{border:1px solid #ccc;padding:3px 7px;text-align:right}th{background:#f3f3f3}"
    << "td.l,th.l{text-align:left}td.ok{color:#00704a}td.no{color:#b3330f}img{max-width:100%}"
    << "code{font-size:90%}details{margin:0.4em 0}summary{cursor:pointer;font-weight:bold}"
    << "nav a{margin-right:1em}.tracks{display:flex;flex-wrap:wrap;gap:8px}</style></head><body>\n";
  h << "<h1>sectornav batch report</h1>\n<p>" << n_runs << " runs in " << n_groups
    << " groups from <code>" << html_escape(runs_path.string())
    << "</code>. A run <b>succeeds</b> when it reached the goal without touching a known wall, "
    << "with at most one contact with an unknown obstacle of at most " << num(kBriefContactS, 1)
    << " s, and ends within " << html_escape(format_length(success_error_m, unit))
    << " of the goal (true position). Contacts are counted from the physics at every step. "
    << "Lengths are in " << html_escape(uname)
    << (unit == LengthUnit::Metre ? "" : ", the scenarios' unit")
    << "; success rates carry their 95 % Wilson interval.</p>\n";
  h << "<nav><a href=\"#summary\">Summary</a><a href=\"#figures\">Figures</a>"
    << "<a href=\"#paired\">Paired comparison</a><a href=\"#tracks\">Trajectories</a>"
    << "<a href=\"#videos\">Videos</a><a href=\"#runs\">Every run</a>"
    << "<a href=\"#provenance\">How the study was made</a></nav>\n";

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
  const std::vector<json> runs = read_runs(runs_path, o.dir);

  const LengthUnit unit = study_unit(runs);

  // Per scenario, strategy and parameter values: the statistics and the records.
  GroupedRuns groups;
  std::map<std::size_t, std::vector<const json*>> members;
  std::map<std::string, int> reasons;
  for (const json& r : runs) {
    const std::size_t g = groups.add(r, o.success_error_m);
    members[g].push_back(&r);
    if (!r.value("reached", false)) ++reasons[r.value("reason", std::string("?")).substr(0, 60)];
  }
  const bool with_values = !groups.set_keys().empty();
  const auto group_name = [&](std::size_t i) {
    const GroupedRuns::Group& g = groups.groups()[i];
    return g.scenario + ", " + g.strategy + (g.set.empty() ? "" : ", " + g.set);
  };
  const json study = study_json(dir);

  std::ostringstream h;
  h << page_head(o.dir, runs_path, runs.size(), groups.groups().size(), o.success_error_m, unit);
  h << summary_section(groups, with_values, unit);

  h << figures_section(runs_path, o.success_error_m, unit, with_values);

  h << paired_comparison(groups, members, o.success_error_m);
  h << tracks_section(groups, members, o.success_error_m, group_name);

  if (!reasons.empty()) {
    h << "<h2 id=\"reasons\">Why runs did not reach the goal</h2>\n<table><tr><th "
         "class=l>reason</th><th>runs</th></tr>\n";
    for (const auto& [reason, n] : reasons)
      h << "<tr><td class=l>" << html_escape(reason) << "</td><td>" << n << "</td></tr>\n";
    h << "</table>\n";
  }

  // Videos: of every run that did not succeed first, then the others.
  const fs::path report_dir = fs::absolute(fs::path(o.out)).parent_path();
  const auto video_link = [&](const json& r) {
    // Through the merged folder's links to the shard's own file.
    const fs::path target = fs::relative(
        fs::weakly_canonical(fs::absolute(dir / r["video"].get<std::string>())), report_dir);
    return html_escape(target.string());
  };
  h << videos_section(groups, members, o.success_error_m, group_name, video_link);
  h << run_tables(groups, members, study, o.success_error_m, unit, video_link);
  h << "<div id=\"provenance\">" << provenance(study) << "</div>\n";
  h << "</body></html>\n";
  write_text(o.out, h.str());
  std::printf("report %s: %zu runs, %zu groups\n", o.out.c_str(), runs.size(),
              groups.groups().size());
  return 0;
}

}  // namespace sectornav::tools
