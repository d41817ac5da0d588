// `sectornav eval-localize`: localization methods side by side on random true poses.
#include <CLI/CLI.hpp>

#include <memory>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <optional>
#include <sstream>
#include "backends/global_trial.hpp"
#include "cli/command.hpp"
#include "cli/common.hpp"
#include "scenario/scenario.hpp"
#include "sectornav/core/rng.hpp"
#include "sectornav/core/stats.hpp"
#include "sectornav/nav/global_localizer.hpp"
#include "sectornav/nav/localizer.hpp"
#include "sectornav/nav/mcl.hpp"
#include "sectornav/robot/scan.hpp"
#include "sectornav/sectors/line_of_sight.hpp"
#include "sectornav/sim/sim_robot.hpp"

namespace sectornav::tools {

struct EvalLocalizeOptions {
  std::string scenario;
  int trials = 100;
  std::vector<std::string> methods;  // none: all tracking methods, or global-sectors with --global
  std::vector<double> sigma;  // SX,SY,SHEADING (unit, unit, deg); default 0.15 m, 0.15 m, 5 deg
  int min_visibility = 0;
  bool unknown_in_view = false;   // only poses that see an unknown obstacle within range
  bool expected_regions = false;  // tracking compares regions with the expected scan's
  std::optional<std::uint64_t> seed;
  std::string csv, json;
  std::string trials_csv;           // one row per trial and method
  bool global = false;              // global localization (method global-sectors), no prior
  int scans = 3;                    // --global: scans at most, with probe moves between
  bool independent_trials = false;  // each trial on its own simulated robot
  int first_trial = 0;              // with independent trials: the first one run
};

using nlohmann::json;

namespace {

struct MethodStats {
  std::string method;
  int success = 0, precise = 0, relaxed = 0, failed = 0, inside = 0;
  std::vector<double> pos_err, head_err;
  double time_s = 0.0;
};

// True when p sees a point of some unknown obstacle within sonar range.
bool sees_unknown_obstacle(const Scenario& sc, const sectors::Occluders& occluders, Vec2 p) {
  for (const sim::UnknownObstacle& u : sc.world.unknown_obstacles) {
    std::vector<Vec2> points;
    if (u.shape == sim::UnknownObstacle::Shape::Circle) {
      const double d = norm(p - u.center);
      if (d > u.radius_m) points.push_back(u.center + (p - u.center) * (u.radius_m / d));
    } else {
      points = u.polygon;
    }
    for (const Vec2 q : points)
      if (norm(q - p) <= sc.sonar.max_range_m && occluders.sees(p, q)) return true;
  }
  return false;
}

// One method's estimate in one trial, and where the robot was when it was
// made (global methods: after the probe moves); its computation time goes
// to `st`. Tracking methods are made by name; global-sectors is the trial's
// own result; global-mcl-field is AMCL's global initialisation on the
// trial's scans and moves.
std::pair<nav::Localization, Pose2> estimate(MethodStats& st, const Scenario& sc,
                                             const sectors::SectorMap& sm,
                                             const nav::LikelihoodField& field,
                                             std::uint64_t trial_seed, const Pose2& truth,
                                             const nav::Belief& prior, const robot::Scan& scan,
                                             const std::optional<GlobalTrial>& g) {
  nav::MclDef md;
  md.seed = trial_seed;
  nav::Localization r;
  if (st.method == "global-sectors") {
    r.kind = g->kind;
    r.belief = g->belief;
    st.time_s += g->compute_s;
    return {r, g->truth};
  }
  if (g) {
    md.model = nav::MclDef::Model::LikelihoodField;
    md.particles = 5000;
    const nav::Mcl mcl(sm, md, &field);
    const auto t1 = std::chrono::steady_clock::now();
    r = mcl.localize_global(sc.map, g->scans, g->steps, sc.motion);
    st.time_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
    return {r, g->truth};
  }
  const auto localizer = nav::make_localizer(st.method, sm, sc.localizer, md, &field);
  const auto t1 = std::chrono::steady_clock::now();
  r = localizer->localize(prior, scan);
  st.time_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
  return {r, truth};
}

// One method's line of the table, row of the CSV and entry of the JSON.
void add_method_rows(const MethodStats& st, int trials, double u, std::ostream& table,
                     std::ostream& csv, json& rows) {
  const double n = trials;
  char line[256];
  std::snprintf(line, sizeof line,
                "%-16s  %6.1f%%  %7d  %7d  %6d  %7.2f  %7.2f  %8.2f  %8.2f  %5.1f%%  %9.3f\n",
                st.method.c_str(), 100 * st.success / n, st.precise, st.relaxed, st.failed,
                sample_quantile(st.pos_err, 0.5) / u, sample_quantile(st.pos_err, 0.95) / u,
                sample_quantile(st.head_err, 0.5) / kDeg, sample_quantile(st.head_err, 0.95) / kDeg,
                100 * st.inside / n, 1e3 * st.time_s / n);
  table << line;
  csv << st.method << "," << trials << "," << st.success / n << "," << st.precise << ","
      << st.relaxed << "," << st.failed << "," << sample_quantile(st.pos_err, 0.5) << ","
      << sample_quantile(st.pos_err, 0.95) << "," << sample_quantile(st.head_err, 0.5) << ","
      << sample_quantile(st.head_err, 0.95) << "," << st.inside / n << "," << st.time_s / n << "\n";
  rows.push_back({{"method", st.method},
                  {"trials", trials},
                  {"success_rate", st.success / n},
                  {"precise", st.precise},
                  {"relaxed", st.relaxed},
                  {"failed", st.failed},
                  {"median_position_error_m", sample_quantile(st.pos_err, 0.5)},
                  {"p95_position_error_m", sample_quantile(st.pos_err, 0.95)},
                  {"median_heading_error_rad", sample_quantile(st.head_err, 0.5)},
                  {"p95_heading_error_rad", sample_quantile(st.head_err, 0.95)},
                  {"inside_rate", st.inside / n},
                  {"mean_time_s", st.time_s / n}});
}

// The methods to compare: --methods, or every tracking method (global:
// global-sectors); a global method only with --global and no other.
std::vector<std::string> chosen_methods(const EvalLocalizeOptions& o) {
  const std::vector<std::string> methods = !o.methods.empty() ? o.methods
                                           : o.global ? std::vector<std::string>{"global-sectors"}
                                                      : nav::localizer_names();
  for (const std::string& m : methods)
    if ((m.rfind("global-", 0) == 0) != o.global)
      throw UsageError("--methods " + m + ": " +
                       (o.global ? "--global takes the methods global-sectors and global-mcl-field"
                                 : "a global method needs --global"));
  return methods;
}

// The true poses of the trials: uniform over the map's bounds, kept where
// the robot stands in free space with room to turn and the options'
// conditions on the view hold.
class TruthSampler {
 public:
  TruthSampler(const Scenario& sc, const sectors::SectorMap& sm, const sim::SimRobot& robot,
               const EvalLocalizeOptions& o)
      : sc_(sc),
        sm_(sm),
        robot_(robot),
        o_(o),
        occluders_(sc.map),
        bounds_(sc.map.bounds()),
        clearance_(robot.description().radius_m + 0.02) {}

