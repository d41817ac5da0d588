#include "sectornav/core/geometry.hpp"

#include <algorithm>
#include <numbers>

namespace sectornav {

double wrap_angle_slow(double a) {
  a = std::remainder(a, 2.0 * std::numbers::pi);
  if (a <= -std::numbers::pi) a += 2.0 * std::numbers::pi;
  return a;
}

double signed_area(const Ring& ring) {
  double s = 0.0;
  const std::size_t n = ring.size();
  for (std::size_t i = 0; i < n; ++i) s += cross(ring[i], ring[(i + 1) % n]);
  return 0.5 * s;
}

double area(const PolygonWithHoles& polygon) {
  double a = std::abs(signed_area(polygon.outer));
  for (const Ring& h : polygon.holes) a -= std::abs(signed_area(h));
  return a;
}

bool inside_ring(const Ring& ring, Vec2 p) {
  bool in = false;
  const std::size_t n = ring.size();
  for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
    const Vec2 a = ring[i], b = ring[j];
    if ((a.y > p.y) != (b.y > p.y)) {
      const double x = a.x + (p.y - a.y) * (b.x - a.x) / (b.y - a.y);
      if (p.x < x) in = !in;
    }
  }
  return in;
}

bool inside(const PolygonWithHoles& polygon, Vec2 p) {
  if (!inside_ring(polygon.outer, p)) return false;
  return std::none_of(polygon.holes.begin(), polygon.holes.end(),
                      [&](const Ring& h) { return inside_ring(h, p); });
}

Vec2 nearest_on_segment(Vec2 p, Vec2 a, Vec2 b) {
  const Vec2 ab = b - a;
  const double len2 = dot(ab, ab);
  const double t = len2 > 0.0 ? std::clamp(dot(p - a, ab) / len2, 0.0, 1.0) : 0.0;
  return a + ab * t;
}

double distance_to_segment(Vec2 p, Vec2 a, Vec2 b) {
  return norm(p - nearest_on_segment(p, a, b));
}

double segment_distance(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
  if (segments_intersect(a, b, c, d)) return 0.0;
  return std::min({distance_to_segment(a, c, d), distance_to_segment(b, c, d),
                   distance_to_segment(c, a, b), distance_to_segment(d, a, b)});
}

double distance_to_ring(const Ring& ring, Vec2 p) {
  double d = 1e300;
  for (std::size_t i = 0; i < ring.size(); ++i)
    d = std::min(d, distance_to_segment(p, ring[i], ring[(i + 1) % ring.size()]));
  return d;
}

namespace {
int sign(double v) {
  return (v > 0.0) - (v < 0.0);
}
bool on_segment(Vec2 a, Vec2 b, Vec2 p) {
  return std::min(a.x, b.x) <= p.x && p.x <= std::max(a.x, b.x) && std::min(a.y, b.y) <= p.y &&
         p.y <= std::max(a.y, b.y);
}
}  // namespace

bool segments_intersect(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
  const int o1 = sign(orient(a, b, c)), o2 = sign(orient(a, b, d));
  const int o3 = sign(orient(c, d, a)), o4 = sign(orient(c, d, b));
  if (o1 != o2 && o3 != o4) return true;
  if (o1 == 0 && on_segment(a, b, c)) return true;
  if (o2 == 0 && on_segment(a, b, d)) return true;
  if (o3 == 0 && on_segment(c, d, a)) return true;
  if (o4 == 0 && on_segment(c, d, b)) return true;
  return false;
}

bool segments_cross_properly(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
  const int o1 = sign(orient(a, b, c)), o2 = sign(orient(a, b, d));
  const int o3 = sign(orient(c, d, a)), o4 = sign(orient(c, d, b));
  return o1 * o2 < 0 && o3 * o4 < 0;
}

Box2 bounding_box(const Ring& ring) {
  Box2 b;
  for (Vec2 p : ring) b.expand(p);
  return b;
}

}  // namespace sectornav

namespace sectornav {

bool Ellipse::contains(Vec2 p) const {
  const Vec2 d = rotated(p - center, -angle_rad);
  const double a = std::max(semi_major_m, 1e-300), b = std::max(semi_minor_m, 1e-300);
  return (d.x * d.x) / (a * a) + (d.y * d.y) / (b * b) <= 1.0;
}

Ring Ellipse::outer_polygon(int n) const {
  // Scaling the inscribed polygon by 1/cos(pi/n) makes it contain the ellipse.
  const double grow = 1.0 / std::cos(std::numbers::pi / n);
  Ring r;
  for (int i = 0; i < n; ++i) {
    const double t = 2.0 * std::numbers::pi * i / n;
    r.push_back(center +
                rotated(Vec2{semi_major_m * grow * std::cos(t), semi_minor_m * grow * std::sin(t)},
                        angle_rad));
  }
  return r;
}

}  // namespace sectornav
