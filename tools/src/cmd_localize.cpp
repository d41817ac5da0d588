// `sectornav localize`: one simulated scan at a true pose, one localization
// from a stated belief.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <optional>
#include <sstream>

#include "commands.hpp"
#include "scenario/scenario.hpp"
#include "sectornav/core/rng.hpp"
#include "sectornav/core/stats.hpp"
#include "sectornav/nav/global_localizer.hpp"
#include "sectornav/nav/localizer.hpp"
#include "sectornav/nav/mcl.hpp"
#include "sectornav/robot/scan.hpp"
#include "sectornav/sectors/features.hpp"
#include "sectornav/sim/sim_robot.hpp"

namespace sectornav::tools {

using nlohmann::json;

namespace {

// --true must be where the robot can stand.
void check_truth(const Scenario& sc, const sim::SimRobot& robot, const Pose2& truth) {
  if (!sc.map.in_free_space(truth.position()))
    throw UsageError("--true lies outside the free space of " + sc.source);
  if (robot.world().collides(truth))
    throw UsageError("--true: the robot's footprint there overlaps a wall or an obstacle of " +
                     sc.source);
}

// What global localization came to after its scans.
struct GlobalTrial {
  nav::LocalizationKind kind = nav::LocalizationKind::Failed;
  nav::Belief belief;
  Pose2 truth;                           // where the robot ended (the estimate is of this pose)
  std::size_t hypotheses = 0;            // after the first scan
  double compute_s = 0.0;                // proposals, confirmations and move choices
  std::vector<robot::Scan> scans;        // as taken, for other methods on the same trial
  std::vector<nav::OdometryStep> steps;  // the odometry between them
};

// Global localization of the simulated robot standing at `truth`: a scan,
// then up to max_scans - 1 probe moves and scans until one hypothesis is
// decided. A move is made by placing the robot at the moved pose, with the
// slip a short move has (2 % of the distance, 1 degree); the localizer gets
// the commanded move as odometry.
GlobalTrial localize_globally(sim::SimRobot& robot, const nav::GlobalLocalizer& g, Pose2 truth,
                              int max_scans, Rng& rng, const nav::MotionModelDef& motion) {
  GlobalTrial t;
  robot.place(truth);
  robot::Scan scan = robot::scan(robot);
  t.scans.push_back(scan);
  auto t0 = std::chrono::steady_clock::now();
  std::vector<nav::PoseHypothesis> h = g.propose(scan);
  t.hypotheses = h.size();
  while (static_cast<int>(t.scans.size()) < max_scans &&
         (h.empty() || !nav::GlobalLocalizer::decided(h))) {
    // Nothing proposed: go where more can be heard and start again.
    const bool lost = h.empty();
    const std::vector<nav::ProbeMove> moves = lost ? g.explore(scan) : g.probes(h, &scan);
    t.compute_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    // The first move the robot can make (where the best hypothesis is wrong,
    // its move may lead into a wall: the robot's bumper or sonar would stop
    // it; here the next move is taken).
    std::optional<nav::ProbeMove> made;
    Pose2 next;
    for (const nav::ProbeMove& move : moves) {
      const double heading = wrap_angle(truth.heading_rad + move.turn_rad + kDeg * rng.normal());
      const double forward = move.forward_m * (1.0 + 0.02 * rng.normal());
      bool blocked = false;
      for (double s = 0.0; s <= forward && !blocked; s += 0.05)
        blocked = robot.world().collides(
            {truth.x_m + s * std::cos(heading), truth.y_m + s * std::sin(heading), heading});
      if (blocked) continue;
      next = {truth.x_m + forward * std::cos(heading), truth.y_m + forward * std::sin(heading),
              heading};
      made = move;
      break;
    }
    if (!made) break;
    const nav::ProbeMove move = *made;
    truth = next;
    robot.place(truth);
    scan = robot::scan(robot);
    t.scans.push_back(scan);
    t.steps.push_back(nav::OdometryStep{move.turn_rad, move.forward_m, 0.0});
    t0 = std::chrono::steady_clock::now();
    h = lost ? g.propose(scan) : g.confirm(h, t.steps.back(), motion, scan);
  }
  t.compute_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  t.truth = truth;
  if (!h.empty()) {
    t.kind = h.front().kind;
    t.belief = h.front().belief;
  }
  return t;
}

}  // namespace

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

struct MethodStats {
  std::string method;
  int success = 0, precise = 0, relaxed = 0, failed = 0, inside = 0;
  std::vector<double> pos_err, head_err;
  double time_s = 0.0;
};

}  // namespace