  // The next true pose and its sector.
  std::pair<Pose2, std::uint32_t> next(Rng& rng) {
    while (true) {
      if (++attempts_ > 1000L * o_.trials + 100000)
        throw UsageError("no room to turn in place in the free space of " + sc_.source);
      const Box2& b = bounds_;
      const Pose2 truth{b.min.x + rng.uniform() * (b.max.x - b.min.x),
                        b.min.y + rng.uniform() * (b.max.y - b.min.y),
                        wrap_angle(2 * std::numbers::pi * rng.uniform())};
      if (!sc_.map.in_free_space(truth.position()) ||
          sc_.map.clearance(truth.position()) < clearance_)
        continue;
      if (robot_.world().collides(truth)) continue;
      if (o_.unknown_in_view && !sees_unknown_obstacle(sc_, occluders_, truth.position())) continue;
      const auto sector = sm_.locate(truth.position());
      if (!sector ||
          static_cast<int>(sm_.sectors()[*sector].visibility_number()) < o_.min_visibility)
        continue;
      return {truth, *sector};
    }
  }

 private:
  const Scenario& sc_;
  const sectors::SectorMap& sm_;
  const sim::SimRobot& robot_;
  const EvalLocalizeOptions& o_;
  const sectors::Occluders occluders_;
  const Box2 bounds_;
  const double clearance_;
  long attempts_ = 0;
};

// What one trial was, for its rows of the trials CSV.
struct Trial {
  int index = 0;
  const nav::Belief* prior = nullptr;  // none: global
  std::uint32_t sector = 0;
  std::size_t visibility = 0;
  const GlobalTrial* global = nullptr;  // its scans, when global
  Pose2 start;                          // the true pose it started from
};

// One method's result `r` of a trial whose truth at its end is `at`, into
// the method's statistics and the trials CSV (when asked for).
void count_trial(MethodStats& st, const nav::Localization& r, const Pose2& at, const Trial& trial,
                 const EvalLocalizeOptions& o, double k, double success_m, double u,
                 std::ostringstream* trials_csv) {
  const double pe = norm(r.belief.pose().position() - at.position());
  const double he = std::abs(wrap_angle(r.belief.mean.z() - at.heading_rad));
  if (r.kind == nav::LocalizationKind::Precise) ++st.precise;
  if (r.kind == nav::LocalizationKind::Relaxed) ++st.relaxed;
  if (r.kind == nav::LocalizationKind::Failed) ++st.failed;
  const bool inside = r.belief.ellipse(k).contains(at.position());
  if (inside) ++st.inside;
  // Success: localized, and the position error is below the prior's sigma
  // (global: within 3 in and 3 degrees).
  if (r.kind != nav::LocalizationKind::Failed &&
      (o.global ? pe <= 3 * 0.0254 && he <= 3 * kDeg : pe < success_m))
    ++st.success;
  st.pos_err.push_back(pe);
  st.head_err.push_back(he);
  if (!trials_csv) return;
  std::string ids;
  for (const nav::Match& m : r.matches) {
    if (!ids.empty()) ids += ' ';
    ids += std::to_string(m.feature);
  }
  std::ostringstream& out = *trials_csv;
  out << trial.index << "," << st.method << "," << at.x_m / u << "," << at.y_m / u << ","
      << at.heading_rad / kDeg << ",";
  if (!trial.prior)
    out << ",,";  // no prior
  else
    out << trial.prior->mean.x() / u << "," << trial.prior->mean.y() / u << ","
        << trial.prior->mean.z() / kDeg;
  out << "," << trial.sector << "," << trial.visibility << "," << r.measured.size() << ","
      << nav::kind_name(r.kind) << "," << r.belief.mean.x() / u << "," << r.belief.mean.y() / u
      << "," << r.belief.mean.z() / kDeg << "," << pe / u << "," << he / kDeg << "," << inside
      << "," << r.hypotheses.size() << "," << ids << ","
      << (trial.global ? trial.global->scans.size() : 1) << ","
      << (trial.global ? static_cast<int>(trial.global->decided) : 0) << "," << trial.start.x_m / u
      << "," << trial.start.y_m / u << "," << trial.start.heading_rad / kDeg << "\n";
}

// The table (after its `header`), the CSV and JSON of the methods'
// statistics, and the trials CSV, where the options ask for them.
void write_results(const EvalLocalizeOptions& o, const Scenario& sc,
                   const std::vector<MethodStats>& stats, const std::string& header,
                   const std::string& trials) {
  const double u = sc.unit_m();
  std::ostringstream table;
  table << header;
  table << "method            success  precise  relaxed  failed  pos_med  pos_p95  head_med  "
           "head_p95  "
           "inside  ms/update\n";
  std::ostringstream csv;
  csv << "method,trials,success_rate,precise,relaxed,failed,median_position_error_m,"
         "p95_position_error_m,median_heading_error_rad,p95_heading_error_rad,inside_rate,"
         "mean_time_s\n";
  json rows = json::array();
  for (const MethodStats& st : stats) add_method_rows(st, o.trials, u, table, csv, rows);
  table << "(units: " << unit_name(sc.units) << " and degrees; success: "
        << (o.global ? "within 3 in and 3 degrees of the true pose"
                     : "localized with a position error below the belief's sigma")
        << ")\n";
  (o.json == "-" ? std::cerr : std::cout) << table.str();
  if (!o.csv.empty()) write_text(o.csv, csv.str());
  if (!o.trials_csv.empty()) write_text(o.trials_csv, trials);
  if (!o.json.empty())
    write_text(
        o.json,
        json({{"scenario", sc.name}, {"seed", sc.sim.seed}, {"methods", rows}}).dump(1) + "\n");
}

}  // namespace

int run_eval_localize(const EvalLocalizeOptions& o) {
  Scenario sc = load_scenario(o.scenario);
  if (o.seed) sc.sim.seed = *o.seed;
  if (o.expected_regions) sc.localizer.expected_regions = true;
  const double u = sc.unit_m();
  const double sxy = o.sigma.empty() ? 0.15 : o.sigma[0] * u;
  const double syy = o.sigma.empty() ? 0.15 : o.sigma[1] * u;
  const double sh = o.sigma.empty() ? 5 * kDeg : o.sigma[2] * kDeg;
  if (!(sxy > 0 && syy > 0 && sh > 0))
    throw UsageError("--sigma: every standard deviation must be positive");
  const sectors::SectorMap sm = sectors::SectorMap::build(sc.map, sc.sonar);
  if (o.min_visibility > static_cast<int>(sm.max_visibility_number()))
    throw UsageError("--min-visibility " + std::to_string(o.min_visibility) +
                     " exceeds the largest visibility number of the map (" +
                     std::to_string(sm.max_visibility_number()) + ")");
  const nav::LocalizerDef& def = sc.localizer;
  const nav::GlobalLocalizer global(sm, sc.map, def);
  if (o.global && o.scans < 1) throw UsageError("--scans must be at least 1");
  if (o.first_trial > 0 && !o.independent_trials)
    throw UsageError(
        "--first-trial needs --independent-trials (else a trial's noise depends "
        "on the trials before it)");
  sim::SimRobot robot(sim_robot_def(sc));
  Rng rng = Rng(sc.sim.seed).stream(7);
  const std::vector<std::string> methods = chosen_methods(o);
  // The likelihood field, a precomputation like the sectors, shared by the
  // trials (its build time is reported apart).
  const auto f0 = std::chrono::steady_clock::now();
  const nav::LikelihoodField field(sm.features());
  const double field_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - f0).count();
  int global_scans = 0;
  std::vector<MethodStats> stats;
  for (const std::string& m : methods) {
    MethodStats st;
    st.method = m;
    stats.push_back(st);
  }
  if (o.unknown_in_view && sc.world.unknown_obstacles.empty())
    throw UsageError("--unknown-in-view: " + sc.source + " has no world.unknown_obstacles");
  TruthSampler truths(sc, sm, robot, o);
  std::ostringstream trials_csv;
  trials_csv << "trial,method,true_x,true_y,true_heading,believed_x,believed_y,believed_heading,"
                "sector,visibility_number,regions,kind,estimate_x,estimate_y,estimate_heading,"
                "position_error,heading_error,inside,hypotheses,matched_features,scans,decided,"
                "start_x,start_y,start_heading\n";
  // The true poses and beliefs come from one stream, drawn the same whatever
  // the trials do; the sonar's noise and the slips, from the robot's. With
  // --independent-trials each trial has a robot of its own, seeded from the
  // seed and its index, so that its result depends on it alone.
  std::optional<sim::SimRobot> own;
  for (int done = 0; done < o.first_trial + o.trials; ++done) {
    const auto [truth, sector] = truths.next(rng);
    nav::Belief prior;
    prior.mean = {truth.x_m + sxy * rng.normal(), truth.y_m + syy * rng.normal(),
                  wrap_angle(truth.heading_rad + sh * rng.normal())};
    prior.cov = Eigen::Vector3d(sxy * sxy, syy * syy, sh * sh).asDiagonal();
    if (done < o.first_trial) continue;
    const std::uint64_t trial_seed = sc.sim.seed * 1000003ULL + static_cast<std::uint64_t>(done);
    sim::SimRobot* at = &robot;
    if (o.independent_trials) {
      sim::SimRobotDef d = sim_robot_def(sc);
      d.sim.seed = Rng(trial_seed).stream(13).next();
      own.reset();
      at = &own.emplace(d);
    }
    sim::SimRobot& bot = *at;
    bot.place(truth);
    const robot::Scan scan = robot::scan(bot);
    // Global: the sector hypotheses choose the probe moves; every global
    // method gets the same scans and odometry.
    std::optional<GlobalTrial> g;
    if (o.global) {
      Rng moves = Rng(trial_seed).stream(11);
      g = localize_globally(bot, global, truth, o.scans, moves, sc.motion);
      global_scans += static_cast<int>(g->scans.size());
    }
    const Trial trial{done,
                      o.global ? nullptr : &prior,
                      sector,
                      sm.sectors()[sector].visibility_number(),
                      g ? &*g : nullptr,
                      truth};
    for (MethodStats& st : stats) {
      const auto [r, at] = estimate(st, sc, sm, field, trial_seed, truth, prior, scan, g);
      count_trial(st, r, at, trial, o, def.k, std::min(sxy, syy), u,
                  o.trials_csv.empty() ? nullptr : &trials_csv);
    }
    if (interrupted().load()) throw UsageError("interrupted");
  }
  std::ostringstream table;
  table << "eval-localize " << sc.name << ": " << o.trials << " trials, seed " << sc.sim.seed;
  if (o.global) {
    table << ", global: no prior, up to " << o.scans << " scans (mean "
          << fixed(static_cast<double>(global_scans) / o.trials, 2) << "), computation per scan:";
    for (const MethodStats& st : stats)
      table << (&st == &stats.front() ? " " : ", ") << st.method << " "
            << fixed(1e3 * st.time_s / std::max(1, global_scans), 2) << " ms";
  } else
    table << ", belief sigma " << fixed(sxy / u, 2) << " x " << fixed(syy / u, 2) << " "
          << unit_name(sc.units) << ", " << fixed(sh / kDeg, 1) << " deg";
  table << ", visibility >= " << o.min_visibility
        << (o.unknown_in_view ? ", an unknown obstacle in view" : "") << "\n";
  if (std::any_of(methods.begin(), methods.end(),
                  [](const std::string& m) { return m == "mcl-field" || m == "global-mcl-field"; }))
    table << "(likelihood field: " << field.width() << " x " << field.height() << " cells of "
          << fixed(100 * field.resolution_m(), 1) << " cm, built once in "
          << fixed(1e3 * field_s, 1) << " ms, not counted per update)\n";
  write_results(o, sc, stats, table.str(), trials_csv.str());
  return 0;
}

