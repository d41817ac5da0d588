#include "sectornav/core/simplify.hpp"

#include "sectornav/core/map.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <tuple>
#include <vector>

namespace sectornav {

namespace {

// Douglas–Peucker on the open chain pts[a..b] (indices modulo n), marking
// the vertices it keeps. Iterative: a traced contour has thousands of vertices.
void simplify_chain(const Ring& pts, std::size_t a, std::size_t b, double tol,
                    std::vector<char>& keep) {
  const std::size_t n = pts.size();
  std::vector<std::pair<std::size_t, std::size_t>> todo{{a, b}};
  while (!todo.empty()) {
    const auto [s, e] = todo.back();
    todo.pop_back();
    const std::size_t len = (e + n - s) % n;
    if (len < 2) continue;
    double worst = -1.0;
    std::size_t at = s;
    for (std::size_t k = 1; k < len; ++k) {
      const std::size_t i = (s + k) % n;
      const double d = distance_to_segment(pts[i], pts[s], pts[e]);
      if (d > worst) {
        worst = d;
        at = i;
      }
    }
    if (worst > tol) {
      keep[at] = 1;
      todo.push_back({s, at});
      todo.push_back({at, e});
    }
  }
}

// The ring without repeated and exactly collinear vertices.
Ring without_collinear(const Ring& ring) {
  Ring r;
  for (const Vec2 p : ring)
    if (r.empty() || !(p == r.back())) r.push_back(p);
  while (r.size() > 1 && r.front() == r.back()) r.pop_back();
  bool changed = true;
  while (changed && r.size() > 3) {
    changed = false;
    for (std::size_t i = 0; i < r.size() && r.size() > 3; ++i) {
      const Vec2 a = r[(i + r.size() - 1) % r.size()], b = r[i], c = r[(i + 1) % r.size()];
      // Collinear to within rounding (1e-9 m), going straight on.
      if (std::abs(orient(a, b, c)) <= 1e-9 * norm(c - a) && dot(b - a, c - b) >= 0.0) {
        r.erase(r.begin() + static_cast<std::ptrdiff_t>(i));
        changed = true;
      }
    }
  }
  return r;
}

// Where the lines through (a, b) and (c, d) cross; false when about parallel.
bool line_crossing(Vec2 a, Vec2 b, Vec2 c, Vec2 d, double min_angle_rad, Vec2& out) {
  const Vec2 u = b - a, v = d - c;
  const double den = cross(u, v);
  if (std::abs(den) < std::sin(min_angle_rad) * norm(u) * norm(v)) return false;
  out = a + u * (cross(c - a, v) / den);
  return true;
}

}  // namespace

namespace {
// Douglas–Peucker on the cleaned ring `r`: the indices it keeps, in order.
std::vector<std::size_t> kept_indices(const Ring& r, double tolerance_m);
}  // namespace

Ring simplify_ring(const Ring& ring, double tolerance_m) {
  const Ring r = without_collinear(ring);
  if (r.size() <= 3) return r;
  Ring out;
  for (const std::size_t i : kept_indices(r, tolerance_m)) out.push_back(r[i]);
  return without_collinear(out);
}

namespace {
std::vector<std::size_t> kept_indices(const Ring& r, double tolerance_m) {
  const std::size_t n = r.size();
  // Two far-apart anchors split the ring into two chains.
  std::size_t a = 0, b = 0;
  double far = -1.0;
  for (std::size_t i = 0; i < n; ++i)
    if (const double d = norm(r[i] - r[0]); d > far) {
      far = d;
      a = i;
    }
  far = -1.0;
  for (std::size_t i = 0; i < n; ++i)
    if (const double d = norm(r[i] - r[a]); d > far) {
      far = d;
      b = i;
    }
  std::vector<char> keep(n, 0);
  keep[a] = keep[b] = 1;
  simplify_chain(r, a, b, tolerance_m, keep);
  simplify_chain(r, b, a, tolerance_m, keep);
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < n; ++i)
    if (keep[i]) out.push_back(i);
  // A ring thinner than the tolerance keeps its widest triangle.
  if (out.size() < 3) {
    double best = -1.0;
    std::size_t c = 0;
    for (std::size_t i = 0; i < n; ++i)
      if (const double d = distance_to_segment(r[i], r[a], r[b]); d > best) {
        best = d;
        c = i;
      }
    out.clear();
    for (std::size_t i = 0; i < n; ++i)
      if (i == a || i == b || i == c) out.push_back(i);
  }
  return out;
}
}  // namespace

