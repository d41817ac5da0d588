#pragma once
// Private to sectors/: the exact-kernel representation shared by the CGAL
// translation units (visibility.cpp, sector_map.cpp, overlay_fig4.cpp). Nothing
// outside sectors/src includes this file.

#include <CGAL/Arr_extended_dcel.h>
#include <CGAL/Arr_segment_traits_2.h>
#include <CGAL/Arrangement_2.h>
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Polygon_with_holes_2.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <unordered_set>
#include <vector>

#include "sectornav/sectors/sector_map.hpp"

namespace sectornav::sectors::detail {

using K = CGAL::Epeck;
using Point = K::Point_2;
using Segment = K::Segment_2;
using Polygon = CGAL::Polygon_2<K>;
using PolygonWH = CGAL::Polygon_with_holes_2<K>;

/// A closed boundary chain with its region on the left: counter-clockwise
/// for an outer boundary, clockwise for a hole.
using Cycle = std::vector<Point>;

/// A region given by all its boundary cycles.
struct ExactRegion {
  std::vector<Cycle> cycles;
};

inline Point to_exact(Vec2 p) {
  return Point(p.x, p.y);
}
/// The middle of the interval approximation of a lazy exact number: unlike
/// CGAL::to_double, never forces the exact value to be computed.
inline double approx_double(const K::FT& v) {
  const auto i = CGAL::to_interval(v);
  return 0.5 * (i.first + i.second);
}
inline Vec2 to_double(const Point& p) {
  return {approx_double(p.x()), approx_double(p.y())};
}

/// The visibility region of one feature, exactly up to arcs drawn as polylines
/// whose chord error is at most `chord_error_m`.
ExactRegion exact_visibility(const Map& map, const Feature& feature, const SonarDef& sonar,
                             double chord_error_m);

/// Groups the boundary cycles of a region by component: each polygon with
/// holes is one outer cycle and the holes it contains.
std::vector<PolygonWH> to_polygons_with_holes(const std::vector<Cycle>& cycles);
/// The same in doubles.
PolygonWithHoles to_double(const PolygonWH& p);

/// The free space of the map as exact polygons with holes.
PolygonWH free_space(const Map& map);

/// Sectors from (feature set, boundary cycles) pairs, numbered in order.
std::vector<Sector> sectors_from_labelled_cycles(
    std::vector<std::pair<std::vector<std::uint32_t>, std::vector<Cycle>>> parts);

/// The paper's Fig. 2/Fig. 4 procedure (overlay_fig4.cpp).
std::vector<Sector> overlay_fig4(const Map& map, const std::vector<ExactRegion>& regions);

/// Boundary cycles of groups of faces of an arrangement whose faces carry an
/// int group id (-1: in no group). out[g] holds the cycles of group g, with
/// the group on their left; collinear vertices are removed.
template <class Arr>
std::vector<std::vector<Cycle>> group_cycles(const Arr& arr, int group_count) {
  std::vector<std::vector<Cycle>> out(static_cast<std::size_t>(group_count));
  std::unordered_set<const void*> done;
  for (auto h = arr.halfedges_begin(); h != arr.halfedges_end(); ++h) {
    const int g = h->face()->data();
    if (g < 0 || h->twin()->face()->data() == g || done.count(&*h)) continue;
    // Walk the cycle; a vertex where the chain goes straight on is dropped.
    Cycle c;
    auto cur = h;
    do {
      done.insert(&*cur);
      auto next = cur->next();
      while (next->twin()->face()->data() == g) next = next->twin()->next();
      if (!CGAL::collinear(cur->source()->point(), cur->target()->point(), next->target()->point()))
        c.push_back(cur->target()->point());
      cur = next;
    } while (cur != h);
    if (c.size() >= 3) out[static_cast<std::size_t>(g)].push_back(std::move(c));
  }
  return out;
}

/// The segments with every collinear overlap cut at the overlapping
/// segments' endpoints, so that segments overlap only where they are
/// identical; each piece with the index of the segment it came from. CGAL
/// 5.5.1 (Debian 12) fails an assertion of its sweep on an overlap that
/// begins in a curve's interior (Surface_sweep_2_impl.h, fixed upstream by
/// CGAL pull request 7243); overlaps that begin at both curves' ends are
/// handled. Found on a scanned office map (docs/maps.md).
inline std::vector<std::pair<Segment, std::size_t>> split_overlaps(const std::vector<Segment>& in) {
  // Candidates: segments of about one direction and offset (clusters chained
  // at 1e-9 rad and 1e-7 m of their double approximations); then exact
  // collinearity, and per line one sort of the ends.
  struct Key {
    double angle, offset;
    std::size_t i;
  };
  std::vector<Key> keys;
  for (std::size_t i = 0; i < in.size(); ++i) {
    Vec2 a = to_double(in[i].source()), b = to_double(in[i].target());
    Vec2 d = normalized(b - a);
    if (d.y < 0 || (d.y == 0 && d.x < 0)) d = -d;
    const double angle = std::atan2(d.y, d.x), offset = cross(d, a);
    keys.push_back({angle, offset, i});
    // Directions near 0 and near pi are one direction.
    if (angle > std::numbers::pi - 1e-6) keys.push_back({angle - std::numbers::pi, -offset, i});
  }
  std::sort(keys.begin(), keys.end(), [](const Key& x, const Key& y) { return x.angle < y.angle; });
  std::vector<std::vector<Point>> cuts(in.size());
  // One line's segments: their ends sorted along it (lexicographic order is
  // the order along a line), each segment cut at the ends strictly inside it.
  const auto cut_line = [&](const std::vector<std::size_t>& line) {
    std::vector<Point> ends;
    for (const std::size_t i : line) ends.push_back(in[i].source()), ends.push_back(in[i].target());
    const auto less = [](const Point& p, const Point& q) {
      return CGAL::compare_xy(p, q) == CGAL::SMALLER;
    };
    std::sort(ends.begin(), ends.end(), less);
    ends.erase(std::unique(ends.begin(), ends.end()), ends.end());
    for (const std::size_t i : line) {
      const Point &p = in[i].source(), &q = in[i].target();
      const bool forward = less(p, q);
      auto lo = std::upper_bound(ends.begin(), ends.end(), forward ? p : q, less);
      auto hi = std::lower_bound(ends.begin(), ends.end(), forward ? q : p, less);
      for (auto it = lo; it < hi; ++it) cuts[i].push_back(*it);
    }
  };
  std::size_t lo = 0;
  while (lo < keys.size()) {
    std::size_t hi = lo + 1;
    while (hi < keys.size() && keys[hi].angle - keys[hi - 1].angle < 1e-9) ++hi;
    std::sort(keys.begin() + static_cast<long>(lo), keys.begin() + static_cast<long>(hi),
              [](const Key& x, const Key& y) { return x.offset < y.offset; });
    for (std::size_t a = lo; a < hi;) {
      std::size_t b = a + 1;
      while (b < hi && keys[b].offset - keys[b - 1].offset < 1e-7) ++b;
      // The candidates split into exactly collinear groups (almost always one).
      std::vector<std::size_t> left;
      for (std::size_t u = a; u < b; ++u) left.push_back(keys[u].i);
      std::sort(left.begin(), left.end());
      left.erase(std::unique(left.begin(), left.end()), left.end());
      while (left.size() > 1) {
        const Segment& ref = in[left.front()];
        std::vector<std::size_t> line, rest;
        for (const std::size_t i : left)
          (CGAL::collinear(ref.source(), ref.target(), in[i].source()) &&
                   CGAL::collinear(ref.source(), ref.target(), in[i].target())
               ? line
               : rest)
              .push_back(i);
        if (line.size() > 1) cut_line(line);
        left = std::move(rest);
      }
      a = b;
    }
    lo = hi;
  }
  std::vector<std::pair<Segment, std::size_t>> out;
  out.reserve(in.size());
  for (std::size_t i = 0; i < in.size(); ++i) {
    std::vector<Point>& c = cuts[i];
    if (c.empty()) {
      out.emplace_back(in[i], i);
      continue;
    }
    // In lexicographic order once each (a segment near the wrap of the
    // direction is in two clusters), from the source on.
    std::sort(c.begin(), c.end(), [](const Point& p, const Point& q) {
      return CGAL::compare_xy(p, q) == CGAL::SMALLER;
    });
    c.erase(std::unique(c.begin(), c.end()), c.end());
    if (CGAL::compare_xy(in[i].source(), in[i].target()) == CGAL::LARGER)
      std::reverse(c.begin(), c.end());
    Point from = in[i].source();
    for (const Point& p : c) {
      out.emplace_back(Segment(from, p), i);
      from = p;
    }
    out.emplace_back(Segment(from, in[i].target()), i);
  }
  return out;
}

/// Splits a weakly simple cycle (one that may pass through a vertex more than
/// once, as an arrangement face's boundary does where a hole touches it) into
/// simple cycles.
inline std::vector<Cycle> split_simple(const Cycle& c) {
  std::vector<Cycle> out;
  Cycle stack;
  std::map<Point, std::size_t> at;
  for (const Point& p : c) {
    auto it = at.find(p);
    if (it == at.end()) {
      at.emplace(p, stack.size());
      stack.push_back(p);
      continue;
    }
    Cycle loop(stack.begin() + static_cast<long>(it->second), stack.end());
    for (std::size_t i = it->second + 1; i < stack.size(); ++i) at.erase(stack[i]);
    stack.resize(it->second + 1);
    if (loop.size() >= 3) out.push_back(std::move(loop));
  }
  if (stack.size() >= 3) out.push_back(std::move(stack));
  return out;
}

}  // namespace sectornav::sectors::detail
