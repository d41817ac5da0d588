#include "sectornav/core/map.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace sectornav {

namespace {

// The free-space grid: 2 cm cells, coarser beyond a million (a scanned
// building's bounds).
constexpr double kFreeCell_m = 0.02;
constexpr std::size_t kFreeCells = 1'000'000;

double ring_scale(const Ring& ring) {
  const Box2 b = bounding_box(ring);
  return std::max(b.max.x - b.min.x, b.max.y - b.min.y);
}

std::string fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

std::string point_text(Vec2 p) {
  return "(" + fmt(p.x) + ", " + fmt(p.y) + ")";
}

double ring_distance(const Ring& r, const Ring& s) {
  double dist = 1e300;
  for (std::size_t i = 0; i < r.size(); ++i)
    for (std::size_t j = 0; j < s.size(); ++j)
      dist = std::min(dist,
                      segment_distance(r[i], r[(i + 1) % r.size()], s[j], s[(j + 1) % s.size()]));
  return dist;
}

}  // namespace

std::optional<MapProblem> check_ring(const Ring& ring, double tol) {
  const int n = static_cast<int>(ring.size());
  if (n < 3)
    return MapProblem{-1, -1, "a polygon needs at least 3 vertices, got " + std::to_string(n)};
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j)
      if (norm(ring[i] - ring[j]) <= tol)
        return MapProblem{-1, j,
                          "vertex " + std::to_string(j) + " " + point_text(ring[j]) +
                              " repeats vertex " + std::to_string(i)};
  for (int i = 0; i < n; ++i) {
    const Vec2 a = ring[(i + n - 1) % n], v = ring[i], b = ring[(i + 1) % n];
    const double len = norm(b - a);
    const double off = len > 0.0 ? std::abs(orient(a, v, b)) / len : norm(v - a);
    if (off <= tol)
      return MapProblem{-1, i,
                        "vertex " + std::to_string(i) + " " + point_text(v) +
                            " is collinear with its neighbours (degenerate corner); remove it"};
  }
  for (int i = 0; i < n; ++i)
    for (int j = i + 2; j < n; ++j) {
      if (i == 0 && j == n - 1) continue;  // adjacent through the closing edge
      if (segments_intersect(ring[i], ring[(i + 1) % n], ring[j], ring[(j + 1) % n]))
        return MapProblem{-1, i,
                          "the polygon intersects itself: edge " + std::to_string(i) + "-" +
                              std::to_string((i + 1) % n) + " meets edge " + std::to_string(j) +
                              "-" + std::to_string((j + 1) % n)};
    }
  if (std::abs(signed_area(ring)) <= tol * ring_scale(ring))
    return MapProblem{-1, -1, "the polygon has zero area"};
  return std::nullopt;
}

std::optional<MapProblem> check_map(const Ring& boundary, const std::vector<Ring>& obstacles) {
  const double tol = 1e-9 * std::max(1.0, ring_scale(boundary));
  if (auto p = check_ring(boundary, tol)) return p;
  for (std::size_t k = 0; k < obstacles.size(); ++k) {
    const int kk = static_cast<int>(k);
    if (auto p = check_ring(obstacles[k], tol)) {
      p->polygon = kk;
      return p;
    }
    const Ring& ob = obstacles[k];
    if (ring_distance(ob, boundary) <= tol)
      return MapProblem{kk, -1,
                        "obstacle " + std::to_string(k) +
                            " touches or crosses the boundary; obstacles must lie strictly "
                            "inside it (a wall joined to the outer wall belongs to the boundary)"};
    for (std::size_t i = 0; i < ob.size(); ++i)
      if (!inside_ring(boundary, ob[i]))
        return MapProblem{kk, static_cast<int>(i),
                          "obstacle " + std::to_string(k) + " lies outside the boundary (vertex " +
                              std::to_string(i) + " " + point_text(ob[i]) + ")"};
    for (std::size_t j = 0; j < k; ++j) {
      const Ring& other = obstacles[j];
      if (ring_distance(ob, other) <= tol || inside_ring(other, ob[0]) || inside_ring(ob, other[0]))
        return MapProblem{
            kk, -1,
            "obstacle " + std::to_string(k) + " touches or overlaps obstacle " + std::to_string(j)};
    }
  }
  return std::nullopt;
}