Ring restore_corners(const Ring& ring, double max_chamfer_m, double min_wall_m) {
  constexpr double kMinAngle = 20.0 * std::numbers::pi / 180.0;
  Ring r = ring;
  bool changed = true;
  while (changed && r.size() > 4) {
    changed = false;
    const std::size_t n = r.size();
    const auto edge = [&](std::size_t i) { return norm(r[(i + 1) % n] - r[i]); };
    for (std::size_t i = 0; i < n && !changed; ++i) {
      // Edge i is a long wall; the run is edges i+1 .. i+k; edge i+k+1 the next wall.
      if (edge(i) < min_wall_m) continue;
      for (std::size_t k = 1; k <= 3 && k + 2 < n; ++k) {
        const std::size_t next = (i + k + 1) % n;
        bool short_run = true;
        for (std::size_t j = 1; j <= k; ++j)
          short_run = short_run && edge((i + j) % n) < max_chamfer_m;
        if (!short_run) break;
        if (edge(next) < min_wall_m) continue;
        Vec2 corner;
        if (!line_crossing(r[i], r[(i + 1) % n], r[next], r[(next + 1) % n], kMinAngle, corner))
          continue;
        bool near = true;
        for (std::size_t j = 1; j <= k + 1; ++j)
          near = near && norm(r[(i + j) % n] - corner) <= max_chamfer_m;
        if (!near) continue;
        // Vertices i+1 .. i+k+1 become the one corner.
        Ring out;
        for (std::size_t j = 0; j < n; ++j) {
          const std::size_t off = (j + n - i) % n;
          if (off == 1)
            out.push_back(corner);
          else if (off < 2 || off > k + 1)
            out.push_back(r[j]);
        }
        r = without_collinear(out);
        changed = true;
        break;
      }
    }
  }
  return r;
}