namespace {

const CommandRegistration kRegistered{
    {6, "eval-localize", "Localization methods side by side on random true poses and beliefs",
     [](CLI::App& c) -> Action {
       auto o = std::make_shared<EvalLocalizeOptions>();
       add_scenario(c, o->scenario);
       c.add_option("--trials", o->trials, "Number of random true poses")
           ->check(CLI::Range(1, 1000000))
           ->capture_default_str();
       c.add_option("--methods", o->methods,
                    "Comma-separated: sectors, ekf, mcl, mcl-raycast, mcl-field (default: all "
                    "five); with --global: global-sectors (default), global-mcl-field (5000 "
                    "particles uniform over the free space, on the same scans and moves)")
           ->delimiter(',')
           ->check(CLI::IsMember({"sectors", "mcl", "mcl-raycast", "mcl-field", "ekf",
                                  "global-sectors", "global-mcl-field"}));
       c.add_option("--sigma", o->sigma,
                    "SX,SY,SHEADING of the beliefs (scenario unit, degrees; default 0.15 m, 5 deg)")
           ->delimiter(',')
           ->expected(3);
       c.add_option("--min-visibility", o->min_visibility,
                    "Only true poses in sectors of at least this visibility number")
           ->capture_default_str();
       c.add_flag("--unknown-in-view", o->unknown_in_view,
                  "Only true poses that see an unknown obstacle within sonar range");
       c.add_flag("--expected-regions", o->expected_regions,
                  "Tracking: the sector localizer compares regions with those of the scan "
                  "expected at the estimate, not with the bare features' bearings (the EKF "
                  "takes its matches from it; global localization always refines so; "
                  "docs/localization.md)");
       add_seed(c, o->seed, "Override sim.seed (poses, beliefs, noise)");
       c.add_option("--csv", o->csv, "Write the table as CSV")->check(output_file({}));
       c.add_option("--trials-csv", o->trials_csv,
                    "Write one row per trial and method (poses, sector, kind, errors, matches)");
       add_json(c, o->json, "Write the table as JSON ('-': standard output)");
       c.add_flag("--global", o->global,
                  "Global localization from no prior (method global-sectors): hypotheses from "
                  "the sectors, confirmed by scans after probe moves");
       c.add_option("--scans", o->scans, "--global: scans at most per trial")
           ->capture_default_str();
       c.add_flag("--independent-trials", o->independent_trials,
                  "Each trial on a simulated robot of its own, seeded from the seed and the "
                  "trial's index: a trial's result depends on it alone (two variants compare "
                  "trial by trial; --first-trial repeats one)");
       c.add_option("--first-trial", o->first_trial,
                    "With --independent-trials: start at this trial (the ones before are "
                    "drawn, not run)")
           ->check(CLI::NonNegativeNumber);
       return [o](const std::vector<std::string>&) { return run_eval_localize(*o); };
     }}};

}  // namespace

}  // namespace sectornav::tools
