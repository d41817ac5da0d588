#pragma once
// Private to sectors/: the exact-kernel representation shared by the CGAL
// translation units (visibility.cpp, overlay.cpp, reference.cpp). Nothing
// outside sectors/src includes this file.

#include <CGAL/Arr_extended_dcel.h>
#include <CGAL/Arr_segment_traits_2.h>
#include <CGAL/Arrangement_2.h>
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Polygon_with_holes_2.h>

#include <cmath>
#include <map>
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

/// The paper's Fig. 2/Fig. 4 procedure (reference.cpp).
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