int run_eval_localize(const EvalLocalizeOptions& o) {
  Scenario sc = load_scenario(o.scenario);
  if (o.seed) sc.sim.seed = *o.seed;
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
  sim::SimRobot robot(sim_robot_def(sc));
  Rng rng = Rng(sc.sim.seed).stream(7);
  std::vector<MethodStats> stats;
  const std::vector<std::string> methods = !o.methods.empty() ? o.methods
                                           : o.global ? std::vector<std::string>{"global-sectors"}
                                                      : nav::localizer_names();
  for (const std::string& m : methods)
    if ((m.rfind("global-", 0) == 0) != o.global)
      throw UsageError("--methods " + m + ": " +
                       (o.global ? "--global takes the methods global-sectors and global-mcl-field"
                                 : "a global method needs --global"));
  // The likelihood field, a precomputation like the sectors, shared by the
  // trials (its build time is reported apart).
  const auto f0 = std::chrono::steady_clock::now();
  const nav::LikelihoodField field(sm.features());
  const double field_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - f0).count();
  int global_scans = 0;
  for (const std::string& m : methods) {
    MethodStats st;
    st.method = m;
    stats.push_back(st);
  }
  if (o.unknown_in_view && sc.world.unknown_obstacles.empty())
    throw UsageError("--unknown-in-view: " + sc.source + " has no world.unknown_obstacles");
  const sectors::Occluders occluders(sc.map);
  // True when p sees a point of some unknown obstacle within sonar range.
  auto unknown_in_view = [&](Vec2 p) {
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
  };
  const Box2 b = sc.map.bounds();
  const double clearance = robot.description().radius_m + 0.02;
  std::ostringstream trials_csv;
  trials_csv << "trial,method,true_x,true_y,true_heading,believed_x,believed_y,believed_heading,"
                "sector,visibility_number,regions,kind,estimate_x,estimate_y,estimate_heading,"
                "position_error,heading_error,inside,hypotheses,matched_features\n";
  int done = 0;
  long attempts = 0;
  while (done < o.trials) {
    if (++attempts > 1000L * o.trials + 100000)
      throw UsageError("no room to turn in place in the free space of " + sc.source);
    const Pose2 truth{b.min.x + rng.uniform() * (b.max.x - b.min.x),
                      b.min.y + rng.uniform() * (b.max.y - b.min.y),
                      wrap_angle(2 * std::numbers::pi * rng.uniform())};
    if (!sc.map.in_free_space(truth.position()) || sc.map.clearance(truth.position()) < clearance)
      continue;
    if (robot.world().collides(truth)) continue;
    if (o.unknown_in_view && !unknown_in_view(truth.position())) continue;
    const auto sector = sm.locate(truth.position());
    if (!sector || static_cast<int>(sm.sectors()[*sector].visibility_number()) < o.min_visibility)
      continue;
    robot.place(truth);
    const robot::Scan scan = robot::scan(robot);
    nav::Belief prior;
    prior.mean = {truth.x_m + sxy * rng.normal(), truth.y_m + syy * rng.normal(),
                  wrap_angle(truth.heading_rad + sh * rng.normal())};
    prior.cov = Eigen::Vector3d(sxy * sxy, syy * syy, sh * sh).asDiagonal();
    const std::uint64_t trial_seed = sc.sim.seed * 1000003ULL + static_cast<std::uint64_t>(done);
    // Global: the sector hypotheses choose the probe moves; every global
    // method gets the same scans and odometry.
    std::optional<GlobalTrial> g;
    if (o.global) {
      Rng moves = Rng(trial_seed).stream(11);
      g = localize_globally(robot, global, truth, o.scans, moves, sc.motion);
      global_scans += static_cast<int>(g->scans.size());
    }
    for (MethodStats& st : stats) {
      nav::MclDef md;
      md.seed = trial_seed;
      nav::Localization r;
      Pose2 at = truth;  // where the robot is when the estimate is made
      if (st.method == "global-sectors") {
        r.kind = g->kind;
        r.belief = g->belief;
        at = g->truth;
        st.time_s += g->compute_s;
      } else if (g) {  // global-mcl-field: AMCL's global initialisation
        md.model = nav::MclDef::Model::LikelihoodField;
        md.particles = 5000;
        const nav::Mcl mcl(sm, md, &field);
        const auto t0 = std::chrono::steady_clock::now();
        r = mcl.localize_global(sc.map, g->scans, g->steps, sc.motion);
        st.time_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        at = g->truth;
      } else {
        const auto localizer = nav::make_localizer(st.method, sm, def, md, &field);
        const auto t0 = std::chrono::steady_clock::now();
        r = localizer->localize(prior, scan);
        st.time_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      }
      const double pe = norm(r.belief.pose().position() - at.position());
      const double he = std::abs(wrap_angle(r.belief.mean.z() - at.heading_rad));
      if (r.kind == nav::LocalizationKind::Precise) ++st.precise;
      if (r.kind == nav::LocalizationKind::Relaxed) ++st.relaxed;
      if (r.kind == nav::LocalizationKind::Failed) ++st.failed;
      const bool inside = r.belief.ellipse(def.k).contains(at.position());
      if (inside) ++st.inside;
      // Success: localized, and the position error is below the prior's sigma
      // (global: within 3 in and 3 degrees).
      if (r.kind != nav::LocalizationKind::Failed &&
          (o.global ? pe <= 3 * 0.0254 && he <= 3 * kDeg : pe < std::min(sxy, syy)))
        ++st.success;
      st.pos_err.push_back(pe);
      st.head_err.push_back(he);
      if (!o.trials_csv.empty()) {
        std::string ids;
        for (const nav::Match& m : r.matches) {
          if (!ids.empty()) ids += ' ';
          ids += std::to_string(m.feature);
        }
        trials_csv << done << "," << st.method << "," << at.x_m / u << "," << at.y_m / u << ","
                   << at.heading_rad / kDeg << ",";
        if (o.global)
          trials_csv << ",,";  // no prior
        else
          trials_csv << prior.mean.x() / u << "," << prior.mean.y() / u << ","
                     << prior.mean.z() / kDeg;
        trials_csv << "," << *sector << "," << sm.sectors()[*sector].visibility_number() << ","
                   << r.measured.size() << "," << nav::kind_name(r.kind) << ","
                   << r.belief.mean.x() / u << "," << r.belief.mean.y() / u << ","
                   << r.belief.mean.z() / kDeg << "," << pe / u << "," << he / kDeg << "," << inside
                   << "," << r.hypotheses.size() << "," << ids << "\n";
      }
    }
    ++done;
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
  table << "method            success  precise  relaxed  failed  pos_med  pos_p95  head_med  "
           "head_p95  "
           "inside  ms/update\n";
  std::ostringstream csv;
  csv << "method,trials,success_rate,precise,relaxed,failed,median_position_error_m,"
         "p95_position_error_m,median_heading_error_rad,p95_heading_error_rad,inside_rate,"
         "mean_time_s\n";
  json rows = json::array();
  for (const MethodStats& st : stats) {
    const double n = o.trials;
    char line[256];
    std::snprintf(line, sizeof line,
                  "%-16s  %6.1f%%  %7d  %7d  %6d  %7.2f  %7.2f  %8.2f  %8.2f  %5.1f%%  %9.3f\n",
                  st.method.c_str(), 100 * st.success / n, st.precise, st.relaxed, st.failed,
                  sample_quantile(st.pos_err, 0.5) / u, sample_quantile(st.pos_err, 0.95) / u,
                  sample_quantile(st.head_err, 0.5) / kDeg,
                  sample_quantile(st.head_err, 0.95) / kDeg, 100 * st.inside / n,
                  1e3 * st.time_s / n);
    table << line;
    csv << st.method << "," << o.trials << "," << st.success / n << "," << st.precise << ","
        << st.relaxed << "," << st.failed << "," << sample_quantile(st.pos_err, 0.5) << ","
        << sample_quantile(st.pos_err, 0.95) << "," << sample_quantile(st.head_err, 0.5) << ","
        << sample_quantile(st.head_err, 0.95) << "," << st.inside / n << "," << st.time_s / n
        << "\n";
    rows.push_back({{"method", st.method},
                    {"trials", o.trials},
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
  table << "(units: " << unit_name(sc.units) << " and degrees; success: "
        << (o.global ? "within 3 in and 3 degrees of the true pose"
                     : "localized with a position error below the belief's sigma")
        << ")\n";
  (o.json == "-" ? std::cerr : std::cout) << table.str();
  if (!o.csv.empty()) write_text(o.csv, csv.str());
  if (!o.trials_csv.empty()) write_text(o.trials_csv, trials_csv.str());
  if (!o.json.empty())
    write_text(
        o.json,
        json({{"scenario", sc.name}, {"seed", sc.sim.seed}, {"methods", rows}}).dump(1) + "\n");
  return 0;
}

}  // namespace sectornav::tools
