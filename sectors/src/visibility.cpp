// Visibility regions of single features under the sonar limits.
//
// The region of a feature f is bounded by pieces of a finite set of critical
// curves: the map's walls, the limits of range and incidence seen from the
// feature's extreme points, and the curves on which a blocking vertex w makes
// the set of usable echo points appear or vanish (shadow lines through w,
// incidence-limit lines through w, the range conchoids with pole w, and lines
// through two blocking vertices). All candidate curves are inserted into one
// exact arrangement; each face lies entirely inside or entirely outside the
// region, so a single evaluation of the definition (ScannabilityOracle) at an
// interior point of each face classifies it. Circles and conchoids are drawn
// as polylines within the chord error; circles centred on a map vertex use a
// fixed angular grid so that every feature at that vertex draws the same chords.

#include <CGAL/Arrangement_2.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "exact.hpp"

namespace sectornav::sectors::detail {

namespace {

using Traits = CGAL::Arr_segment_traits_2<K>;
using Dcel = CGAL::Arr_face_extended_dcel<Traits, int>;
using Arrangement = CGAL::Arrangement_2<Traits, Dcel>;

class CurveSet {
 public:
  CurveSet(double chord_error_m) : tol_(chord_error_m) {}

  void add(const Point& a, const Point& b) {
    if (a != b) segments_.emplace_back(a, b);
  }
  void add(Vec2 a, Vec2 b) { add(to_exact(a), to_exact(b)); }
  // The exact segment from w along the line p->w, to p + (w - p) * k.
  void ray_through(Vec2 p, Vec2 w, double reach_m) {
    const double k = reach_m / norm(w - p);
    if (k <= 1.0) return;
    const Point P = to_exact(p), W = to_exact(w);
    add(W, P + (W - P) * K::FT(k));
  }
  // Arc of the circle (c, r) covering angles [lo, hi] (radians), on the fixed grid.
  void arc(Vec2 c, double r, double lo, double hi) {
    const int n = grid_size(r);
    const double step = 2.0 * std::numbers::pi / n;
    const long k0 = static_cast<long>(std::floor(lo / step)) - 1;
    const long k1 = static_cast<long>(std::ceil(hi / step)) + 1;
    Vec2 prev = grid_point(c, r, k0, n);
    for (long k = k0 + 1; k <= std::min(k1, k0 + n); ++k) {
      const Vec2 p = grid_point(c, r, k, n);
      add(prev, p);
      prev = p;
    }
  }
  // A parametric curve drawn as a polyline within the chord error.
  template <class F>
  void curve(F f, double s0, double s1) {
    const int pieces = 2;
    for (int i = 0; i < pieces; ++i)
      refine(f, s0 + (s1 - s0) * i / pieces, s0 + (s1 - s0) * (i + 1) / pieces, 0);
  }
  std::vector<Segment>& segments() { return segments_; }

 private:
  int grid_size(double r) const {
    if (tol_ >= r) return 8;
    return std::max(8, static_cast<int>(std::ceil(std::numbers::pi / std::acos(1.0 - tol_ / r))));
  }
  static Vec2 grid_point(Vec2 c, double r, long k, int n) {
    const long m = ((k % n) + n) % n;
    const double a = 2.0 * std::numbers::pi * static_cast<double>(m) / n;
    return {c.x + r * std::cos(a), c.y + r * std::sin(a)};
  }
  template <class F>
  void refine(F& f, double s0, double s1, int depth) {
    const Vec2 p0 = f(s0), p1 = f(s1), pm = f(0.5 * (s0 + s1));
    if (depth < 12 && distance_to_segment(pm, p0, p1) > tol_) {
      refine(f, s0, 0.5 * (s0 + s1), depth + 1);
      refine(f, 0.5 * (s0 + s1), s1, depth + 1);
      return;
    }
    add(p0, p1);
  }

