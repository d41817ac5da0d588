// `sectornav run`: one navigation run, its record, video and final frame.
#include <CLI/CLI.hpp>

#include <memory>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>
#include "backends/robots.hpp"
#include "backends/run_exec.hpp"
#include "cli/command.hpp"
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

struct RunOptions {
  BackendOptions backend;
  std::string scenario;
  std::optional<std::uint64_t> seed;
  std::string strategy;  // empty: navigator.strategy of the scenario
  bool no_noise = false;
  std::string json;
  std::string video, png;            // MP4 of the run, PNG of its final frame
  std::optional<double> png_at;      // ...or of the frame at this robot time, s
  std::optional<double> fps, speed;  // override video.fps, video.speed
  std::string size;                  // WxH, overrides video.size
  bool no_sectors = false;           // video.sectors: false
  std::string start;                 // "unknown": global localization first
  std::vector<std::string> sets;     // KEY=VALUE: scenario keys from the command line
};

using nlohmann::json;

int run_navigation(const RunOptions& o) {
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
  const RunOutcome r =
      execute_run(sc, o.backend, &out, !o.json.empty(), want_video ? &video : nullptr,
                  o.start.empty() ? 0 : nav::Navigator::kStartAnywhereScans);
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

namespace {

const CommandRegistration kRegistered{
    {8, "run", "One navigation run: plan, drive to localizable subgoals, scan, localize, repeat",
     [](CLI::App& c) -> Action {
       auto o = std::make_shared<RunOptions>();
       add_scenario(c, o->scenario);
       add_seed(c, o->seed, "Override sim.seed");
       c.add_option("--start", o->start,
                    "unknown: the navigator does not take robot.start; it localizes globally "
                    "(up to 3 scans with probe moves) before it plans");
       c.add_option("--strategy", o->strategy,
                    "sectors, fixed-interval or dead-reckoning (default: navigator.strategy)");
       add_no_noise(c, o->no_noise, "No sonar noise or dropouts, no random slip");
       add_json(c, o->json, "Write the run record as JSON ('-': standard output)");
       c.add_option("--video", o->video, "Write an MP4 video (H.264) of the run in simulated time")
           ->check(output_file({".mp4"}));
       c.add_option("--fps", o->fps, "Frames per second of the video (default video.fps, 30)");
       c.add_option("--speed", o->speed,
                    "Simulated seconds per second of video (default video.speed, 10)");
       c.add_option("--size", o->size, "WIDTHxHEIGHT of the video (default video.size, 1280x720)");
       c.add_option("--png", o->png, "Write the final frame as PNG")->check(output_file({".png"}));
       c.add_option("--png-at", o->png_at,
                    "With --png: write the frame at this robot time (s, as the frames' t) instead");
       c.add_flag("--no-sectors", o->no_sectors, "Do not tint the sectors in the video");
       c.add_option("--set", o->sets,
                    "KEY=VALUE: a scenario key from the command line, as batch --set with one "
                    "value (repeatable; replays a run of a parameter study)");
       add_backend(c, o->backend);
       return [o](const std::vector<std::string>&) { return run_navigation(*o); };
     }}};

}  // namespace

}  // namespace sectornav::tools
