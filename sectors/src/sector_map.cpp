// The scannable-sector overlay (one aggregated sweep) and SectorMap::build.
//
// Every edge of every visibility region is inserted, together with the map's
// walls, into one arrangement in a single sweep; each curve carries the id of
// the feature whose region it bounds (or kMapEdge). Walking the face graph
// from the unbounded face, crossing an edge toggles the features it carries,
// so every face gets its feature set without any point-in-polygon test.
// Adjacent free faces with equal sets are merged into maximal sectors.

#include <CGAL/Arr_consolidated_curve_data_traits_2.h>
#include <CGAL/Arr_landmarks_point_location.h>
#include <CGAL/Polygon_2_algorithms.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <map>
#include <numeric>

#include "exact.hpp"
#include "sectornav/core/region_grid.hpp"
#include "sectornav/core/union_find.hpp"

namespace sectornav::sectors {

namespace detail {

std::vector<PolygonWH> to_polygons_with_holes(const std::vector<Cycle>& cycles) {
  std::vector<Polygon> outers, holes;
  for (const Cycle& c : cycles) {
    Polygon p(c.begin(), c.end());
    // By the sign of the area: orientation() requires a strictly simple polygon,
    // and boundaries where a hole touches the outer boundary are only weakly simple.
    const K::FT a = p.area();
    if (a == 0) continue;  // a degenerate loop (a spike walked out and back)
    (a > 0 ? outers : holes).push_back(std::move(p));
  }
  std::vector<PolygonWH> out;
  for (Polygon& o : outers) out.emplace_back(o);
  std::vector<K::FT> areas;
  for (const Polygon& o : outers) areas.push_back(o.area());
  for (Polygon& h : holes) {
    // The hole belongs to the smallest outer boundary that contains it.
    int best = -1;
    for (std::size_t i = 0; i < outers.size(); ++i) {
      bool in = false;
      for (const Point& v : h.container()) {
        // The crossing test itself, as Polygon_2::bounded_side runs it
        // without CGAL's checks (a release build): with them it first asks
        // for a strictly simple polygon, and an outer boundary that a hole
        // touches is only weakly simple (a hall of 96 small boxes made one).
        const auto side =
            CGAL::bounded_side_2(outers[i].vertices_begin(), outers[i].vertices_end(), v, K());
        if (side == CGAL::ON_UNBOUNDED_SIDE) {
          in = false;
          break;
        }
        if (side == CGAL::ON_BOUNDED_SIDE) in = true;
      }
      if (in && (best < 0 || areas[i] < areas[best])) best = static_cast<int>(i);
    }
    if (best >= 0) out[best].add_hole(std::move(h));
  }
  return out;
}

PolygonWithHoles to_double(const PolygonWH& p) {
  PolygonWithHoles out;
  for (const Point& v : p.outer_boundary().container()) out.outer.push_back(to_double(v));
  for (auto h = p.holes_begin(); h != p.holes_end(); ++h) {
    Ring r;
    for (const Point& v : h->container()) r.push_back(to_double(v));
    out.holes.push_back(std::move(r));
  }
  return out;
}

PolygonWH free_space(const Map& map) {
  auto exact = [](const Ring& r) {
    Polygon p;
    for (Vec2 v : r) p.push_back(to_exact(v));
    return p;
  };
  PolygonWH f(exact(map.boundary()));
  for (std::size_t k = 0; k < map.obstacle_count(); ++k) f.add_hole(exact(map.obstacle(k)));
  return f;
}

}  // namespace detail

using namespace detail;

namespace {

constexpr std::uint32_t kMapEdge = 0xffffffffu;
using SegTraits = CGAL::Arr_segment_traits_2<K>;
using Traits = CGAL::Arr_consolidated_curve_data_traits_2<SegTraits, std::uint32_t>;
using Dcel = CGAL::Arr_face_extended_dcel<Traits, int>;
using Overlay = CGAL::Arrangement_2<Traits, Dcel>;
using Landmarks = CGAL::Arr_landmarks_point_location<Overlay>;

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

void toggle(std::vector<std::uint32_t>& set, std::uint32_t id) {
  auto it = std::lower_bound(set.begin(), set.end(), id);
  if (it != set.end() && *it == id)
    set.erase(it);
  else
    set.insert(it, id);
}

Sector make_sector(std::uint32_t id, std::vector<std::uint32_t> features,
                   const std::vector<Cycle>& cycles) {
  Sector s;
  s.id = id;
  s.features = std::move(features);
  // Boundary cycles run with the sector on their left: the outer boundary
  // counter-clockwise, holes clockwise. Doubles suffice, except for the sign
  // of a sliver's area, which is taken exactly.
  int outer = -1;
  double best_area = 0.0;
  std::vector<Ring> rings;
  std::vector<double> areas;  // signed, sign exact
  for (const Cycle& c : cycles) {
    Ring r;
    r.reserve(c.size());
    for (const Point& p : c) r.push_back(to_double(p));
    double a = signed_area(r);
    const Box2 b = bounding_box(r);
    const double scale = std::max(b.max.x - b.min.x, b.max.y - b.min.y);
    if (std::abs(a) <= 1e-9 * scale * scale) {
      const K::FT exact = CGAL::polygon_area_2(c.begin(), c.end(), K());
      a = exact > 0 ? std::max(a, 1e-300) : std::min(a, -1e-300);
    }
    // A boundary that pinches at a vertex can walk out as two
    // counter-clockwise cycles; the larger is the outer boundary.
    if (a > 0.0 && (outer < 0 || a > best_area)) {
      outer = static_cast<int>(rings.size());
      best_area = a;
    }
    s.area_m2 += a;
    rings.push_back(std::move(r));
    areas.push_back(a);
  }
  if (outer < 0 && !rings.empty()) {
    // A sliver whose area rounds to nothing: its largest ring stands for it.
    outer = 0;
    for (int i = 1; i < static_cast<int>(rings.size()); ++i)
      if (std::abs(areas[i]) > std::abs(areas[outer])) outer = i;
    if (areas[outer] < 0.0) std::reverse(rings[outer].begin(), rings[outer].end());
  }
  for (int i = 0; i < static_cast<int>(rings.size()); ++i) {
    if (i == outer)
      s.polygon.outer = std::move(rings[i]);
    else if (areas[i] < 0.0)
      s.polygon.holes.push_back(std::move(rings[i]));
  }
  s.area_m2 = std::max(s.area_m2, 0.0);
  s.bounds = bounding_box(s.polygon.outer);
  return s;
}

}  // namespace

struct SectorMap::Locator {
  Overlay arr;
  Landmarks landmarks;
  Locator() : landmarks() {}