  double tol_;
  std::vector<Segment> segments_;
};

// An interior point of a bounded face: the middle of the widest horizontal
// chord through the face, on a scan line between vertex heights.
Vec2 interior_point(Arrangement::Face_const_handle f) {
  std::vector<std::pair<Vec2, Vec2>> edges;
  std::vector<double> ys;
  auto collect = [&](Arrangement::Ccb_halfedge_const_circulator start) {
    auto c = start;
    do {
      const Vec2 a = to_double(c->source()->point()), b = to_double(c->target()->point());
      edges.emplace_back(a, b);
      ys.push_back(a.y);
      ++c;
    } while (c != start);
  };
  collect(f->outer_ccb());
  for (auto h = f->inner_ccbs_begin(); h != f->inner_ccbs_end(); ++h) collect(*h);
  std::sort(ys.begin(), ys.end());
  ys.erase(std::unique(ys.begin(), ys.end()), ys.end());
  std::vector<std::pair<double, double>> gaps;  // (gap, y)
  for (std::size_t i = 1; i < ys.size(); ++i)
    gaps.emplace_back(ys[i] - ys[i - 1], 0.5 * (ys[i] + ys[i - 1]));
  std::sort(gaps.rbegin(), gaps.rend());
  Vec2 best{};
  double best_width = -1.0;
  for (std::size_t g = 0; g < std::min<std::size_t>(gaps.size(), 4); ++g) {
    const double y = gaps[g].second;
    std::vector<double> xs;
    for (const auto& [a, b] : edges)
      if ((a.y < y) != (b.y < y)) xs.push_back(a.x + (y - a.y) * (b.x - a.x) / (b.y - a.y));
    std::sort(xs.begin(), xs.end());
    for (std::size_t i = 0; i + 1 < xs.size(); i += 2)
      if (xs[i + 1] - xs[i] > best_width) {
        best_width = xs[i + 1] - xs[i];
        best = {0.5 * (xs[i] + xs[i + 1]), y};
      }
  }
  return best;
}

double angle_of(Vec2 v) {
  return std::atan2(v.y, v.x);
}

void wall_curves(const Feature& f, const SonarDef& s, const Occluders& occ, CurveSet& cs) {
  const double rmax = s.max_range_m, rmin = s.min_range_m, th = s.max_incidence_rad;
  const double len = f.length_m();
  const Vec2 dir = (f.b - f.a) * (1.0 / len), n = f.normal;
  const double t = std::tan(th), c = std::cos(th), margin = 0.02 * rmax;
  // Every straight candidate runs until it has crossed the far limit y = rmax
  // (in the wall's frame), so that the candidates close their faces.
  const double reach = rmax / c + margin;
  const double na = angle_of(n);
  for (const Vec2 end : {f.a, f.b}) {
    for (const double sg : {-1.0, 1.0}) cs.add(end, end + rotated(n, sg * th) * reach);
    cs.arc(end, rmax, na - th, na + th);
    cs.arc(end, rmin, na - th, na + th);
  }
  // The normals at the ends: where the far limit turns from the line y = rmax
  // into the arcs. The arcs' polylines run inside the circles, which touch the
  // line there; without these, the sliver between would be one mixed face.
  for (const Vec2 end : {f.a, f.b}) cs.add(end, end + n * (rmax + margin));
  const double side = rmax * t + margin;  // where the cone rays cross y = rmax
  for (const double off : {rmax, rmin * c})
    cs.add(f.a + n * off - dir * side, f.b + n * off + dir * side);

  std::vector<Vec2> blockers;
  for (const OccluderEdge& e : occ.edges()) {
    cs.add(e.a, e.b);
    if (!e.reflex_a || e.a == f.a || e.a == f.b) continue;
    const Vec2 w = e.a;
    const double wv = dot(w - f.a, n), wu = dot(w - f.a, dir);
    if (wv <= 0.0 || wv >= rmax || distance_to_segment(w, f.a, f.b) >= rmax) continue;
    // No sight line from the wall inside the incidence cone passes w unless w
    // lies in the cone swept along the wall.
    if (wu < -wv * t || wu > len + wv * t) continue;
    blockers.push_back(w);
    for (const double sg : {-1.0, 1.0})
      cs.add(w, w + rotated(n, sg * th) * ((rmax - wv) / c + margin));
    for (const Vec2 end : {f.a, f.b}) cs.ray_through(end, w, reach);
    for (const double r : {rmin, rmax}) {
      if (wv >= r) continue;
      const double span = std::min(wv * t, std::sqrt(r * r - wv * wv));
      const double s0 = std::max(0.0, wu - span), s1 = std::min(len, wu + span);
      if (s0 >= s1) continue;
      cs.curve(
          [&](double sp) {
            const Vec2 q = f.a + dir * sp;
            return q + normalized(w - q) * r;
          },
          s0, s1);
    }
  }
  // Lines through two blockers that meet the wall within the incidence cone.
  for (std::size_t i = 0; i < blockers.size(); ++i)
    for (std::size_t j = i + 1; j < blockers.size(); ++j) {
      Vec2 w1 = blockers[i], w2 = blockers[j];
      double v1 = dot(w1 - f.a, n), v2 = dot(w2 - f.a, n);
      if (v1 == v2) continue;
      if (v1 > v2) {
        std::swap(w1, w2);
        std::swap(v1, v2);
      }
      const double lambda = -v1 / (v2 - v1);  // w1 + lambda (w2 - w1) lies on the wall's line
      const Vec2 q = w1 + (w2 - w1) * lambda;
      const double sq = dot(q - f.a, dir);
      if (sq < 0.0 || sq > len) continue;
      const double dist = norm(w2 - q);
      if (dist >= rmax || dot(normalized(w2 - q), n) < c) continue;
      const double mu = lambda + (1.0 - lambda) * reach / dist;
      const Point W1 = to_exact(w1), W2 = to_exact(w2);
      cs.add(W2, W1 + (W2 - W1) * K::FT(mu));
    }
}

void corner_curves(const Feature& f, const SonarDef& s, const Occluders& occ, CurveSet& cs) {
  const double rmax = s.max_range_m, margin = 0.02 * rmax;
  const double lo = angle_of(f.wedge_from);
  double sweep = angle_of(f.wedge_to) - lo;
  if (sweep < 0.0) sweep += 2.0 * std::numbers::pi;
  cs.arc(f.a, rmax, lo, lo + sweep);
  cs.arc(f.a, s.min_range_m, lo, lo + sweep);
  for (const OccluderEdge& e : occ.edges()) {
    cs.add(e.a, e.b);
    if (e.a == f.a) {  // the two edges at the corner, continued to full range
      cs.ray_through(f.a, e.b, rmax + margin);
      cs.ray_through(f.a, e.prev, rmax + margin);
    }
    if (!e.reflex_a || e.a == f.a) continue;
    const Vec2 d = e.a - f.a;
    if (norm(d) >= rmax || cross(f.wedge_from, d) < 0.0 || cross(d, f.wedge_to) < 0.0) continue;
    if (!occ.sees(e.a, f.a, &f)) continue;  // a hidden vertex casts no shadow edge
    cs.ray_through(f.a, e.a, rmax + margin);
  }
}

}  // namespace

ExactRegion exact_visibility(const Map& map, const Feature& f, const SonarDef& sonar,
                             double chord_error_m) {
  Box2 box;
  box.expand(f.a);
  box.expand(f.b);
  const Occluders occ(map, f, 1.05 * sonar.max_range_m);
  CurveSet cs(chord_error_m);
  // A frame around everything the feature can reach: every candidate face is
  // then bounded and classified, even where the candidates leave a gap.
  const Box2 frame = box.inflated(1.05 * sonar.max_range_m);
  const Vec2 corners[4] = {
      frame.min, {frame.max.x, frame.min.y}, frame.max, {frame.min.x, frame.max.y}};
  for (int i = 0; i < 4; ++i) cs.add(corners[i], corners[(i + 1) % 4]);
  if (f.kind == FeatureKind::Wall)
    wall_curves(f, sonar, occ, cs);
  else
    corner_curves(f, sonar, occ, cs);

  Arrangement arr;
  std::vector<Segment> pieces;
  for (const auto& [piece, from] : split_overlaps(cs.segments())) pieces.push_back(piece);
  CGAL::insert(arr, pieces.begin(), pieces.end());
  const ScannabilityOracle oracle(occ, sonar);
  bool any = false;
  for (auto face = arr.faces_begin(); face != arr.faces_end(); ++face) {
    face->set_data(-1);
    if (face->is_unbounded()) continue;
    if (oracle.scannable(f, interior_point(face))) {
      face->set_data(0);
      any = true;
    }
  }
  ExactRegion region;
  if (any) region.cycles = std::move(group_cycles(arr, 1).front());
  return region;
}

}  // namespace sectornav::sectors::detail
