#include "draw.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace sectornav::tools {

Rgb visibility_color(std::size_t k, std::size_t max) {
  if (k == 0) return {225, 225, 225};
  // A perceptually ordered ramp (viridis-like) sampled at k / max.
  static const Rgb ramp[] = {{68, 1, 84},    {72, 40, 120},  {62, 74, 137},  {49, 104, 142},
                             {38, 130, 142}, {31, 158, 137}, {53, 183, 121}, {109, 205, 89},
                             {180, 222, 44}, {253, 231, 37}};
  const double t = max <= 1 ? 1.0 : double(k - 1) / double(max - 1);
  const double x = t * 9.0;
  const int i = std::min(8, int(x));
  const double f = x - i;
  const Rgb a = ramp[i], b = ramp[i + 1];
  auto mix = [f](std::uint8_t u, std::uint8_t v) {
    return std::uint8_t(std::lround(u + (v - u) * f));
  };
  return {mix(a.r, b.r), mix(a.g, b.g), mix(a.b, b.b)};
}

void draw_sector_scene(Canvas& c, const Scenario& sc, const sectors::SectorMap& sm,
                       bool feature_ids) {
  const std::size_t vmax = std::max<std::size_t>(1, sm.max_visibility_number());
  for (const sectors::Sector& s : sm.sectors()) {
    std::vector<Ring> rings{s.polygon.outer};
    rings.insert(rings.end(), s.polygon.holes.begin(), s.polygon.holes.end());
    c.fill(rings, visibility_color(s.visibility_number(), vmax), 1.0);
  }
  for (const sectors::Sector& s : sm.sectors()) {
    c.line(s.polygon.outer, true, {255, 255, 255}, 1);
    for (const Ring& h : s.polygon.holes) c.line(h, true, {255, 255, 255}, 1);
  }
  for (std::size_t k = 0; k < sc.map.obstacle_count(); ++k)
    c.fill({sc.map.obstacle(k)}, {90, 90, 90}, 1.0);
  for (const Ring& r : sc.map.rings()) c.line(r, true, {0, 0, 0}, 2);
  for (const UnknownObstacle& u : sc.world.unknown_obstacles) {
    if (u.shape == UnknownObstacle::Shape::Circle)
      c.circle(u.center, u.radius_m, {200, 40, 40}, 2);
    else
      c.line(u.polygon, true, {200, 40, 40}, 2);
  }
  if (feature_ids) {
    for (const sectors::Feature& f : sm.features()) {
      const Vec2 at = f.kind == sectors::FeatureKind::Wall
                          ? (f.a + f.b) * 0.5 + f.normal * (9.0 / c.scale_px_per_m())
                          : f.a + f.normal * (9.0 / c.scale_px_per_m());
      c.text(at, std::to_string(f.id),
             f.kind == sectors::FeatureKind::Wall ? Rgb{0, 0, 160} : Rgb{160, 0, 0}, 12);
    }
  }
  const double mark = 6.0 / c.scale_px_per_m();
  c.circle(sc.robot.start.position(), mark, {0, 140, 0}, 0);
  c.circle(sc.robot.goal, mark, {220, 120, 0}, 0);

  // Legend: one swatch per visibility number present, then the scale bar.
  const double x0 = c.width_px() - 230, y0 = 34;
  c.screen_text(x0, y0 - 22, "visibility number", {0, 0, 0}, 14);
  const auto hist = sm.visibility_histogram();
  double y = y0;
  for (std::size_t k = 0; k < hist.size(); ++k) {
    if (hist[k] == 0) continue;
    c.screen_rect(x0, y, 18, 14, visibility_color(k, vmax));
    c.screen_text(x0 + 26, y, std::to_string(k) + "  (" + std::to_string(hist[k]) + ")", {0, 0, 0},
                  12);
    y += 20;
  }
  y += 10;
  c.screen_text(x0, y, "walls: blue ids", {0, 0, 160}, 12);
  c.screen_text(x0, y + 18, "corners: red ids", {160, 0, 0}, 12);
  c.screen_text(x0, y + 36, "start: green, goal: orange", {0, 0, 0}, 12);
  // Scale bar of a round length in the scenario's unit.
  const double unit = sc.unit_m();
  double len_units = 1.0;
  while (len_units * unit * c.scale_px_per_m() < 40) len_units *= 10;
  while (len_units * unit * c.scale_px_per_m() > 120) len_units /= 2;
  const double px = len_units * unit * c.scale_px_per_m();
  c.screen_rect(x0, y + 66, px, 4, {0, 0, 0});
  char buf[64];
  std::snprintf(buf, sizeof buf, "%g %s", len_units, unit_name(sc.units));
  c.screen_text(x0, y + 74, buf, {0, 0, 0}, 12);
}

}  // namespace sectornav::tools
