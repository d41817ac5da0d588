// SectorMap queries that need no exact geometry.

#include <algorithm>
#include <cmath>
#include <numbers>

#include "sectornav/sectors/sector_map.hpp"

namespace sectornav::sectors {

namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

double ccw_from(double start, double a) {
  double d = std::fmod(a - start, kTwoPi);
  if (d < 0.0) d += kTwoPi;
  return d;
}

// Whether an edge of `ring` meets an edge of the polygon `ell` (bounded by
// `eb`); an edge whose box misses `eb` meets none and is not tested.
bool ring_meets_ellipse_boundary(const Ring& ring, const Ring& ell, const Box2& eb) {
  for (std::size_t i = 0; i < ring.size(); ++i) {
    const Vec2 a = ring[i], b = ring[(i + 1) % ring.size()];
    if (std::fmax(a.x, b.x) < eb.min.x || std::fmin(a.x, b.x) > eb.max.x ||
        std::fmax(a.y, b.y) < eb.min.y || std::fmin(a.y, b.y) > eb.max.y)
      continue;
    for (std::size_t j = 0; j < ell.size(); ++j)
      if (segments_intersect(a, b, ell[j], ell[(j + 1) % ell.size()])) return true;
  }
  return false;
}

// The smallest arc containing the directions from every point of `poly` to v,
// for v outside the polygon: the union of the arcs subtended by its edges.
AngleInterval bearings_to(const std::vector<const Ring*>& rings, Vec2 v) {
  std::vector<std::pair<double, double>> arcs;  // (start, width), each < pi
  for (const Ring* r : rings)
    for (std::size_t i = 0; i < r->size(); ++i) {
      const double a = bearing(v - (*r)[i]), b = bearing(v - (*r)[(i + 1) % r->size()]);
      const double d = ccw_from(a, b);
      if (d <= std::numbers::pi)
        arcs.emplace_back(a, d);
      else
        arcs.emplace_back(b, kTwoPi - d);
    }
  if (arcs.empty()) return {};
  // Union of arcs on the circle; the answer starts after the largest gap.
  std::vector<std::pair<double, double>> iv;  // [lo, hi] in [0, 2pi) unrolled
  for (auto [s, w] : arcs) {
    const double lo = ccw_from(0.0, s);
    iv.emplace_back(lo, lo + w);
  }
  std::sort(iv.begin(), iv.end());
  std::vector<std::pair<double, double>> merged;
  for (auto p : iv)
    if (!merged.empty() && p.first <= merged.back().second)
      merged.back().second = std::max(merged.back().second, p.second);
    else
      merged.push_back(p);
  // Wrap-around: the last may overlap the first shifted by 2pi.
  double best_gap = -1.0, start = 0.0, end = 0.0;
  for (std::size_t i = 0; i < merged.size(); ++i) {
    const double hi = merged[i].second;
    const double next_lo =
        i + 1 < merged.size() ? merged[i + 1].first : merged.front().first + kTwoPi;
    const double gap = next_lo - hi;
    if (gap > best_gap) {
      best_gap = gap;
      start = next_lo;
      end = hi + kTwoPi;
    }
  }
  if (best_gap <= 0.0) return {0.0, kTwoPi};
  return {wrap_angle(start), end - start};
}

}  // namespace

bool AngleInterval::contains(double a) const {
  return width_rad >= kTwoPi || ccw_from(start_rad, a) <= width_rad;
}

void SectorMap::Buckets::cells(const Box2& b, int& x0, int& x1, int& y0, int& y1) const {
  const auto cell = [&](double v, double o, int n) {
    return std::clamp(static_cast<int>(std::floor((v - o) / cell_m)), 0, n - 1);
  };
  x0 = cell(b.min.x, origin.x, nx);
  x1 = cell(b.max.x, origin.x, nx);
  y0 = cell(b.min.y, origin.y, ny);
  y1 = cell(b.max.y, origin.y, ny);
}

void SectorMap::index_sectors(const Box2& bounds) {
  // About one sector per cell, at most 2^20 cells.
  const double w = bounds.max.x - bounds.min.x, h = bounds.max.y - bounds.min.y;
  if (sectors_.empty() || !(w > 0.0) || !(h > 0.0)) return;
  Buckets b;
  b.cell_m = std::max({std::sqrt(w * h / static_cast<double>(sectors_.size())),
                       std::sqrt(w * h / 1048576.0), 0.05});
  b.origin = bounds.min;
  b.nx = static_cast<int>(std::ceil(w / b.cell_m)) + 1;
  b.ny = static_cast<int>(std::ceil(h / b.cell_m)) + 1;
  b.ids.resize(static_cast<std::size_t>(b.nx) * static_cast<std::size_t>(b.ny));
  for (std::size_t i = 0; i < sectors_.size(); ++i) {
    int x0, x1, y0, y1;
    b.cells(sectors_[i].bounds, x0, x1, y0, y1);
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x)
        b.ids[static_cast<std::size_t>(y) * static_cast<std::size_t>(b.nx) +
              static_cast<std::size_t>(x)]
            .push_back(static_cast<std::uint32_t>(i));
  }
  buckets_ = std::move(b);
}

