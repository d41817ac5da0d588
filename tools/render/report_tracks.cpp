#include "render/report_tracks.hpp"

#include <algorithm>

#include "batch/run_stats.hpp"
#include "render/draw.hpp"
#include "render/opencv_canvas.hpp"
#include "render/style.hpp"

namespace sectornav::tools {

namespace {

std::vector<Vec2> track_of(const nlohmann::json& r) {
  std::vector<Vec2> out;
  if (!r.contains("track") || !r["track"].is_array()) return out;
  for (const nlohmann::json& p : r["track"])
    if (p.is_array() && p.size() == 2 && p[0].is_number() && p[1].is_number())
      out.push_back({p[0].get<double>() / 1000.0, p[1].get<double>() / 1000.0});
  return out;
}

}  // namespace

std::string tracks_png(const Scenario* sc, const std::vector<const nlohmann::json*>& runs,
                       double success_error_m, const std::string& title, int width_px) {
  std::vector<std::vector<Vec2>> tracks;
  std::vector<bool> ok;
  Box2 box{{1e300, 1e300}, {-1e300, -1e300}};
  const auto grow = [&](Vec2 p) {
    box.min = {std::min(box.min.x, p.x), std::min(box.min.y, p.y)};
    box.max = {std::max(box.max.x, p.x), std::max(box.max.y, p.y)};
  };
  for (const nlohmann::json* r : runs) {
    tracks.push_back(track_of(*r));
    ok.push_back(run_succeeded(*r, success_error_m));
    if (!sc)
      for (const Vec2 p : tracks.back()) grow(p);
  }
  if (sc) box = sc->map.bounds();
  if (box.min.x > box.max.x) box = {{0, 0}, {1, 1}};
  const double legend = 190;
  const double map_w = width_px - legend - 48;
  const double aspect = (box.max.y - box.min.y) / std::max(1e-9, box.max.x - box.min.x);
  const int height =
      static_cast<int>(std::clamp(map_w * aspect + 48 + style::kTitlePx, 220.0, 700.0));
  OpenCvCanvas c(width_px, height, box, static_cast<int>(legend), true, style::kTitlePx);
  const style::Layout l = style::Layout::with_text(12);
  if (sc) draw_map(c, *sc, true);
  // Successes first, failures over them; each run's end as a dot.
  int n_ok = 0, n_failed = 0;
  for (const bool failed_pass : {false, true})
    for (std::size_t i = 0; i < tracks.size(); ++i) {
      if (ok[i] == failed_pass || tracks[i].empty()) continue;
      const Rgb col = ok[i] ? style::kTruth : style::kTrackFailed;
      c.line(tracks[i], false, col, 1);
      c.circle(tracks[i].back(), 2.2 / c.scale_px_per_m(), col, 0);
      (ok[i] ? n_ok : n_failed)++;
    }
  if (sc) {
    style::draw_start(c, sc->robot.start, l.row_px);
    style::draw_goal(c, sc->robot.goal, sc->robot.goal_heading_rad, l.row_px);
  }
  style::draw_title(c, title, width_px - 30, l);
  const double x0 = c.width_px() - legend + 12;
  std::vector<style::LegendEntry> entries{
      {"succeeded (" + std::to_string(n_ok) + ")", style::kTruth, style::Glyph::Line},
      {"did not (" + std::to_string(n_failed) + ")", style::kTrackFailed, style::Glyph::Line}};
  if (sc) {
    entries.push_back({"wall", style::kWall, style::Glyph::ThickLine});
    entries.push_back({"start (heading)", style::kStart, style::Glyph::Start});
    entries.push_back({"goal", style::kGoal, style::Glyph::Goal});
  }
  const double y = style::draw_legend(c, x0, style::kTitlePx + 6, entries, l, legend - 18);
  if (sc) draw_scale_bar(c, *sc, x0, y + 8, l);
  return c.png_bytes();
}

}  // namespace sectornav::tools
