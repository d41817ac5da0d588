// `sectornav localize`: one simulated scan at a true pose, one localization
// from a stated belief.

#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>

#include "commands.hpp"
#include "sectornav/core/scenario.hpp"
#include "sectornav/nav/mcl.hpp"
#include "sectornav/nav/sector_localizer.hpp"
#include "sectornav/robot/scan.hpp"
#include "sectornav/sim/sim_robot.hpp"

namespace sectornav::tools {

using nlohmann::json;

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

std::string fmt(double v, int precision = 2) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*f", precision, v);
  return buf;
}

}  // namespace

int run_localize(const LocalizeOptions& o) {
  Scenario sc = load_scenario(o.scenario);
  if (o.seed) sc.sim.seed = *o.seed;
  const double u = sc.unit_m();
  const Pose2 truth{o.truth[0] * u, o.truth[1] * u, wrap_angle(o.truth[2] * kDeg)};
  const Pose2 believed{o.believed[0] * u, o.believed[1] * u, wrap_angle(o.believed[2] * kDeg)};
  if (!(o.sigma[0] > 0 && o.sigma[1] > 0 && o.sigma[2] > 0))
    throw UsageError("--sigma: every standard deviation must be positive");
  if (!sc.map.in_free_space(truth.position()))
    throw UsageError("--true lies outside the free space of " + sc.source);
  sim::SimRobot robot(sc);
  if (robot.world().collides(truth))
    throw UsageError("--true: the robot's footprint there overlaps a wall or an obstacle of " +
                     sc.source);
  robot.place(truth);
  const robot::Scan scan = robot::scan(robot);

  const sectors::SectorMap sm = sectors::SectorMap::build(sc.map, sc.sonar);
  nav::SectorLocalizerDef def;
  def.k = sc.localizer.sigma_k;
  const nav::SectorLocalizer localizer(sm, def);
  nav::Belief prior;
  prior.mean = {believed.x_m, believed.y_m, believed.heading_rad};
  prior.cov = Eigen::Vector3d(std::pow(o.sigma[0] * u, 2), std::pow(o.sigma[1] * u, 2),
                              std::pow(o.sigma[2] * kDeg, 2))
                  .asDiagonal();
  const auto t0 = std::chrono::steady_clock::now();
  nav::MclDef mcl_def;
  mcl_def.model =
      o.method == "mcl-raycast" ? nav::MclDef::Model::RayCast : nav::MclDef::Model::Sectors;
  mcl_def.seed = sc.sim.seed;
  mcl_def.beam_half_angle_rad = sc.sonar.beam_half_angle_rad;
  nav::Mcl mcl(sm, mcl_def);
  const nav::Localization r = o.method == "ekf"               ? localizer.localize_ekf(prior, scan)
                              : o.method.rfind("mcl", 0) == 0 ? mcl.localize(prior, scan)
                                                              : localizer.localize(prior, scan);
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
  text << "  estimate " << fmt(est.x_m / u) << ", " << fmt(est.y_m / u) << " " << unit << ", "
       << fmt(est.heading_rad / kDeg, 1) << " deg; error " << fmt(pos_err / u) << " " << unit
       << ", " << fmt(head_err / kDeg) << " deg\n";
  text << "  " << fmt(def.k, 0) << "-sigma ellipse " << fmt(e.semi_major_m / u) << " x "
       << fmt(e.semi_minor_m / u) << " " << unit << " at " << fmt(e.angle_rad / kDeg, 1)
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
       << " candidate sectors; " << fmt(took_s * 1e3, 3) << " ms\n";
  (o.json == "-" ? std::cerr : std::cout) << text.str();
  if (!o.json.empty()) {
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
                      {"hypotheses", r.hypotheses.size()},
                      {"time_s", took_s}};
    write_text(o.json, out.dump(1) + "\n");
  }
  return r.kind == nav::LocalizationKind::Failed ? 1 : 0;
}

}  // namespace sectornav::tools
