#include "formats/run_json.hpp"
#include "backends/robots.hpp"

#include <cmath>

#include "cli/common.hpp"

namespace sectornav::tools {

using nlohmann::json;

json points_json(const std::vector<Vec2>& points) {
  json a = json::array();
  for (const Vec2 p : points) a.push_back({p.x, p.y});
  return a;
}

json pose_json(const Pose2& p) {
  return {p.x_m, p.y_m, p.heading_rad};
}

json belief_json(const nav::Belief& b, double k) {
  json cov = json::array();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) cov.push_back(b.cov(i, j));
  const Ellipse e = b.ellipse(k);
  return {{"mean", {b.mean.x(), b.mean.y(), b.mean.z()}},
          {"cov", cov},
          {"ellipse",
           {{"k", k},
            {"center", {e.center.x, e.center.y}},
            {"semi_major_m", e.semi_major_m},
            {"semi_minor_m", e.semi_minor_m},
            {"angle_rad", e.angle_rad}}}};
}

json roadmap_json(const nav::Roadmap& rm) {
  json nodes = json::array();
  for (const nav::RoadmapNode& n : rm.nodes())
    nodes.push_back({{"position", {n.position.x, n.position.y}},
                     {"clearance_m", n.clearance_m},
                     {"sector", n.sector},
                     {"visibility", n.visibility}});
  json edges = json::array();
  for (const auto& [a, b] : rm.edges()) edges.push_back({a, b});
  return {{"sampler", nav::sampler_name(rm.def().sampler)},
          {"sector_weight", rm.def().sector_weight},
          {"radius_m", rm.free_space().radius_m()},
          {"build_s", rm.stats().build_s},
          {"components", rm.stats().components},
          {"nodes", nodes},
          {"edges", edges}};
}

namespace {

json localization_json(const nav::Localization& l) {
  json matches = json::array();
  for (const nav::Match& m : l.matches)
    matches.push_back({{"feature", m.feature},
                       {"range_m", m.measured.range_m},
                       {"bearing_rad", m.measured.bearing_rad}});
  return {{"kind", nav::kind_name(l.kind)},
          {"matches", matches},
          {"hypotheses", l.hypotheses.size()},
          {"measured_features", l.measured.size()},
          {"candidate_sectors", l.candidate_sectors}};
}

json readings_json(const robot::Scan& scan, const sim::EchoLog* echoes) {
  json a = json::array();
  for (const robot::ScanReading& r : scan.readings) {
    json item = {{"sonar", r.reading.sonar},
                 {"t_s", r.reading.t_s},
                 {"bearing_rad", r.bearing_rad},
                 {"origin", {r.origin.x, r.origin.y}},
                 {"range_m", r.reading.range_m ? json(*r.reading.range_m) : json(nullptr)},
                 {"source", nullptr}};
    if (const auto truth = echoes ? echoes->find(r.reading) : std::nullopt) {
      item["source"] = {{"kind", source_name(truth->source)},
                        {"id", truth->feature_id >= 0 ? json(truth->feature_id) : json(nullptr)}};
    }
    a.push_back(item);
  }
  return a;
}

json optional_pose(const std::optional<Pose2>& p) {
  return p ? pose_json(*p) : json(nullptr);
}

}  // namespace

json run_json(const Scenario& sc, const nav::RunRecord& rec, const nav::Roadmap& rm,
              const sim::EchoLog* echoes) {
  const double k = sc.localizer.k;
  json iterations = json::array();
  for (const nav::IterationRecord& it : rec.iterations) {
    json j = {{"index", it.index},
              {"t_start_s", it.t_start_s},
              {"t_end_s", it.t_end_s},
              {"belief_before", belief_json(it.belief_before, k)},
              {"path", points_json(it.path.points)},
              {"subgoal",
               {{"point", {it.subgoal.point.x, it.subgoal.point.y}},
                {"reason", nav::reason_name(it.subgoal.reason)},
                {"along_m", it.subgoal.along_m}}},
              {"drive", it.drive},
              {"scanned", it.scanned},
              {"belief_after", belief_json(it.belief_after, k)},
              {"true_at_scan", optional_pose(it.true_at_scan)},
              {"true_after", optional_pose(it.true_after)},
              {"note", it.note},
              {"obstacles", points_json(it.obstacles)},
              {"obstacle_radius_m", it.obstacle_radius_m}};
    if (it.scanned) {
      j["belief_at_scan"] = belief_json(it.belief_at_scan, k);
      j["scan_start_odometry"] = pose_json(it.scan.start);
      j["localization"] = localization_json(it.localization);
      j["explained_share"] = it.explained;
      j["heard_past_share"] = it.heard_past;
      j["readings"] = readings_json(it.scan, echoes);
    }
    iterations.push_back(j);
  }
  json trail = json::array();
  for (const nav::TrailPoint& t : rec.trail)
    trail.push_back({{"t_s", t.t_s},
                     {"believed", pose_json(t.believed)},
                     {"odometry", pose_json(t.odometry)},
                     {"true", optional_pose(t.true_pose)}});
  json blocked = json::array();
  for (const nav::BlockedSpot& s : rec.blocked)
    blocked.push_back({{"center", {s.center.x, s.center.y}},
                       {"radius_m", s.radius_m},
                       {"t_s", s.t_s},
                       {"forgotten_s", std::isfinite(s.forgotten_s) ? json(s.forgotten_s) : json()},
                       {"confirmed", s.confirmed}});
  const Vec2 believed{rec.final_belief.mean.x(), rec.final_belief.mean.y()};
  return {{"scenario", sc.name},
          {"seed", sc.sim.seed},
          {"strategy", nav::strategy_name(sc.navigator.strategy)},
          {"reached", rec.reached},
          {"reason", rec.reason},
          {"goal", {sc.robot.goal.x, sc.robot.goal.y}},
          {"final_belief", belief_json(rec.final_belief, k)},
          {"final_true", optional_pose(rec.final_true)},
          {"final_true_error_m",
           rec.final_true ? json(norm(rec.final_true->position() - sc.robot.goal)) : json(nullptr)},
          {"final_believed_error_m", norm(believed - sc.robot.goal)},
          {"path_length_m", rec.travelled_m},
          {"global_localization",
           rec.global_scans > 0
               ? json({{"scans", rec.global_scans}, {"hypotheses", rec.global_hypotheses}})
               : json(nullptr)},
          {"relocalizations",
           {{"tried", rec.relocalizations},
            {"found", rec.relocalizations_found},
            {"scans", rec.relocalization_scans}}},
          {"localizations",
           {{"precise", rec.precise}, {"relaxed", rec.relaxed}, {"failed", rec.failed}}},
          {"sim_time_s", rec.robot_time_s},
          {"navigator_wall_time_s", rec.wall_time_s},
          {"roadmap",
           {{"nodes", rm.nodes().size()},
            {"edges", rm.edges().size()},
            {"build_s", rm.stats().build_s}}},
          {"blocked", blocked},
          {"iterations", iterations},
          {"trail", trail}};
}

}  // namespace sectornav::tools
