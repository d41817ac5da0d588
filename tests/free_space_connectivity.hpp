#pragma once
// Whether a disc robot can get from one point to another in a map with some
// obstacles, decided on the geometry alone (no roadmap), for tests of the
// planner's "no path". A grid of spacing h is flooded over the cells whose
// centres have clearance at least radius - h / sqrt(2) from every wall and
// obstacle: any continuous path of the disc passes through a chain of
// 8-adjacent cells whose centres lie within h / sqrt(2) of it, and those
// all pass this test. So "not connected" here proves that no path exists;
// "connected" may, at worst, admit squeezes h / sqrt(2) too narrow.
#include <cmath>
#include <deque>
#include <vector>

#include "sectornav/core/geometry.hpp"
#include "sectornav/core/map.hpp"

namespace sectornav::testing {

struct Disc {
  Vec2 center;
  double radius_m;
};

inline double distance_to_ring(Vec2 p, const Ring& r) {
  double d = 1e300;
  for (std::size_t i = 0; i < r.size(); ++i)
    d = std::min(d, distance_to_segment(p, r[i], r[(i + 1) % r.size()]));
  return inside_ring(r, p) ? -d : d;
}

inline bool free_space_connects(const Map& map, const std::vector<Ring>& polygons,
                                const std::vector<Disc>& discs, double radius_m, Vec2 from, Vec2 to,
                                double h = 0.01) {
  const Box2 b = map.bounds();
  const int nx = static_cast<int>(std::ceil((b.max.x - b.min.x) / h));
  const int ny = static_cast<int>(std::ceil((b.max.y - b.min.y) / h));
  const double need = radius_m - h / std::sqrt(2.0);
  auto free = [&](int ix, int iy) {
    const Vec2 p{b.min.x + (ix + 0.5) * h, b.min.y + (iy + 0.5) * h};
    if (!map.in_free_space(p) || map.clearance(p) < need) return false;
    for (const Ring& r : polygons)
      if (distance_to_ring(p, r) < need) return false;
    for (const Disc& d : discs)
      if (norm(p - d.center) - d.radius_m < need) return false;
    return true;
  };
  auto cell = [&](Vec2 p) {
    return std::pair<int, int>{static_cast<int>((p.x - b.min.x) / h),
                               static_cast<int>((p.y - b.min.y) / h)};
  };
  std::vector<signed char> state(static_cast<std::size_t>(nx) * ny, -1);  // -1 unknown
  auto at = [&](int ix, int iy) -> signed char& {
    return state[static_cast<std::size_t>(iy) * nx + ix];
  };
  const auto [sx, sy] = cell(from);
  const auto [gx, gy] = cell(to);
  std::deque<std::pair<int, int>> open{{sx, sy}};
  at(sx, sy) = 1;
  while (!open.empty()) {
    const auto [x, y] = open.front();
    open.pop_front();
    if (x == gx && y == gy) return true;
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const int u = x + dx, v = y + dy;
        if ((dx == 0 && dy == 0) || u < 0 || v < 0 || u >= nx || v >= ny || at(u, v) != -1)
          continue;
        at(u, v) = free(u, v) ? 1 : 0;
        if (at(u, v) == 1) open.emplace_back(u, v);
      }
  }
  return false;
}

}  // namespace sectornav::testing
