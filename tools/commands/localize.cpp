// `sectornav localize`: one simulated scan at a true pose, one localization from a belief (or none:
// --global).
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

struct LocalizeOptions {
  std::string scenario;
  std::vector<double> truth, believed, sigma;  // scenario unit and degrees
  std::string method = "sectors";
  std::optional<std::uint64_t> seed;
  std::string json;
  bool global = false;  // no belief: global localization with probe moves
  int scans = 3;        // --global: scans at most
};

using nlohmann::json;

namespace {

// localize --global: the robot at --true, no belief; a scan, probe moves and
// scans until decided or --scans are taken.
int run_localize_global(const LocalizeOptions& o) {
  if (!o.believed.empty() || !o.sigma.empty())
    throw UsageError("--global takes no --believed and no --sigma (there is no prior)");
  if (o.scans < 1) throw UsageError("--scans must be at least 1");
  Scenario sc = load_scenario(o.scenario);
  if (o.seed) sc.sim.seed = *o.seed;
  const double u = sc.unit_m();
  const Pose2 truth{o.truth[0] * u, o.truth[1] * u, wrap_angle(o.truth[2] * kDeg)};
  sim::SimRobot robot(sim_robot_def(sc));
  check_truth(sc, robot, truth);
  const sectors::SectorMap sm = sectors::SectorMap::build(sc.map, sc.sonar);
  const nav::LocalizerDef& def = sc.localizer;
  const nav::GlobalLocalizer global(sm, sc.map, def);
  Rng moves = Rng(sc.sim.seed).stream(11);
  const GlobalTrial g = localize_globally(robot, global, truth, o.scans, moves, sc.motion);
  const Pose2 est = g.belief.pose();
  const double pos_err = norm(est.position() - g.truth.position());
  const double head_err = wrap_angle(est.heading_rad - g.truth.heading_rad);
  const bool success = g.kind != nav::LocalizationKind::Failed && pos_err <= 3 * 0.0254 &&
                       std::abs(head_err) <= 3 * kDeg;
  const char* unit = unit_name(sc.units);
  std::ostringstream text;
  text << "localize --global in " << sc.name << " (seed " << sc.sim.seed
       << "): " << nav::kind_name(g.kind) << " after " << g.scans.size() << " scan(s), "
       << g.hypotheses << " hypotheses from the first\n";
  text << "  robot now at " << fixed(g.truth.x_m / u, 2) << ", " << fixed(g.truth.y_m / u, 2) << " "
       << unit << ", " << fixed(g.truth.heading_rad / kDeg, 1) << " deg; estimate "
       << fixed(est.x_m / u, 2) << ", " << fixed(est.y_m / u, 2) << " " << unit << ", "
       << fixed(est.heading_rad / kDeg, 1) << " deg; error " << fixed(pos_err / u, 2) << " " << unit
       << ", " << fixed(head_err / kDeg, 2) << " deg (" << (success ? "within" : "not within")
       << " 3 in and 3 deg)\n";
  text << "  " << fixed(g.compute_s * 1e3, 2) << " ms of computation\n";
  (o.json == "-" ? std::cerr : std::cout) << text.str();
  if (!o.json.empty()) {
    const json out = {{"method", "global-sectors"},
                      {"seed", sc.sim.seed},
                      {"true_start", {truth.x_m, truth.y_m, truth.heading_rad}},
                      {"true", {g.truth.x_m, g.truth.y_m, g.truth.heading_rad}},
                      {"kind", nav::kind_name(g.kind)},
                      {"estimate", {est.x_m, est.y_m, est.heading_rad}},
                      {"error", {{"position_m", pos_err}, {"heading_rad", head_err}}},
                      {"success", success},
                      {"scans", g.scans.size()},
                      {"hypotheses", g.hypotheses},
                      {"time_s", g.compute_s}};
    write_text(o.json, out.dump(1) + "\n");
  }
  return g.kind == nav::LocalizationKind::Failed ? 1 : 0;
}

}  // namespace