  /// The landmarks' answer: the sector's id, -1 outside every sector.
  std::int32_t exact(Vec2 p) const;

  /// The overlay's faces on a grid of 2 cm cells (RegionGrid), in front of
  /// the landmarks: the same answers, without the search, for the points of
  /// cells no edge meets and, by the edges and the faces on their sides,
  /// for all but those a hair from an edge. Built by index().
  RegionGrid cells;
  void index(const Box2& bounds);
};

void SectorMap::Locator::index(const Box2& bounds) {
  // A halfedge's face lies to its left; each face holds its sector's id.
  std::vector<RegionGrid::Border> edges;
  for (auto e = arr.edges_begin(); e != arr.edges_end(); ++e)
    edges.push_back({to_double(e->source()->point()), to_double(e->target()->point()),
                     e->face()->data(), e->twin()->face()->data()});
  cells =
      RegionGrid(bounds, 0.02, 4'000'000, std::move(edges), [this](Vec2 p) { return exact(p); });
}

namespace {

std::vector<Sector> overlay_sweep(const Map& map, const std::vector<ExactRegion>& regions,
                                  SectorMap::Locator& loc) {
  std::vector<Segment> segments;
  std::vector<std::uint32_t> data;
  for (const Ring& r : map.rings())
    for (std::size_t i = 0; i < r.size(); ++i) {
      segments.emplace_back(to_exact(r[i]), to_exact(r[(i + 1) % r.size()]));
      data.push_back(kMapEdge);
    }
  for (std::uint32_t f = 0; f < regions.size(); ++f)
    for (const Cycle& c : regions[f].cycles)
      for (std::size_t i = 0; i < c.size(); ++i) {
        segments.emplace_back(c[i], c[(i + 1) % c.size()]);
        data.push_back(f);
      }
  std::vector<Traits::Curve_2> curves;
  for (const auto& [piece, from] : split_overlaps(segments)) curves.emplace_back(piece, data[from]);
  Overlay& arr = loc.arr;
  CGAL::insert(arr, curves.begin(), curves.end());

  // Number the faces, then label them by a breadth-first walk.
  int count = 0;
  for (auto f = arr.faces_begin(); f != arr.faces_end(); ++f) f->set_data(count++);
  std::vector<std::vector<std::uint32_t>> label(count);
  std::vector<char> free(count, 0), seen(count, 0);
  std::deque<Overlay::Face_handle> queue{arr.unbounded_face()};
  seen[arr.unbounded_face()->data()] = 1;
  auto visit_ccb = [&](Overlay::Face_handle from, Overlay::Ccb_halfedge_circulator start) {
    auto h = start;
    do {
      Overlay::Face_handle to = h->twin()->face();
      const int a = from->data(), b = to->data();
      if (!seen[b]) {
        seen[b] = 1;
        label[b] = label[a];
        free[b] = free[a];
        for (const std::uint32_t d : h->curve().data()) {
          if (d == kMapEdge)
            free[b] = !free[b];
          else
            toggle(label[b], d);
        }
        queue.push_back(to);
      }
      ++h;
    } while (h != start);
  };
  while (!queue.empty()) {
    Overlay::Face_handle f = queue.front();
    queue.pop_front();
    if (!f->is_unbounded()) visit_ccb(f, f->outer_ccb());
    for (auto i = f->inner_ccbs_begin(); i != f->inner_ccbs_end(); ++i) visit_ccb(f, *i);
  }

  // Merge free faces with equal labels across shared edges.
  UnionFind uf(count);
  for (auto e = arr.edges_begin(); e != arr.edges_end(); ++e) {
    const int a = e->face()->data(), b = e->twin()->face()->data();
    if (a != b && free[a] && free[b] && label[a] == label[b]) uf.unite(a, b);
  }
  std::map<int, std::uint32_t> sector_of_root;
  std::vector<int> sector_of_face(count, -1);
  for (int f = 0; f < count; ++f) {
    if (!free[f]) continue;
    auto [it, fresh] =
        sector_of_root.emplace(uf.find(f), static_cast<std::uint32_t>(sector_of_root.size()));
    sector_of_face[f] = static_cast<int>(it->second);
  }
  std::vector<std::vector<std::uint32_t>> sector_label(sector_of_root.size());
  for (int f = 0; f < count; ++f)
    if (sector_of_face[f] >= 0) sector_label[sector_of_face[f]] = label[f];
  for (auto f = arr.faces_begin(); f != arr.faces_end(); ++f)
    f->set_data(sector_of_face[f->data()]);

  const auto cycles = group_cycles(arr, static_cast<int>(sector_label.size()));
  std::vector<Sector> sectors;
  for (std::uint32_t s = 0; s < sector_label.size(); ++s)
    sectors.push_back(make_sector(s, std::move(sector_label[s]), cycles[s]));
  return sectors;
}

}  // namespace

namespace detail {
std::vector<Sector> sectors_from_labelled_cycles(
    std::vector<std::pair<std::vector<std::uint32_t>, std::vector<Cycle>>> parts) {
  std::vector<Sector> out;
  for (auto& [features, cycles] : parts)
    out.push_back(make_sector(static_cast<std::uint32_t>(out.size()), std::move(features), cycles));
  return out;
}
}  // namespace detail

std::vector<Sector> overlay_regions(const Map& map,
                                    const std::vector<std::vector<PolygonWithHoles>>& regions,
                                    SectorMapDef::Overlay method) {
  std::vector<ExactRegion> exact;
  for (const auto& region : regions) {
    ExactRegion e;
    auto add = [&e](Ring r, bool outer) {
      if ((signed_area(r) > 0.0) != outer) std::reverse(r.begin(), r.end());
      Cycle c;
      for (Vec2 p : r) c.push_back(to_exact(p));
      e.cycles.push_back(std::move(c));
    };
    for (const PolygonWithHoles& p : region) {
      add(p.outer, true);
      for (const Ring& h : p.holes) add(h, false);
    }
    exact.push_back(std::move(e));
  }
  if (method == SectorMapDef::Overlay::BooleanFig4) return overlay_fig4(map, exact);
  SectorMap::Locator loc;
  return overlay_sweep(map, exact, loc);
}

SectorMap::SectorMap(SectorMap&&) noexcept = default;
SectorMap& SectorMap::operator=(SectorMap&&) noexcept = default;
SectorMap::~SectorMap() = default;

SectorMap SectorMap::build(const Map& map, const SonarDef& sonar, const SectorMapDef& def) {
  SectorMap sm;
  sm.sonar_ = sonar;
  sm.features_ = extract_features(map);

  auto t0 = Clock::now();
  const double chord = def.chord_error_fraction * sonar.max_range_m;
  std::vector<ExactRegion> regions;
  regions.reserve(sm.features_.size());
  for (const Feature& f : sm.features_) {
    regions.push_back(exact_visibility(map, f, sonar, chord));
    VisibilityRegion v;
    v.feature = f.id;
    for (const PolygonWH& p : to_polygons_with_holes(regions.back().cycles)) {
      v.components.push_back(to_double(p));
      v.area_m2 += area(v.components.back());
    }
    sm.visibility_.push_back(std::move(v));
  }
  sm.timings_.visibility_s = seconds_since(t0);

  t0 = Clock::now();
  if (def.overlay == SectorMapDef::Overlay::Sweep) {
    sm.locator_ = std::make_unique<Locator>();
    sm.sectors_ = overlay_sweep(map, regions, *sm.locator_);
    sm.timings_.overlay_s = seconds_since(t0);
    t0 = Clock::now();
    sm.locator_->landmarks.attach(sm.locator_->arr);
    sm.locator_->index(map.bounds());
    sm.timings_.locator_s = seconds_since(t0);
  } else {
    sm.sectors_ = overlay_fig4(map, regions);
    sm.timings_.overlay_s = seconds_since(t0);
  }
  sm.index_sectors(map.bounds());
  return sm;
}

std::optional<std::uint32_t> SectorMap::locate(Vec2 p) const {
  if (!std::isfinite(p.x) || !std::isfinite(p.y)) return std::nullopt;  // in no sector
  if (!locator_) {  // the reference overlay has no locator: linear scan
    for (const Sector& s : sectors_)
      if (s.bounds.contains(p) && inside(s.polygon, p)) return s.id;
    return std::nullopt;
  }
  std::int32_t id = locator_->cells.locate(p);
  if (id == RegionGrid::kMixed) id = locator_->exact(p);
  if (id < 0) return std::nullopt;
  return static_cast<std::uint32_t>(id);
}

std::int32_t SectorMap::Locator::exact(Vec2 p) const {
  const auto obj = landmarks.locate(to_exact(p));
  int id = -1;
  if (const auto* f = boost::get<Overlay::Face_const_handle>(&obj)) {
    id = (*f)->data();
  } else if (const auto* h = boost::get<Overlay::Halfedge_const_handle>(&obj)) {
    id = (*h)->face()->data();
    if (id < 0) id = (*h)->twin()->face()->data();
  } else if (const auto* v = boost::get<Overlay::Vertex_const_handle>(&obj)) {
    if ((*v)->is_isolated()) {
      id = (*v)->face()->data();
    } else {
      auto c = (*v)->incident_halfedges();
      const auto start = c;
      do {
        if (c->face()->data() >= 0) {
          id = c->face()->data();
          break;
        }
        ++c;
      } while (c != start);
    }
  }
  return id;
}

}  // namespace sectornav::sectors
