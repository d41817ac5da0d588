// One navigation run on a backend, and its records: what `run`, `batch`
// and the tests share.
#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <numbers>
#include <sstream>

#include "backends/robots.hpp"
#include "backends/run_exec.hpp"

#include "backends/run_exec.hpp"
#include "cli/common.hpp"
#include "formats/run_json.hpp"
#include "render/draw.hpp"
#include "render/opencv_canvas.hpp"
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
    v.echoes = sim_robot ? &sim_robot->echoes() : nullptr;
    r.video = write_run_video(sc, sm, rm, r.rec, v);
  }
  if (sim_robot) {
    r.contacts = sim_robot->world().contacts();
    r.echoes = std::make_shared<const sim::EchoLog>(sim_robot->echoes());
  }
  r.hardware = sim_robot == nullptr;
  if (want_record) {
    r.record = run_json(sc, r.rec, rm, r.echoes.get());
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

}  // namespace sectornav::tools