Ring vectorize_ring(const Ring& traced, double tolerance_m, double max_chamfer_m,
                    double min_wall_m) {
  constexpr double kMinAngle = 20.0 * std::numbers::pi / 180.0;
  // Every traced point stays for the fits; only repeats go.
  Ring r;
  for (const Vec2 p : traced)
    if (r.empty() || !(p == r.back())) r.push_back(p);
  while (r.size() > 1 && r.front() == r.back()) r.pop_back();
  const std::size_t n = r.size();
  if (n <= 3) return without_collinear(r);
  const std::vector<std::size_t> k = kept_indices(r, tolerance_m);
  const std::size_t m = k.size();
  struct Line {
    bool wall = false;
    Vec2 p, d;  // a point and the unit direction
  };
  // The line fitted (total least squares) to the traced points from k[e0]
  // to k[e1] (indices into k, modulo m), `trim` short of both ends, once
  // more without the points farther than half the tolerance from it.
  const auto fit = [&](std::size_t e0, std::size_t e1, double trim) {
    const Vec2 a = r[k[e0 % m]], b = r[k[e1 % m]];
    const double len = norm(b - a);
    Line best;
    if (len <= 0.0) return best;
    const Vec2 u = (b - a) * (1.0 / len);
    std::vector<Vec2> pts;
    for (std::size_t i = k[e0 % m];; i = (i + 1) % n) {
      const double s = dot(r[i] - a, u);
      if (s >= trim && s <= len - trim) pts.push_back(r[i]);
      if (i == k[e1 % m]) break;
    }
    for (int pass = 0; pass < 2; ++pass) {
      double sx = 0, sy = 0, w = 0;
      for (const Vec2 p : pts) {
        const bool near = !best.wall || std::abs(cross(p - best.p, best.d)) <= 0.5 * tolerance_m;
        if (near) sx += p.x, sy += p.y, w += 1;
      }
      if (w < 3) return best;
      const Vec2 c{sx / w, sy / w};
      double cxx = 0, cyy = 0, cxy = 0;
      for (const Vec2 p : pts) {
        const bool near = !best.wall || std::abs(cross(p - best.p, best.d)) <= 0.5 * tolerance_m;
        if (near)
          cxx += (p.x - c.x) * (p.x - c.x), cyy += (p.y - c.y) * (p.y - c.y),
              cxy += (p.x - c.x) * (p.y - c.y);
      }
      const double angle = 0.5 * std::atan2(2 * cxy, cxx - cyy);  // the principal axis
      Vec2 d{std::cos(angle), std::sin(angle)};
      if (dot(d, u) < 0) d = -d;
      best = {true, c, d};
    }
    return best;
  };
  const auto trim_of = [&](double len) { return std::min(0.5 * max_chamfer_m, 0.25 * len); };
  // Each long edge's line; then runs of edges on one line become one wall.
  std::vector<Line> edge(m);
  for (std::size_t e = 0; e < m; ++e) {
    const double len = norm(r[k[(e + 1) % m]] - r[k[e]]);
    if (len >= min_wall_m) edge[e] = fit(e, e + 1, trim_of(len));
  }
  const auto same_wall = [&](std::size_t e) {  // edges e-1 and e
    const Line &a = edge[(e + m - 1) % m], &b = edge[e];
    const Vec2 v = r[k[e]];
    return a.wall && b.wall && std::abs(cross(a.d, b.d)) < std::sin(kMinAngle) &&
           dot(a.d, b.d) > 0 && std::abs(cross(v - a.p, a.d)) <= tolerance_m &&
           std::abs(cross(v - b.p, b.d)) <= tolerance_m;
  };
  std::vector<char> joined(m);
  std::size_t first = m;
  for (std::size_t e = 0; e < m; ++e) {
    joined[e] = same_wall(e);
    if (!joined[e] && first == m) first = e;
  }
  if (first == m) return without_collinear(r);  // one wall all round: no polygon
  // Walls: [begin, end) runs of edges, starting where no join is.
  struct Wall {
    std::size_t begin, end;
    Line line;
  };
  std::vector<Wall> walls;
  for (std::size_t j = 0; j < m; ++j) {
    const std::size_t e = (first + j) % m;
    if (!joined[e] || walls.empty())
      walls.push_back({first + j, first + j + 1, edge[e]});
    else
      walls.back().end = first + j + 1;
  }
  for (Wall& w : walls)
    if (w.end - w.begin > 1)
      w.line = fit(w.begin, w.end, trim_of(norm(r[k[w.end % m]] - r[k[w.begin % m]])));
  // The Douglas–Peucker ring changed one vertex at a time, each change kept
  // only where the ring stays simple: the joints inside a wall dropped, then
  // the walls' ends moved onto their lines.
  Ring cur(m);
  for (std::size_t e = 0; e < m; ++e) cur[e] = r[k[e]];
  std::vector<char> alive(m, 1);
  const auto prev = [&](std::size_t e) {
    do e = (e + m - 1) % m;
    while (!alive[e]);
    return e;
  };
  const auto next = [&](std::size_t e) {
    do e = (e + 1) % m;
    while (!alive[e]);
    return e;
  };
  // Whether segment (a, b), whose ends are the alive vertices ia and ib (or
  // the moving vertex), meets no alive edge but those it shares an end with.
  const auto clear = [&](Vec2 a, Vec2 b, std::size_t ia, std::size_t ib, std::size_t moving) {
    for (std::size_t i = 0; i < m; ++i) {
      if (!alive[i] || i == moving || i == prev(moving)) continue;  // edges being replaced
      const std::size_t j = next(i);
      const bool shares = i == ia || i == ib || j == ia || j == ib;
      if (shares ? segments_cross_properly(a, b, cur[i], cur[j])
                 : segments_intersect(a, b, cur[i], cur[j]))
        return false;
    }
    return true;
  };
  std::size_t count = m;
  for (std::size_t w = 0; w < walls.size(); ++w)
    for (std::size_t e = walls[w].begin + 1; e < walls[w].end && count > 3; ++e) {
      const std::size_t v = e % m, p = prev(v), q = next(v);
      alive[v] = 0;  // tried: the edge p -> q in place of p -> v -> q
      if (clear(cur[p], cur[q], p, q, m)) {
        --count;
      } else {
        alive[v] = 1;
      }
    }
  for (std::size_t i = 0; i < walls.size(); ++i) {
    // The vertex where wall i begins, after wall i-1.
    const Line& in = walls[(i + walls.size() - 1) % walls.size()].line;
    const Line& on = walls[i].line;
    const std::size_t e = walls[i].begin % m;
    if (!alive[e]) continue;
    const Vec2 v = cur[e];
    // A vertex moves onto a wall's line only where the line passes near it.
    const auto onto = [&](const Line& l) {
      const Vec2 q = l.p + l.d * dot(v - l.p, l.d);
      return norm(q - v) <= 2 * tolerance_m ? q : v;
    };
    Vec2 x;
    if (in.wall && on.wall && line_crossing(in.p, in.p + in.d, on.p, on.p + on.d, kMinAngle, x) &&
        norm(x - v) <= max_chamfer_m) {
    } else if (in.wall) {
      x = onto(in);
    } else if (on.wall) {
      x = onto(on);
    } else {
      continue;
    }
    const std::size_t p = prev(e), q = next(e);
    if (clear(cur[p], x, p, e, e) && clear(x, cur[q], e, q, e)) cur[e] = x;
  }
  Ring out;
  for (std::size_t e = 0; e < m; ++e)
    if (alive[e]) out.push_back(cur[e]);
  out = without_collinear(out);
  Ring restored = restore_corners(out, max_chamfer_m, min_wall_m);
  return check_ring(restored, 1e-9) ? out : restored;
}