Map::Map(Ring boundary, std::vector<Ring> obstacles) {
  if (auto p = check_map(boundary, obstacles))
    throw std::invalid_argument((p->polygon < 0 ? std::string("boundary: ")
                                                : "obstacle " + std::to_string(p->polygon) + ": ") +
                                p->message);
  if (signed_area(boundary) < 0.0) std::reverse(boundary.begin(), boundary.end());
  rings_.clear();
  rings_.push_back(std::move(boundary));
  for (Ring& ob : obstacles) {
    if (signed_area(ob) > 0.0) std::reverse(ob.begin(), ob.end());
    rings_.push_back(std::move(ob));
  }
  for (const Ring& r : rings_)
    for (std::size_t i = 0; i < r.size(); ++i) walls_.emplace_back(r[i], r[(i + 1) % r.size()]);
  grid_.build(bounds(), walls_);
  // The rings run with free space on their left (the boundary
  // counter-clockwise, the obstacles clockwise).
  std::vector<RegionGrid::Border> borders;
  for (const auto& [a, b] : walls_) borders.push_back({a, b, 1, 0});
  free_ = RegionGrid(bounds(), kFreeCell_m, kFreeCells, std::move(borders),
                     [this](Vec2 p) { return in_free_space_exact(p) ? 1 : 0; });
}

void Map::WallGrid::build(const Box2& b, const std::vector<std::pair<Vec2, Vec2>>& walls) {
  if (walls.size() < kIndexFrom) return;
  const double w = b.max.x - b.min.x, h = b.max.y - b.min.y;
  // Half a metre, coarser for a huge map (at most ~250 000 cells).
  cell_m = std::max(0.5, std::sqrt(w * h / 250000.0));
  origin = b.min;
  width = static_cast<int>(std::floor(w / cell_m)) + 1;
  height = static_cast<int>(std::floor(h / cell_m)) + 1;
  const auto cell_of = [&](double v, double o, int count) {
    return std::clamp(static_cast<int>(std::floor((v - o) / cell_m)), 0, count - 1);
  };
  // Each wall goes into every cell its bounding box overlaps, so that every
  // point of it lies in a cell that lists it.
  std::vector<std::vector<std::uint32_t>> lists(static_cast<std::size_t>(width) *
                                                static_cast<std::size_t>(height));
  for (std::size_t k = 0; k < walls.size(); ++k) {
    const auto& [a, c] = walls[k];
    const int x0 = cell_of(std::min(a.x, c.x), origin.x, width);
    const int x1 = cell_of(std::max(a.x, c.x), origin.x, width);
    const int y0 = cell_of(std::min(a.y, c.y), origin.y, height);
    const int y1 = cell_of(std::max(a.y, c.y), origin.y, height);
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x)
        lists[static_cast<std::size_t>(y) * static_cast<std::size_t>(width) +
              static_cast<std::size_t>(x)]
            .push_back(static_cast<std::uint32_t>(k));
  }
  cell_begin.assign(lists.size() + 1, 0);
  cell_walls.clear();
  for (std::size_t c = 0; c < lists.size(); ++c) {
    cell_walls.insert(cell_walls.end(), lists[c].begin(), lists[c].end());
    cell_begin[c + 1] = static_cast<std::uint32_t>(cell_walls.size());
  }
}