int run_localize(const LocalizeOptions& o) {
  if (o.global) return run_localize_global(o);
  if (o.believed.size() != 3 || o.sigma.size() != 3)
    throw UsageError(
        "localize needs --believed X,Y,HEADING and --sigma SX,SY,SHEADING "
        "(or --global)");
  Scenario sc = load_scenario(o.scenario);
  if (o.seed) sc.sim.seed = *o.seed;
  const double u = sc.unit_m();
  const Pose2 truth{o.truth[0] * u, o.truth[1] * u, wrap_angle(o.truth[2] * kDeg)};
  const Pose2 believed{o.believed[0] * u, o.believed[1] * u, wrap_angle(o.believed[2] * kDeg)};
  if (!(o.sigma[0] > 0 && o.sigma[1] > 0 && o.sigma[2] > 0))
    throw UsageError("--sigma: every standard deviation must be positive");
  sim::SimRobot robot(sim_robot_def(sc));
  check_truth(sc, robot, truth);
  robot.place(truth);
  const robot::Scan scan = robot::scan(robot);

  const sectors::SectorMap sm = sectors::SectorMap::build(sc.map, sc.sonar);
  const nav::LocalizerDef& def = sc.localizer;
  nav::Belief prior;
  prior.mean = {believed.x_m, believed.y_m, believed.heading_rad};
  prior.cov = Eigen::Vector3d(std::pow(o.sigma[0] * u, 2), std::pow(o.sigma[1] * u, 2),
                              std::pow(o.sigma[2] * kDeg, 2))
                  .asDiagonal();
  const auto t0 = std::chrono::steady_clock::now();
  nav::MclDef mcl_def;
  mcl_def.seed = sc.sim.seed;
  const auto localizer = nav::make_localizer(o.method, sm, def, mcl_def);
  const nav::Localization r = localizer->localize(prior, scan);
  const double took_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  const Pose2 est = r.belief.pose();
  const double pos_err = norm(est.position() - truth.position());
  const double head_err = wrap_angle(est.heading_rad - truth.heading_rad);
  const Ellipse e = r.belief.ellipse(def.k);
  const char* unit = unit_name(sc.units);
  std::ostringstream text;
  text << "localize in " << sc.name << " (" << o.method << ", seed " << sc.sim.seed
       << "): " << nav::kind_name(r.kind) << "\n";
  text << "  estimate " << fixed(est.x_m / u, 2) << ", " << fixed(est.y_m / u, 2) << " " << unit
       << ", " << fixed(est.heading_rad / kDeg, 1) << " deg; error " << fixed(pos_err / u, 2) << " "
       << unit << ", " << fixed(head_err / kDeg, 2) << " deg\n";
  text << "  " << fixed(def.k, 0) << "-sigma ellipse " << fixed(e.semi_major_m / u, 2) << " x "
       << fixed(e.semi_minor_m / u, 2) << " " << unit << " at " << fixed(e.angle_rad / kDeg, 1)
       << " deg; truth " << (e.contains(truth.position()) ? "inside" : "outside") << "\n";
  text << "  " << r.measured.size() << " regions of constant depth, " << r.matches.size()
       << " matched:";
  json matches = json::array();
  for (const nav::Match& m : r.matches) {
    const bool wall = sm.features()[m.feature].kind == sectors::FeatureKind::Wall;
    text << " " << (wall ? "wall " : "corner ") << m.feature;
    matches.push_back({{"feature", m.feature},
                       {"kind", wall ? "wall" : "corner"},
                       {"range", m.measured.range_m},
                       {"bearing", m.measured.bearing_rad}});
  }
  text << "\n  " << r.hypotheses.size() << " hypotheses from " << r.candidate_sectors.size()
       << " candidate sectors; " << fixed(took_s * 1e3, 3) << " ms\n";
  (o.json == "-" ? std::cerr : std::cout) << text.str();
  if (!o.json.empty()) {
    // Every region of constant depth (bearings in the scan's odometry frame),
    // with the feature it was matched to, if any.
    json region_list = json::array();
    for (const nav::MeasuredFeature& mf : r.measured) {
      json matched = nullptr;
      for (const nav::Match& m : r.matches)
        if (m.measured.bearing_rad == mf.bearing_rad && m.measured.range_m == mf.range_m)
          matched = m.feature;
      region_list.push_back({{"range", mf.range_m},
                             {"bearing", mf.bearing_rad},
                             {"bearing_from", mf.bearing_from_rad},
                             {"bearing_to", mf.bearing_to_rad},
                             {"readings", mf.readings},
                             {"feature", matched}});
    }
    json cov = json::array();
    for (int i = 0; i < 3; ++i)
      cov.push_back({r.belief.cov(i, 0), r.belief.cov(i, 1), r.belief.cov(i, 2)});
    const json out = {{"method", o.method},
                      {"seed", sc.sim.seed},
                      {"true", {truth.x_m, truth.y_m, truth.heading_rad}},
                      {"believed", {believed.x_m, believed.y_m, believed.heading_rad}},
                      {"kind", nav::kind_name(r.kind)},
                      {"estimate", {est.x_m, est.y_m, est.heading_rad}},
                      {"covariance", cov},
                      {"error", {{"position_m", pos_err}, {"heading_rad", head_err}}},
                      {"ellipse",
                       {{"k", def.k},
                        {"center", {e.center.x, e.center.y}},
                        {"semi_major_m", e.semi_major_m},
                        {"semi_minor_m", e.semi_minor_m},
                        {"angle_rad", e.angle_rad},
                        {"contains_truth", e.contains(truth.position())}}},
                      {"matches", matches},
                      {"regions", r.measured.size()},
                      {"region_list", region_list},
                      {"hypotheses", r.hypotheses.size()},
                      {"time_s", took_s}};
    write_text(o.json, out.dump(1) + "\n");
  }
  return r.kind == nav::LocalizationKind::Failed ? 1 : 0;
}

namespace {

const CommandRegistration kRegistered{
    {5, "localize", "One simulated scan at a true pose, one localization from a belief",
     [](CLI::App& c) -> Action {
       auto o = std::make_shared<LocalizeOptions>();
       add_scenario(c, o->scenario);
       c.add_option("--true", o->truth, "X,Y,HEADING of the robot (scenario unit, degrees)")
           ->delimiter(',')
           ->expected(3)
           ->required();
       c.add_option("--believed", o->believed,
                    "X,Y,HEADING the robot believes (required unless --global)")
           ->delimiter(',')
           ->expected(3);
       c.add_option("--sigma", o->sigma,
                    "SX,SY,SHEADING of the belief (unit, unit, degrees; required unless --global)")
           ->delimiter(',')
           ->expected(3);
       c.add_flag("--global", o->global,
                  "No belief: global localization from the sectors, confirmed by scans after "
                  "probe moves");
       c.add_option("--scans", o->scans, "--global: scans at most")->capture_default_str();
       c.add_option("--method", o->method,
                    "sectors (the paper's localizer), mcl (particle filter, sector model), "
                    "mcl-raycast (particle filter, ray casting), mcl-field (particle filter, "
                    "likelihood field, as AMCL) or ekf")
           ->check(CLI::IsMember({"sectors", "mcl", "mcl-raycast", "mcl-field", "ekf"}))
           ->capture_default_str();
       add_seed(c, o->seed, "Override sim.seed");
       add_json(c, o->json, "Write the result as JSON ('-': standard output)");
       return [o](const std::vector<std::string>&) { return run_localize(*o); };
     }}};

}  // namespace

}  // namespace sectornav::tools
