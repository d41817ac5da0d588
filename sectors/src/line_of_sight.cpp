#include "sectornav/sectors/line_of_sight.hpp"

#include <algorithm>
#include <cmath>

namespace sectornav::sectors {

namespace {

// True when direction d lies strictly inside the counter-clockwise sweep from s to e.
bool strictly_in_sweep(Vec2 s, Vec2 e, Vec2 d) {
  if (cross(s, e) >= 0.0) return cross(s, d) > 0.0 && cross(d, e) > 0.0;
  return !(cross(e, d) >= 0.0 && cross(d, s) >= 0.0);
}

bool is_skipped(const OccluderEdge& e, const Feature* f) {
  if (!f || e.ring != f->ring) return false;
  if (f->kind == FeatureKind::Wall) return e.index == f->index;
  // A corner: both edges at its vertex.
  return e.index == f->index || e.b == f->a;
}

}  // namespace

Occluders::Occluders(const Map& map) : Occluders(map, Box2{{-1e300, -1e300}, {1e300, 1e300}}) {}

Occluders::Occluders(const Map& map, const Box2& box) {
  const auto& rings = map.rings();
  for (int r = 0; r < static_cast<int>(rings.size()); ++r) {
    const Ring& ring = rings[r];
    const int n = static_cast<int>(ring.size());
    for (int i = 0; i < n; ++i) {
      OccluderEdge e;
      e.a = ring[i];
      e.b = ring[(i + 1) % n];
      e.prev = ring[(i + n - 1) % n];
      e.ring = r;
      e.index = i;
      e.reflex_a = cross(e.a - e.prev, e.b - e.a) < 0.0;
      Box2 eb;
      eb.expand(e.a);
      eb.expand(e.b);
      if (eb.overlaps(box)) edges_.push_back(e);
    }
  }
}

Occluders::Occluders(const Map& map, const Feature& f, double reach) {
  Box2 box;
  box.expand(f.a);
  box.expand(f.b);
  const Occluders near(map, box.inflated(reach));
  for (const OccluderEdge& e : near.edges()) {
    const double d =
        std::min({distance_to_segment(e.a, f.a, f.b), distance_to_segment(e.b, f.a, f.b),
                  distance_to_segment(f.a, e.a, e.b), distance_to_segment(f.b, e.a, e.b)});
    const bool crosses = segments_intersect(e.a, e.b, f.a, f.b);
    if (!crosses && d > reach) continue;
    if (f.kind == FeatureKind::Wall && dot(e.a - f.a, f.normal) <= 0.0 &&
        dot(e.b - f.a, f.normal) <= 0.0 && !(e.ring == f.ring && (e.b == f.a || e.a == f.b)))
      continue;
    edges_.push_back(e);
  }
}

bool Occluders::sees(Vec2 p, Vec2 q, const Feature* skip) const {
  const Vec2 d = q - p;
  for (const OccluderEdge& e : edges_) {
    if (is_skipped(e, skip)) continue;
    if (segments_cross_properly(p, q, e.a, e.b)) return false;
    // The segment passes exactly through vertex a: it enters solid ground if
    // either of its directions points strictly into the solid side at a.
    if (orient(p, q, e.a) == 0.0) {
      const double t = dot(e.a - p, d);
      if (t > 0.0 && t < dot(d, d)) {
        const Vec2 to_prev = e.prev - e.a, to_next = e.b - e.a;
        if (strictly_in_sweep(to_prev, to_next, d) || strictly_in_sweep(to_prev, to_next, -d))
          return false;
      }
    }
  }
  return true;
}

bool ScannabilityOracle::scannable(const Feature& f, Vec2 p) const {
  return f.kind == FeatureKind::Wall ? wall(f, p) : corner(f, p);
}

bool ScannabilityOracle::corner(const Feature& f, Vec2 p) const {
  const Vec2 d = p - f.a;
  const double r = norm(d);
  if (r < sonar_.min_range_m || r > sonar_.max_range_m) return false;
  if (cross(f.wedge_from, d) < 0.0 || cross(d, f.wedge_to) < 0.0) return false;
  return occ_.sees(p, f.a, &f);
}

bool ScannabilityOracle::wall(const Feature& f, Vec2 p) const {
  // Local frame: origin a, x along the wall, y along the free-side normal.
  const double len = f.length_m();
  const Vec2 dir = (f.b - f.a) * (1.0 / len);
  const Vec2 rel = p - f.a;
  const double u = dot(rel, dir), v = dot(rel, f.normal);
  if (v <= 0.0 || v > sonar_.max_range_m) return false;
  const double hi = std::sqrt(sonar_.max_range_m * sonar_.max_range_m - v * v);
  const double lo =
      v < sonar_.min_range_m ? std::sqrt(sonar_.min_range_m * sonar_.min_range_m - v * v) : 0.0;
  const double cone = v * std::tan(sonar_.max_incidence_rad);
  const double reach = std::min(hi, cone);
  if (lo > reach) return false;
  // The echo points q = a + dir * s that satisfy range and incidence: |s - u| in [lo, reach].
  std::pair<double, double> spans[2] = {{u - reach, u - lo}, {u + lo, u + reach}};
  const int span_count = lo == 0.0 ? 1 : 2;
  if (span_count == 1) spans[0] = {u - reach, u + reach};

  // Visibility from p along the wall changes only at the central projections
  // of map vertices lying between p and the wall's line.
  std::vector<double> cuts;
  for (const OccluderEdge& e : occ_.edges()) {
    const Vec2 w = e.a - f.a;
    const double wv = dot(w, f.normal);
    if (wv <= 0.0 || wv >= v) continue;
    const double wu = dot(w, dir);
    cuts.push_back(u + (wu - u) * v / (v - wv));
  }
  std::sort(cuts.begin(), cuts.end());
  for (int k = 0; k < span_count; ++k) {
    const double s0 = std::max(0.0, spans[k].first), s1 = std::min(len, spans[k].second);
    if (s0 > s1) continue;
    if (s0 == s1) {
      if (occ_.sees(p, f.a + dir * s0, &f)) return true;
      continue;
    }
    double prev = s0;
    auto it = std::upper_bound(cuts.begin(), cuts.end(), s0);
    while (true) {
      const double next = (it != cuts.end() && *it < s1) ? *it : s1;
      if (next > prev && occ_.sees(p, f.a + dir * (0.5 * (prev + next)), &f)) return true;
      if (next >= s1) break;
      prev = next;
      ++it;
    }
  }
  return false;
}

}  // namespace sectornav::sectors