Ring untangle_ring(const Ring& ring) {
  Ring r = ring;
  bool changed = true;
  while (changed && r.size() > 4) {
    changed = false;
    const std::size_t n = r.size();
    for (std::size_t i = 0; i < n && !changed; ++i)
      for (std::size_t gap = 2; gap <= 8 && 2 * gap + 2 <= n && !changed; ++gap) {
        const std::size_t j = (i + gap) % n;
        const Vec2 a = r[i], b = r[(i + 1) % n], c = r[j], d = r[(j + 1) % n];
        if (!segments_intersect(a, b, c, d)) continue;
        Vec2 x;
        if (!line_crossing(a, b, c, d, 1e-9, x)) x = (b + c) * 0.5;
        // Vertices i+1 .. j become x.
        Ring out;
        for (std::size_t k = 0; k < n; ++k) {
          const std::size_t off = (k + n - i) % n;
          if (off == 1)
            out.push_back(x);
          else if (off == 0 || off > gap)
            out.push_back(r[k]);
        }
        r = without_collinear(out);
        changed = true;
      }
  }
  return r;
}

Ring offset_ring(const Ring& ring, double d_m) {
  const std::size_t n = ring.size();
  if (n < 3 || d_m == 0.0) return ring;
  // Edge i from ring[i] to ring[i+1], moved along its right normal.
  const auto right = [&](std::size_t i) {
    const Vec2 u = normalized(ring[(i + 1) % n] - ring[i]);
    return Vec2{u.y, -u.x};
  };
  Ring out(n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t prev = (i + n - 1) % n;
    const Vec2 np = right(prev), ni = right(i);
    const Vec2 a = ring[prev] + np * d_m, b = ring[i] + np * d_m;
    const Vec2 c = ring[i] + ni * d_m, e = ring[(i + 1) % n] + ni * d_m;
    Vec2 x;
    out[i] = line_crossing(a, b, c, e, 1e-3, x) ? x : ring[i] + normalized(np + ni) * d_m;
  }
  // Vertex by vertex, each move kept only where the ring stays simple (a
  // narrow place moves less).
  Ring cur = ring;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t p = (i + n - 1) % n, q = (i + 1) % n;
    bool ok = true;
    for (std::size_t j = 0; j < n && ok; ++j) {
      const std::size_t jn = (j + 1) % n;
      if (j == p || j == i) continue;  // the moving edges
      for (const auto& [a, b, ia, ib] :
           {std::tuple{cur[p], out[i], p, i}, std::tuple{out[i], cur[q], i, q}}) {
        const bool shares = j == ia || j == ib || jn == ia || jn == ib;
        if (shares ? segments_cross_properly(a, b, cur[j], cur[jn])
                   : segments_intersect(a, b, cur[j], cur[jn]))
          ok = false;
      }
    }
    if (ok) cur[i] = out[i];
  }
  return cur;
}

