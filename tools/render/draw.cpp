#include "render/draw.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include "sectornav/core/length_text.hpp"

namespace sectornav::tools {

namespace {

// Pixels on the right of the map PNGs for the legend.
std::vector<Ring> rings_of(const PolygonWithHoles& p) {
  std::vector<Ring> rings{p.outer};
  rings.insert(rings.end(), p.holes.begin(), p.holes.end());
  return rings;
}

void draw_unknown(Canvas& c, const sim::UnknownObstacle& u) {
  if (u.shape == sim::UnknownObstacle::Shape::Circle) {
    c.circle(u.center, u.radius_m, style::kUnknownFill, 0);
    c.circle(u.center, u.radius_m, style::kUnknownEdge, 1.5);
  } else {
    c.fill({u.polygon}, style::kUnknownFill, 1.0);
    c.line(u.polygon, true, style::kUnknownEdge, 1.5);
  }
}

// The legend rows of what draw_map() draws with its unknown objects.
std::vector<style::LegendEntry> map_legend(const Scenario& sc) {
  std::vector<style::LegendEntry> entries{{"wall", style::kWall, style::Glyph::ThickLine}};
  if (sc.map.obstacle_count() > 0)
    entries.push_back({"obstacle of the map", style::kKnownObstacle, style::Glyph::Swatch});
  if (!sc.world.unknown_obstacles.empty())
    entries.push_back({"object the map lacks", style::kUnknownFill, style::Glyph::Swatch});
  return entries;
}

// The legend column's left edge in the map PNGs: beside the map, at least
// 200 px from the picture's right edge.
double column_x(const Canvas& c, const Scenario& sc) {
  const double legend_w = c.width_px() - (c.to_screen(sc.map.bounds().max).x + 24);
  return c.width_px() - std::max(200.0, legend_w) + 12;
}

std::string title_of(const Scenario& sc, const std::string& what) {
  return sc.name + ": " + what;
}

}  // namespace

void draw_map(Canvas& c, const Scenario& sc, bool unknown) {
  for (std::size_t k = 0; k < sc.map.obstacle_count(); ++k)
    c.fill({sc.map.obstacle(k)}, style::kKnownObstacle, 1.0);
  for (const Ring& r : sc.map.rings()) c.line(r, true, style::kWall, 2);
  if (unknown)
    for (const sim::UnknownObstacle& u : sc.world.unknown_obstacles) draw_unknown(c, u);
}

void draw_sectors(Canvas& c, const sectors::SectorMap& sm, bool tint) {
  for (const sectors::Sector& s : sm.sectors()) {
    const std::size_t k = s.visibility_number();
    c.fill(rings_of(s.polygon), tint ? style::visibility_tint(k) : style::visibility(k), 1.0);
  }
}

double draw_scale_bar(Canvas& c, const Scenario& sc, double x0, double y, const style::Layout& l) {
  const double unit = sc.unit_m();
  double len_units = 1.0;
  while (len_units * unit * c.scale_px_per_m() < 40) len_units *= 10;
  while (len_units * unit * c.scale_px_per_m() > 120) len_units /= 2;
  const double px = len_units * unit * c.scale_px_per_m();
  c.screen_rect(x0, y, px, 4, style::kText);
  char buf[64];
  std::snprintf(buf, sizeof buf, "%g %s", len_units, unit_name(sc.units));
  c.screen_text(x0, y + 8, buf, style::kText, l.text_px);
  return y + 8 + l.row_px;
}

std::vector<style::LegendEntry> draw_sector_scene(Canvas& c, const Scenario& sc,
                                                  const sectors::SectorMap& sm, bool feature_ids) {
  using style::Glyph;
  const style::Layout l = style::Layout::for_height(c.height_px());
  draw_sectors(c, sm, false);
  for (const sectors::Sector& s : sm.sectors())
    for (const Ring& r : rings_of(s.polygon)) c.line(r, true, style::kPaper, 1);
  draw_map(c, sc, true);
  constexpr Rgb kWallId{0, 60, 140}, kCornerId{150, 20, 20};
  std::size_t ids_drawn = 0;
  if (feature_ids) {
    // Beside the feature, on the free side: a wall's id off its middle, a
    // corner's off its vertex along the bisector, each on a white halo. An
    // id that would overlap one drawn before is moved twice as far out, and
    // where it still would, left out (a scanned building's thousands of
    // features would bury the picture under them).
    const double off = 1.1 * l.text_px / c.scale_px_per_m();
    const double h = l.text_px * 0.9, bucket = 4.0 * h;
    struct Box {
      double x, y, w;
    };
    std::map<std::pair<long, long>, std::vector<Box>> drawn;
    const auto key = [&](double x, double y) {
      return std::pair<long, long>{static_cast<long>(std::floor(x / bucket)),
                                   static_cast<long>(std::floor(y / bucket))};
    };
    const auto overlaps = [&](const Box& box) {
      const auto [bx, by] = key(box.x, box.y);
      for (long i = bx - 1; i <= bx + 1; ++i)
        for (long j = by - 1; j <= by + 1; ++j) {
          const auto it = drawn.find({i, j});
          if (it == drawn.end()) continue;
          for (const Box& o : it->second)
            if (box.x < o.x + o.w + 2 && o.x < box.x + box.w + 2 && std::abs(box.y - o.y) < h + 2)
              return true;
        }
      return false;
    };
    for (const sectors::Feature& f : sm.features()) {
      const bool wall = f.kind == sectors::FeatureKind::Wall;
      const std::string id = std::to_string(f.id);
      const double w = c.screen_text_width_px(id, h);
      // Every id is narrower than a bucket: the neighbouring buckets hold
      // all that can overlap it.
      for (const double out : {1.0, 2.0}) {
        const Vec2 at =
            (wall ? (f.a + f.b) * 0.5 : f.a) + f.normal * (out * (wall ? off : 1.7 * off));
        const Vec2 px = c.to_screen(at);
        const Box box{px.x, px.y, w};
        if (overlaps(box)) continue;
        drawn[key(box.x, box.y)].push_back(box);
        style::halo_text(c, at, id, wall ? kWallId : kCornerId, h);
        ++ids_drawn;
        break;
      }
    }
  }
  const double mark = l.row_px * 1.1;
  style::draw_start(c, sc.robot.start, mark);
  style::draw_goal(c, sc.robot.goal, sc.robot.goal_heading_rad, mark);

  std::size_t walls = 0, corners = 0;
  for (const auto& f : sm.features()) (f.kind == sectors::FeatureKind::Wall ? walls : corners)++;
  style::draw_title(
      c,
      title_of(sc, std::to_string(sm.sectors().size()) + " sectors; " + std::to_string(walls) +
                       " walls, " + std::to_string(corners) + " concave corners"),
      c.width_px() - 30, l);
  const double x0 = column_x(c, sc);
  double y = style::kTitlePx + 8;
  const double column = c.width_px() - x0 - 6;
  // One text size for the whole column: the largest at which all of it fits.
  const auto hist = sm.visibility_histogram();
  std::vector<std::string> all{"sectors by visibility number", "object the map lacks",
                               "obstacle of the map", "12  wall id", "7  corner id"};
  for (std::size_t k = 0; k < hist.size(); ++k)
    all.push_back(std::to_string(k) + "  (" + std::to_string(hist[k]) + " sectors)");
  const std::string ids_fit = "ids where they fit: " + std::to_string(ids_drawn) + " of " +
                              std::to_string(sm.features().size());
  if (feature_ids && ids_drawn < sm.features().size()) all.push_back(ids_fit);
  const style::Layout cl =
      style::Layout::with_text(style::fitting_text_px(c, all, column - l.row_px - 8, l.text_px));
  style::column_text(c, x0, y, "sectors by visibility number", style::kText, column, cl.text_px);
  y += cl.row_px;
  // The fixed scale, one row per number, with the sectors of each.
  for (std::size_t k = 0; k <= style::kMaxVisibility; ++k) {
    std::size_t n = 0;
    for (std::size_t j = k; j < hist.size() && (j == k || k == style::kMaxVisibility); ++j)
      n += hist[j];
    c.screen_rect(x0, y + 2, cl.row_px, cl.row_px - 4, style::visibility(k));
    style::column_text(c, x0 + cl.row_px + 8, y + (cl.row_px - cl.text_px) / 2,
                       std::to_string(k) + (k == style::kMaxVisibility ? "+" : "") +
                           (n ? "  (" + std::to_string(n) + " sectors)" : ""),
                       n ? style::kText : Rgb{160, 160, 160}, column - cl.row_px - 8, cl.text_px);
    y += cl.row_px;
  }
  y += cl.row_px * 0.5;
  std::vector<style::LegendEntry> entries = map_legend(sc);
  entries.push_back({"start (heading)", style::kStart, Glyph::Start});
  entries.push_back({"goal", style::kGoal, Glyph::Goal});
  y = style::draw_legend(c, x0, y, entries, cl, c.width_px() - x0 - 6);
  if (feature_ids) {
    style::column_text(c, x0, y + 2, "12  wall id", kWallId, column, cl.text_px);
    style::column_text(c, x0, y + 2 + cl.row_px, "7  corner id", kCornerId, column, cl.text_px);
    y += 2 * cl.row_px;
    if (ids_drawn < sm.features().size()) {
      style::column_text(c, x0, y + 2, ids_fit, style::kText, column, cl.text_px);
      y += cl.row_px;
    }
  }
  draw_scale_bar(c, sc, x0, y + cl.row_px * 0.5, cl);
  return entries;
}

std::vector<style::LegendEntry> draw_plan_scene(Canvas& c, const Scenario& sc,
                                                const sectors::SectorMap& sm,
                                                const nav::Roadmap& rm, const nav::Path* path) {
  using style::Glyph;
  const style::Layout l = style::Layout::for_height(c.height_px());
  draw_sectors(c, sm, true);
  for (const auto& [a, b] : rm.edges())
    c.line({rm.nodes()[a].position, rm.nodes()[b].position}, false, style::kRoadmap, 1.0);
  draw_map(c, sc, true);
  const double node_r = 2.6 / c.scale_px_per_m();
  for (const nav::RoadmapNode& n : rm.nodes()) {
    const std::size_t k = n.visibility < 0 ? 0 : static_cast<std::size_t>(n.visibility);
    c.circle(n.position, node_r, style::visibility(k), 0.0);
  }
  for (const nav::BlockedSpot& s : rm.free_space().blocked())
    c.circle(s.center, s.radius_m, style::kBump, 2.0);
  if (path) c.line(path->points, false, style::kPath, 3.0);
  const double mark = l.row_px * 1.1;
  style::draw_start(c, sc.robot.start, mark);
  style::draw_goal(c, sc.robot.goal, sc.robot.goal_heading_rad, mark);

  std::string what = "roadmap of " + std::to_string(rm.nodes().size()) + " nodes, " +
                     std::to_string(rm.edges().size()) + " edges; ";
  what += path ? "path " + format_length(path->length_m(), sc.units, -1) : std::string("no path");
  style::draw_title(c, title_of(sc, what), c.width_px() - 30, l);
  const double x0 = column_x(c, sc);
  double y = style::kTitlePx + 8;
  // One text size for the whole column: the largest at which all of it fits.
  const style::Layout cl = style::Layout::with_text(style::fitting_text_px(
      c, {"object the map lacks", "nodes and sectors (faint)", "by visibility number"},
      c.width_px() - x0 - 6 - l.row_px - 8, l.text_px));
  std::vector<style::LegendEntry> entries = map_legend(sc);
  entries.push_back({"roadmap edge", style::kRoadmap, Glyph::Line});
  if (path) entries.push_back({"path", style::kPath, Glyph::ThickLine});
  if (!rm.free_space().blocked().empty())
    entries.push_back({"blocked spot", style::kBump, Glyph::Ring});
  entries.push_back({"start (heading)", style::kStart, Glyph::Start});
  entries.push_back({"goal", style::kGoal, Glyph::Goal});
  y = style::draw_legend(c, x0, y, entries, cl, c.width_px() - x0 - 6);
  y += cl.row_px * 0.5;
  const double column = c.width_px() - x0 - 6;
  style::column_text(c, x0, y, "nodes and sectors (faint)", style::kText, column, cl.text_px);
  y += cl.row_px;
  style::column_text(c, x0, y, "by visibility number", style::kText, column, cl.text_px);
  y += cl.row_px;
  const auto hist = sm.visibility_histogram();
  y = style::draw_visibility_scale(c, x0, y, column, false, &hist, cl);
  draw_scale_bar(c, sc, x0, y + cl.row_px * 0.5, cl);
  return entries;
}

}  // namespace sectornav::tools