double Map::WallGrid::nearest(Vec2 p, const std::vector<std::pair<Vec2, Vec2>>& walls) const {
  const double fx = (p.x - origin.x) / cell_m, fy = (p.y - origin.y) / cell_m;
  if (!(fx >= 0.0 && fy >= 0.0 && fx < width && fy < height)) return -1.0;
  const int cx = static_cast<int>(fx), cy = static_cast<int>(fy);
  double best = 1e300;
  const auto visit = [&](int x, int y) {
    if (x < 0 || y < 0 || x >= width || y >= height) return;
    const std::size_t c =
        static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x);
    for (std::uint32_t i = cell_begin[c]; i < cell_begin[c + 1]; ++i) {
      const auto& [a, b] = walls[cell_walls[i]];
      best = std::min(best, distance_to_segment(p, a, b));
    }
  };
  // Ring k of cells (Chebyshev distance k from p's cell). A wall not met by
  // rings 0..k lies in cells of ring k + 1 or beyond: at least k cells away.
  for (int k = 0; k <= std::max(width, height); ++k) {
    if (k == 0) {
      visit(cx, cy);
    } else {
      for (int x = cx - k; x <= cx + k; ++x) {
        visit(x, cy - k);
        visit(x, cy + k);
      }
      for (int y = cy - k + 1; y <= cy + k - 1; ++y) {
        visit(cx - k, y);
        visit(cx + k, y);
      }
    }
    if (best <= k * cell_m) break;
  }
  return best;
}

bool Map::in_closed_free_space(Vec2 p) const {
  if (clearance(p) <= 1e-12) return true;
  return in_free_space(p);
}

bool Map::in_free_space(Vec2 p) const {
  if (const std::int32_t inside = free_.locate(p); inside != RegionGrid::kMixed) return inside == 1;
  return in_free_space_exact(p);
}

bool Map::in_free_space_exact(Vec2 p) const {
  const double fx = (p.x - grid_.origin.x) / grid_.cell_m;
  const double fy = (p.y - grid_.origin.y) / grid_.cell_m;
  if (!grid_.empty() && fx >= 0.0 && fy >= 0.0 && fx < grid_.width && fy < grid_.height) {
    // The rings' crossing test along the ray to +x, over the walls of the
    // cells of p's row from p's cell on (not every vertex of a scanned
    // building's rings). Each crossing is counted in the cell that holds
    // it, and computed as inside_ring() does (the wall's ends in its
    // order), so the answer is the same bit for bit. The obstacles lie
    // inside the boundary and apart (the map's checks): p is in free space
    // when the crossings of all rings together are odd.
    const int cy = static_cast<int>(fy);
    bool in = false;
    for (int cx = static_cast<int>(fx); cx < grid_.width; ++cx) {
      const std::size_t c = static_cast<std::size_t>(cy) * static_cast<std::size_t>(grid_.width) +
                            static_cast<std::size_t>(cx);
      for (std::uint32_t i = grid_.cell_begin[c]; i < grid_.cell_begin[c + 1]; ++i) {
        const Vec2 a = walls_[grid_.cell_walls[i]].second, b = walls_[grid_.cell_walls[i]].first;
        if ((a.y > p.y) == (b.y > p.y)) continue;
        const double x = a.x + (p.y - a.y) * (b.x - a.x) / (b.y - a.y);
        // The wall's cells span its ends' columns; a crossing rounded past
        // an end stays in the end's cell.
        const auto column = [&](double v) {
          return std::clamp(static_cast<int>(std::floor((v - grid_.origin.x) / grid_.cell_m)), 0,
                            grid_.width - 1);
        };
        const int at =
            std::clamp(column(x), column(std::min(a.x, b.x)), column(std::max(a.x, b.x)));
        if (at == cx && p.x < x) in = !in;
      }
    }
    return in && clearance(p) > 0.0;
  }
  if (!inside_ring(rings_.front(), p)) return false;
  for (std::size_t k = 1; k < rings_.size(); ++k)
    if (inside_ring(rings_[k], p)) return false;
  return clearance(p) > 0.0;
}

double Map::clearance(Vec2 p) const {
  if (!grid_.empty())
    if (const double d = grid_.nearest(p, walls_); d >= 0.0) return d;
  double d = 1e300;
  for (const Ring& r : rings_) d = std::min(d, distance_to_ring(r, p));
  return d;
}

double Map::free_area() const {
  double a = signed_area(rings_.front());
  for (std::size_t k = 1; k < rings_.size(); ++k) a += signed_area(rings_[k]);  // clockwise: < 0
  return a;
}

}  // namespace sectornav
