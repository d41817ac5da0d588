// sectornav run / plan: the navigator end to end, and the roadmap alone.
#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <numbers>
#include <sstream>

#include "commands.hpp"
#include "draw.hpp"
#include "opencv_canvas.hpp"
#include "run_exec.hpp"
#include "run_json.hpp"
#include "sectornav/core/length_text.hpp"
#include "sectornav/nav/navigator.hpp"
#include "sectornav/nav/roadmap.hpp"
#include "sectornav/robot/description.hpp"
#include "sectornav/sectors/sector_map.hpp"
#include "sectornav/sim/sim_robot.hpp"

namespace sectornav::tools {

using nlohmann::json;

namespace {}  // namespace

nav::Roadmap build_roadmap(const Scenario& sc, const sectors::SectorMap& sm) {
  const robot::RobotDescription d = robot::amigobot();
  return nav::Roadmap::build(sc.map, sm, d.radius_m, sc.planner, sc.sim.seed);
}

int run_plan(const PlanOptions& o) {
  Scenario sc = load_scenario(o.scenario);
  if (o.seed) sc.sim.seed = *o.seed;
  const sectors::SectorMap sm = sectors::SectorMap::build(sc.map, sc.sonar);
  const nav::Roadmap rm = build_roadmap(sc, sm);
  const auto path = rm.plan(sc.robot.start.position(), sc.robot.goal);
  const nav::RoadmapStats& st = rm.stats();
  std::ostringstream text;
  text << "roadmap of " << sc.name << ": " << rm.nodes().size() << " nodes, " << rm.edges().size()
       << " edges, " << st.components << " component(s), " << nav::sampler_name(sc.planner.sampler)
       << " sampler, sector weight " << fixed(sc.planner.sector_weight, 2) << ", seed "
       << sc.planner.seed.value_or(sc.sim.seed) << "\n";
  text << "samples drawn " << st.samples_drawn << ", rejected " << st.samples_rejected << "; build "
       << fixed(st.build_s * 1e3, 1) << " ms\n";
  // Sector weighting: nodes per visibility number against the free area's share.
  std::vector<std::size_t> per_vis(sm.max_visibility_number() + 1, 0);
  std::vector<double> area(per_vis.size(), 0.0);
  for (const auto& n : rm.nodes())
    if (n.visibility >= 0) ++per_vis[static_cast<std::size_t>(n.visibility)];
  for (const auto& s : sm.sectors()) area[s.visibility_number()] += s.area_m2;
  const double free = sc.map.free_area();
  text << "visibility  nodes  share_of_nodes  share_of_area\n";
  for (std::size_t k = 0; k < per_vis.size(); ++k)
    text << "  " << k << "  " << per_vis[k] << "  "
         << fixed(100.0 * per_vis[k] / std::max<std::size_t>(1, rm.nodes().size()), 1) << " %  "
         << fixed(100.0 * area[k] / free, 1) << " %\n";
  int status = 0;
  if (path) {
    text << "path from " << format_point(sc.robot.start.position(), sc.units) << " to "
         << format_point(sc.robot.goal, sc.units) << ": " << path->points.size() << " waypoints, "
         << format_length(path->length_m(), sc.units) << "\n";
  } else {
    text << "no path from " << format_point(sc.robot.start.position(), sc.units) << " to "
         << format_point(sc.robot.goal, sc.units) << " " << unit_name(sc.units) << "\n";
    status = 1;
  }
  (o.json == "-" ? std::cerr : std::cout) << text.str();
  if (!o.png.empty()) {
    OpenCvCanvas canvas(1300, 1000, sc.map.bounds(), 330, true, style::kTitlePx);
    draw_plan_scene(canvas, sc, sm, rm, path ? &*path : nullptr);
    canvas.write_png(o.png);
  }
  if (!o.json.empty()) {
    json j = roadmap_json(rm);
    j["scenario"] = sc.name;
    j["path"] = path ? points_json(path->points) : json(nullptr);
    write_text(o.json, j.dump(1) + "\n");
  }
  return status;
}

RunOutcome execute_run(const Scenario& sc, const BackendOptions& backend, std::ostream* log,
                       bool want_record, const VideoOutput* video, int global_scans) {
  RunOutcome r;
  const auto wall0 = std::chrono::steady_clock::now();
  const sectors::SectorMap sm = sectors::SectorMap::build(sc.map, sc.sonar);
  nav::Roadmap rm = build_roadmap(sc, sm);
  const auto robot = make_robot(sc, backend, sc.robot.start);
  auto* sim_robot = dynamic_cast<sim::SimRobot*>(robot.get());

  nav::NavigatorHooks hooks;
  if (sim_robot) {
    hooks.true_pose = [&]() -> std::optional<Pose2> { return sim_robot->true_pose(); };
  } else {
    // An ARCOS simulator's SIMSTAT true pose; nothing on a real robot.
    hooks.true_pose = [&]() { return robot->ground_truth(); };
    if (log) hooks.scan_progress = scan_progress(*robot);
  }
  if (log) {
    *log << "run of " << sc.name << ", " << nav::strategy_name(sc.navigator.strategy)
         << " strategy, "
         << (sim_robot ? "seed " + std::to_string(sc.sim.seed) : "ARCOS robot " + backend.connect)
         << "; roadmap " << rm.nodes().size() << " nodes in " << fixed(rm.stats().build_s * 1e3, 1)
         << " ms\n";
    hooks.on_iteration = [&](const nav::IterationRecord& it) {
      end_progress();
      const Vec2 believed{it.belief_after.mean.x(), it.belief_after.mean.y()};
      *log << "iter " << it.index << ": subgoal " << format_point(it.subgoal.point, sc.units)
           << " (" << nav::reason_name(it.subgoal.reason) << "), drive " << it.drive << ", "
           << (it.scanned ? std::string("localization ") + nav::kind_name(it.localization.kind) +
                                " (" + std::to_string(it.localization.matches.size()) + " matches)"
                          : std::string("no scan"))
           << ", believed " << format_length(norm(believed - sc.robot.goal), sc.units)
           << " from the goal";
      if (it.true_after)
        *log << ", true error "
             << format_length(norm(believed - it.true_after->position()), sc.units);
      if (!it.note.empty()) *log << "; " << it.note.substr(0, it.note.size() - 2);
      *log << "\n";
    };
  }
  hooks.interrupted = [] { return interrupted().load(); };
  nav::Navigator navigator(*robot, sc.map, navigator_setup(sc), sm, rm, hooks);
  if (global_scans > 0) navigator.start_anywhere(global_scans);
  r.rec = navigator.run();
  if (log && global_scans > 0)
    *log << "start unknown: global localization took " << r.rec.global_scans << " scan(s) ("
         << r.rec.global_hypotheses << " hypotheses from the first)\n";
  if (log && r.rec.relocalizations > 0)
    *log << "lost on the way: " << r.rec.relocalizations << " global relocalization(s), "
         << r.rec.relocalizations_found << " found a pose (" << r.rec.relocalization_scans
         << " scans)\n";
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  if (video) {
    VideoOutput v = *video;
    v.hardware = sim_robot == nullptr;
    r.video = write_run_video(sc, sm, rm, r.rec, v);
  }
  if (sim_robot) r.contacts = sim_robot->world().contacts();
  r.hardware = sim_robot == nullptr;
  if (want_record) {
    r.record = run_json(sc, r.rec, rm);
    r.record.update(contact_fields(r.contacts));
    if (r.contacts) r.record["contacts"] = contact_events_json(*r.contacts);
    r.record["wall_time_s"] = r.wall_s;
  }
  return r;
}

json contact_fields(const std::optional<sim::Contacts>& c) {
  json j;
  auto put = [&](const char* kind, const sim::ContactTally* t) {
    j[std::string("collisions_") + kind] = t ? json(t->count) : json(nullptr);
    j[std::string("contact_") + kind + "_s"] = t ? json(t->duration_s) : json(nullptr);
    j[std::string("max_penetration_") + kind + "_m"] =
        t ? json(t->max_penetration_m) : json(nullptr);
  };
  put("known", c ? &c->known : nullptr);
  put("unknown", c ? &c->unknown : nullptr);
  put("mover", c ? &c->mover : nullptr);
  return j;
}

json contact_events_json(const sim::Contacts& c) {
  json events = json::array();
  for (const sim::ContactEvent& e : c.events)
    events.push_back({{"with", e.with == sim::ContactEvent::With::Known     ? "known"
                               : e.with == sim::ContactEvent::With::Unknown ? "unknown"
                                                                            : "mover"},
                      {"t_s", e.t_s},
                      {"point", {e.point.x, e.point.y}}});
  return events;
}

json run_summary(const Scenario& sc, const RunOutcome& r) {
  const nav::RunRecord& rec = r.rec;
  // The paper's hardware figure: the true position error of the belief just
  // before and just after the first successful localization.
  json first = nullptr;
  for (const nav::IterationRecord& it : rec.iterations)
    if (it.scanned && it.localization.kind != nav::LocalizationKind::Failed && it.true_at_scan) {
      const Vec2 t = it.true_at_scan->position();
      const nav::Belief& before = it.belief_at_scan;
      const nav::Belief& after = it.localization.belief;
      first = {{"kind", nav::kind_name(it.localization.kind)},
               {"error_before_m", norm(Vec2{before.mean.x(), before.mean.y()} - t)},
               {"error_after_m", norm(Vec2{after.mean.x(), after.mean.y()} - t)}};
      break;
    }
  json summary = {
      {"first_localization", first},
      {"scenario", sc.name},
      {"file", sc.source},
      {"seed", sc.sim.seed},
      {"strategy", nav::strategy_name(sc.navigator.strategy)},
      {"reached", rec.reached},
      {"reason", rec.reason},
      {"final_true_error_m",
       rec.final_true ? json(norm(rec.final_true->position() - sc.robot.goal)) : json(nullptr)},
      {"final_believed_error_m",
       norm(Vec2{rec.final_belief.mean.x(), rec.final_belief.mean.y()} - sc.robot.goal)},
      {"path_length_m", rec.travelled_m},
      {"global_scans", rec.global_scans > 0 ? json(rec.global_scans) : json(nullptr)},
      {"relocalizations", rec.relocalizations},
      {"iterations", rec.iterations.size()},
      {"localizations",
       {{"precise", rec.precise}, {"relaxed", rec.relaxed}, {"failed", rec.failed}}},
      {"sim_time_s", rec.robot_time_s},
      {"wall_time_s", r.wall_s},
      {"units", unit_name(sc.units)},
      {"track", track_json(rec)}};
  summary.update(contact_fields(r.contacts));
  return summary;
}

json track_json(const nav::RunRecord& rec) {
  // The true positions where known (the simulator, an ARCOS simulator's
  // SIMSTAT), else the believed ones; a point every 10 cm, in millimetres.
  json track = json::array();
  Vec2 last{1e300, 1e300};
  const auto add = [&](Vec2 p) {
    track.push_back({std::lround(p.x * 1000.0), std::lround(p.y * 1000.0)});
    last = p;
  };
  for (std::size_t i = 0; i < rec.trail.size(); ++i) {
    const nav::TrailPoint& t = rec.trail[i];
    const Vec2 p = t.true_pose ? t.true_pose->position() : t.believed.position();
    if (norm(p - last) >= 0.1 || i + 1 == rec.trail.size()) add(p);
  }
  return track;
}

void apply_strategy(Scenario& sc, const std::string& strategy) {
  if (strategy.empty()) return;
  const auto s = nav::parse_strategy(strategy);
  if (!s) throw UsageError("--strategy must be sectors, fixed-interval or dead-reckoning");
  sc.navigator.strategy = *s;
}

int run_run(const RunOptions& o) {
  Scenario sc = load_for_sim(o.scenario, o.no_noise, o.seed, o.sets);
  apply_strategy(sc, o.strategy);
  VideoOutput video;
  video.mp4 = o.video;
  video.png = o.png;
  if (o.png_at) {
    if (!(*o.png_at >= 0.0)) throw UsageError("--png-at must be a robot time >= 0 s");
    if (o.png.empty()) throw UsageError("--png-at needs --png FILE");
    video.png_at_s = o.png_at;
  }
  video.def = sc.video;
  if (o.fps) video.def.fps = *o.fps;
  if (o.speed) video.def.speed = *o.speed;
  if (o.no_sectors) video.def.sectors = false;
  if (!(video.def.fps > 0.0 && video.def.fps <= 240.0))
    throw UsageError("--fps must be in (0, 240]");
  if (!(video.def.speed > 0.0)) throw UsageError("--speed must be positive");
  if (!o.size.empty()) {
    int w = 0, h = 0;
    char x = 0;
    std::istringstream in(o.size);
    if (!(in >> w >> x >> h) || (x != 'x' && x != 'X') || !in.eof() || w < 64 || h < 64 ||
        w > 7680 || h > 7680)
      throw UsageError("--size must be WIDTHxHEIGHT in pixels (64 to 7680), got '" + o.size + "'");
    video.def.width_px = w;
    video.def.height_px = h;
  }
  if (!video.mp4.empty() && std::filesystem::path(video.mp4).extension() != ".mp4")
    throw UsageError("--video must name an .mp4 file, got '" + video.mp4 + "'");
  const bool want_video = !video.mp4.empty() || !video.png.empty();
  std::ostream& out = o.json == "-" ? std::cerr : std::cout;
  if (!o.start.empty() && o.start != "unknown")
    throw UsageError("--start takes 'unknown' (the robot is somewhere in free space), got '" +
                     o.start + "'");
  const RunOutcome r = execute_run(sc, o.backend, &out, !o.json.empty(),
                                   want_video ? &video : nullptr, o.start.empty() ? 0 : 3);
  const nav::RunRecord& rec = r.rec;
  const Vec2 final_believed{rec.final_belief.mean.x(), rec.final_belief.mean.y()};
  out << (rec.reached ? "reached" : "not reached") << ": " << rec.reason << "\n";
  if (rec.final_true)
    out << "true final error "
        << format_length(norm(rec.final_true->position() - sc.robot.goal), sc.units)
        << " (believed " << format_length(norm(final_believed - sc.robot.goal), sc.units) << ")";
  else
    out << "believed final error " << format_length(norm(final_believed - sc.robot.goal), sc.units);
  out << ", path length " << format_length(rec.travelled_m, sc.units) << ", "
      << rec.iterations.size() << " iterations, localizations: " << rec.precise << " precise, "
      << rec.relaxed << " relaxed, " << rec.failed << " failed\n";
  out << (r.hardware ? "robot time " : "simulated time ") << fixed(rec.robot_time_s, 1)
      << " s, wall time " << fixed(r.wall_s, 2) << " s";
  if (r.contacts) {
    const sim::Contacts& c = *r.contacts;
    out << "\ncontacts: known walls " << c.known.count << " (" << fixed(c.known.duration_s, 2)
        << " s), unknown obstacles " << c.unknown.count << " (" << fixed(c.unknown.duration_s, 2)
        << " s)";
    if (c.mover.count) out << ", movers that ran into the robot " << c.mover.count;
  }
  out << "\n";
  if (!video.mp4.empty())
    out << "video " << video.mp4 << ": " << r.video.frames << " frames, "
        << fixed(r.video.seconds, 1) << " s at " << fixed(video.def.fps, 0) << " fps, "
        << fixed(video.def.speed, 1) << "x, rendered in " << fixed(r.video.render_s, 2) << " s\n";
  if (!video.png.empty())
    out << (video.png_at_s ? "frame at t " + fixed(*video.png_at_s, 1) + " s " : "final frame ")
        << video.png << "\n";
  if (!o.json.empty()) write_text(o.json, r.record.dump() + "\n");
  return rec.reached ? 0 : 1;
}

}  // namespace sectornav::tools
