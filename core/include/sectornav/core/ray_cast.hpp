#pragma once
/// \file
/// Rays against segments: the one intersection primitive that the sonar
/// model, the particle filter, the navigator and the pictures share, and a
/// ray against the edges of polygon rings.

#include <cmath>
#include <optional>
#include <vector>

#include "sectornav/core/geometry.hpp"

namespace sectornav {

/// Where a ray meets the line of a segment: `t` along the ray in units of
/// its direction's length, `u` along the segment (0 at a, 1 at b).
struct RaySegmentHit {
  double t = 0.0;
  double u = 0.0;
};

/// The ray from `from` along `dir` against the line of [a, b]; std::nullopt
/// when they are parallel (|cross(dir, b - a)| <= parallel_eps). The caller
/// decides which t and u count (a hit on the segment has 0 <= u <= 1).
inline std::optional<RaySegmentHit> ray_segment(Vec2 from, Vec2 dir, Vec2 a, Vec2 b,
                                                double parallel_eps = 0.0) {
  const Vec2 e = b - a;
  const double den = cross(dir, e);
  if (std::abs(den) <= parallel_eps) return std::nullopt;
  const Vec2 w = a - from;
  return RaySegmentHit{cross(w, e) / den, cross(w, dir) / den};
}

/// The distance along the ray to the nearest edge of `rings` within `max_m`;
/// std::nullopt when none is that near. An edge through `from` itself counts
/// at distance 0.
std::optional<double> ray_cast(const std::vector<Ring>& rings, Vec2 from, Vec2 dir, double max_m);

}  // namespace sectornav