// A turn this small is no corner of any shape: a vertex there may go
// wherever the outline turns next.
constexpr double kNearlyStraight_rad = 3.0 * std::numbers::pi / 180.0;

Ring merge_shallow_turns(const Ring& ring, double max_turn_rad, double tolerance_m,
                         double one_way_tolerance_m) {
  const std::size_t n = ring.size();
  if (n <= 3) return ring;
  constexpr double kNever = std::numeric_limits<double>::infinity();
  // For each kept vertex, the vertices dropped after it (up to the next kept
  // one), so that a merge is checked against every vertex it replaces.
  std::vector<std::vector<Vec2>> dropped(n);
  std::vector<std::size_t> next(n), prev(n);
  for (std::size_t i = 0; i < n; ++i) {
    next[i] = (i + 1) % n;
    prev[i] = (i + n - 1) % n;
  }
  // The signed turn of the outline at vertex i (its neighbours as they are).
  const auto turn_at = [&](std::size_t i) {
    const Vec2 u = ring[i] - ring[prev[i]], v = ring[next[i]] - ring[i];
    return std::atan2(cross(u, v), dot(u, v));
  };
  // The deviation that dropping vertex i would cost (infinite: it may not go).
  const auto cost = [&](std::size_t i) {
    const std::size_t a = prev[i], b = next[i];
    const Vec2 u = ring[i] - ring[a], v = ring[b] - ring[i];
    if (norm(u) <= 0.0 || norm(v) <= 0.0) return 0.0;
    const double turn = turn_at(i);
    if (std::abs(turn) > max_turn_rad) return kNever;
    // A zigzag, or nearly straight: a wall traced through noise turns one
    // way and back. An outline that keeps turning one way (a round pillar
    // drawn as a polygon, a curved wall) is held to the tighter tolerance.
    const bool zigzag =
        turn * turn_at(a) < 0.0 || turn * turn_at(b) < 0.0 || std::abs(turn) <= kNearlyStraight_rad;
    const double limit = zigzag ? tolerance_m : one_way_tolerance_m;
    double worst = distance_to_segment(ring[i], ring[a], ring[b]);
    for (const std::size_t k : {a, i})
      for (const Vec2 p : dropped[k])
        worst = std::max(worst, distance_to_segment(p, ring[a], ring[b]));
    return worst <= limit ? worst : kNever;
  };
  std::vector<double> costs(n);
  for (std::size_t i = 0; i < n; ++i) costs[i] = cost(i);
  std::vector<bool> alive(n, true);
  for (std::size_t count = n; count > 3; --count) {
    // The least deviation first; ties to the lower index (deterministic).
    std::size_t best = n;
    for (std::size_t i = 0; i < n; ++i)
      if (alive[i] && costs[i] < kNever && (best == n || costs[i] < costs[best])) best = i;
    if (best == n) break;
    const std::size_t a = prev[best], b = next[best];
    dropped[a].push_back(ring[best]);
    dropped[a].insert(dropped[a].end(), dropped[best].begin(), dropped[best].end());
    alive[best] = false;
    next[a] = b;
    prev[b] = a;
    for (const std::size_t k : {prev[a], a, b, next[b]}) costs[k] = cost(k);
  }
  Ring out;
  for (std::size_t i = 0; i < n; ++i)
    if (alive[i]) out.push_back(ring[i]);
  return out;
}

}  // namespace sectornav