std::vector<std::uint32_t> SectorMap::sectors_in(const Ellipse& e) const {
  const Ring ell = e.outer_polygon(64);
  const Box2 eb = bounding_box(ell);
  // The candidates: the sectors of the grid cells the ellipse's box meets
  // (a sector whose bounds meet the box is in one of them; a box off the
  // grid is clamped to its edge, where the sectors beyond would be), in
  // ascending order as a scan of every sector would find them.
  std::vector<std::uint32_t> candidates;
  const Buckets& b = buckets_;
  if (b.ids.empty()) {
    candidates.resize(sectors_.size());
    for (std::size_t i = 0; i < sectors_.size(); ++i) candidates[i] = static_cast<std::uint32_t>(i);
  } else {
    int x0, x1, y0, y1;
    b.cells(eb, x0, x1, y0, y1);
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        const auto& ids = b.ids[static_cast<std::size_t>(y) * static_cast<std::size_t>(b.nx) +
                                static_cast<std::size_t>(x)];
        candidates.insert(candidates.end(), ids.begin(), ids.end());
      }
    std::sort(candidates.begin(), candidates.end());
    candidates.erase(std::unique(candidates.begin(), candidates.end()), candidates.end());
  }
  std::vector<std::uint32_t> out;
  for (const std::uint32_t i : candidates) {
    const Sector& s = sectors_[i];
    if (!s.bounds.overlaps(eb)) continue;
    bool hit = inside(s.polygon, e.center) || e.contains(s.polygon.outer.front()) ||
               ring_meets_ellipse_boundary(s.polygon.outer, ell, eb);
    for (std::size_t h = 0; !hit && h < s.polygon.holes.size(); ++h)
      hit = ring_meets_ellipse_boundary(s.polygon.holes[h], ell, eb);
    if (hit) out.push_back(s.id);
  }
  return out;
}

ExpectedFeature SectorMap::expected(std::uint32_t sector, std::uint32_t feature,
                                    const Ring* within) const {
  const Sector& s = sectors_.at(sector);
  const Feature& f = features_.at(feature);
  std::vector<const Ring*> rings;
  if (within) {
    rings.push_back(within);
  } else {
    rings.push_back(&s.polygon.outer);
    for (const Ring& h : s.polygon.holes) rings.push_back(&h);
  }
  ExpectedFeature ex;
  ex.feature = feature;
  double lo = 1e300, hi = 0.0;
  if (f.kind == FeatureKind::Wall) {
    // Distance to the wall's line is linear over the polygon: extreme at vertices.
    for (const Ring* r : rings)
      for (Vec2 p : *r) {
        const double d = dot(p - f.a, f.normal);
        lo = std::min(lo, d);
        hi = std::max(hi, d);
      }
    lo = std::max(lo, 0.0);
    hi = hi / std::cos(sonar_.max_incidence_rad);
    const double back = bearing(-f.normal);
    ex.bearing_rad = {wrap_angle(back - sonar_.max_incidence_rad), 2.0 * sonar_.max_incidence_rad};
  } else {
    for (const Ring* r : rings)
      for (std::size_t i = 0; i < r->size(); ++i) {
        lo = std::min(lo, distance_to_segment(f.a, (*r)[i], (*r)[(i + 1) % r->size()]));
        hi = std::max(hi, norm((*r)[i] - f.a));
      }
    ex.bearing_rad = bearings_to(rings, f.a);
  }
  ex.range_m = {std::max(lo, sonar_.min_range_m), std::min(hi, sonar_.max_range_m)};
  return ex;
}

std::size_t SectorMap::max_visibility_number() const {
  std::size_t m = 0;
  for (const Sector& s : sectors_) m = std::max(m, s.visibility_number());
  return m;
}

std::vector<std::size_t> SectorMap::visibility_histogram() const {
  std::vector<std::size_t> h(max_visibility_number() + 1, 0);
  for (const Sector& s : sectors_) ++h[s.visibility_number()];
  return h;
}

}  // namespace sectornav::sectors
