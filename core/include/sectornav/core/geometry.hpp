#pragma once
/// \file
/// Plain 2-D value types used by every module: points/vectors, poses, rings and
/// polygons with holes. World frame: x right, y up, angles counter-clockwise
/// from +x (REP 103). All lengths in metres, all angles in radians.

#include <cmath>
#include <numbers>
#include <vector>

namespace sectornav {

/// Radians per degree (scenario files and people speak degrees).
inline constexpr double kDeg = std::numbers::pi / 180.0;

/// A point or a vector in the plane, metres.
struct Vec2 {
  double x = 0.0;
  double y = 0.0;

  constexpr Vec2 operator+(Vec2 o) const { return {x + o.x, y + o.y}; }
  constexpr Vec2 operator-(Vec2 o) const { return {x - o.x, y - o.y}; }
  constexpr Vec2 operator*(double s) const { return {x * s, y * s}; }
  constexpr Vec2 operator-() const { return {-x, -y}; }
  constexpr bool operator==(const Vec2& o) const = default;
};

constexpr double dot(Vec2 a, Vec2 b) {
  return a.x * b.x + a.y * b.y;
}
/// z-component of the 3-D cross product: > 0 when b is counter-clockwise of a.
constexpr double cross(Vec2 a, Vec2 b) {
  return a.x * b.y - a.y * b.x;
}
inline double norm(Vec2 a) {
  return std::hypot(a.x, a.y);
}
inline Vec2 normalized(Vec2 a) {
  const double n = norm(a);
  return {a.x / n, a.y / n};
}
/// Rotate a vector counter-clockwise by `angle_rad`.
inline Vec2 rotated(Vec2 a, double angle_rad) {
  const double c = std::cos(angle_rad), s = std::sin(angle_rad);
  return {c * a.x - s * a.y, s * a.x + c * a.y};
}
/// Left-hand perpendicular (rotation by +90 degrees).
constexpr Vec2 perp_left(Vec2 a) {
  return {-a.y, a.x};
}
/// Orientation of the triangle (a, b, c): > 0 counter-clockwise.
constexpr double orient(Vec2 a, Vec2 b, Vec2 c) {
  return cross(b - a, c - a);
}
/// Bearing of a vector, radians in (-pi, pi].
inline double bearing(Vec2 a) {
  return std::atan2(a.y, a.x);
}
/// Wrap an angle to (-pi, pi].
double wrap_angle_slow(double a_rad);
/// Wrap an angle to (-pi, pi]: the same as wrap_angle_slow (the remainder by
/// 2 pi), without the library call for an angle within one turn of the
/// range, where the remainder is a itself or a -+ 2 pi, exact (Sterbenz).
inline double wrap_angle(double a_rad) {
  constexpr double pi = std::numbers::pi, two_pi = 2.0 * std::numbers::pi;
  if (a_rad > -pi && a_rad <= pi) return a_rad;
  if (a_rad > pi && a_rad <= two_pi) return a_rad - two_pi;
  if (a_rad < -pi && a_rad > -two_pi) return a_rad + two_pi;  // -2 pi: -0, not +0
  return wrap_angle_slow(a_rad);
}

/// The angle counter-clockwise from `from_rad` to `to_rad`, in [0, 2 pi):
/// the remainder by 2 pi, lifted when negative. Within two turns either way
/// the remainder is the difference itself or it -+ 2 pi, exact (Sterbenz),
/// without the library call.
inline double ccw_angle(double from_rad, double to_rad) {
  constexpr double two_pi = 2.0 * std::numbers::pi;
  double d = to_rad - from_rad;
  if (d >= two_pi && d < 2.0 * two_pi)
    d -= two_pi;
  else if (d < -two_pi && d >= -2.0 * two_pi)
    d += two_pi;
  else if (!(d >= -two_pi && d < two_pi))
    d = std::fmod(d, two_pi);
  return d < 0 ? d + two_pi : d;
}

/// A planar pose: position in metres and heading in radians.
struct Pose2 {
  double x_m = 0.0;
  double y_m = 0.0;
  double heading_rad = 0.0;
  Vec2 position() const { return {x_m, y_m}; }
};

/// A closed polygonal chain given by its vertices (the last connects to the first).
using Ring = std::vector<Vec2>;

/// A polygon with holes: one outer ring (counter-clockwise) and holes (clockwise).
struct PolygonWithHoles {
  Ring outer;
  std::vector<Ring> holes;
};

/// Signed area of a ring (> 0 for counter-clockwise), square metres.
double signed_area(const Ring& ring);
/// Area of a polygon with holes, square metres.
double area(const PolygonWithHoles& polygon);
/// Point in ring by the crossing rule; points exactly on an edge may go either way.
bool inside_ring(const Ring& ring, Vec2 p);
/// Point in polygon with holes (interior of outer minus interiors of holes).
bool inside(const PolygonWithHoles& polygon, Vec2 p);
/// The point of the closed segment [a, b] nearest to p.
Vec2 nearest_on_segment(Vec2 p, Vec2 a, Vec2 b);
/// Distance from point p to the closed segment [a, b].
double distance_to_segment(Vec2 p, Vec2 a, Vec2 b);
/// Distance between the closed segments [a, b] and [c, d] (0 when they meet).
double segment_distance(Vec2 a, Vec2 b, Vec2 c, Vec2 d);
/// Distance from p to the nearest edge of a ring.
double distance_to_ring(const Ring& ring, Vec2 p);
/// True when the closed segments [a, b] and [c, d] share a point.
bool segments_intersect(Vec2 a, Vec2 b, Vec2 c, Vec2 d);
/// True when the segments cross at a single point interior to both.
bool segments_cross_properly(Vec2 a, Vec2 b, Vec2 c, Vec2 d);

/// An axis-aligned box.
struct Box2 {
  Vec2 min{1e300, 1e300};
  Vec2 max{-1e300, -1e300};
  void expand(Vec2 p) {
    min = {std::fmin(min.x, p.x), std::fmin(min.y, p.y)};
    max = {std::fmax(max.x, p.x), std::fmax(max.y, p.y)};
  }
  Box2 inflated(double d) const { return {{min.x - d, min.y - d}, {max.x + d, max.y + d}}; }
  bool overlaps(const Box2& o) const {
    return !(o.min.x > max.x || o.max.x < min.x || o.min.y > max.y || o.max.y < min.y);
  }
  bool contains(Vec2 p) const {
    return p.x >= min.x && p.x <= max.x && p.y >= min.y && p.y <= max.y;
  }
};
Box2 bounding_box(const Ring& ring);

}  // namespace sectornav

namespace sectornav {

/// An ellipse: centre, semi-axes (metres) and the direction of the first axis.
struct Ellipse {
  Vec2 center;
  double semi_major_m = 0.0;
  double semi_minor_m = 0.0;
  double angle_rad = 0.0;  ///< Direction of the major axis.
  /// True when p is inside or on the ellipse.
  bool contains(Vec2 p) const;
  /// A polygon with `n` vertices that contains the ellipse (circumscribed).
  Ring outer_polygon(int n = 64) const;
};

}  // namespace sectornav
