#pragma once
/// \file
/// A ray against the edges of polygon rings: how far a ray from `from` along
/// `dir` (unit length) travels before it meets an edge.

#include <optional>
#include <vector>

#include "sectornav/core/geometry.hpp"

namespace sectornav {

/// The distance along the ray to the nearest edge of `rings` within `max_m`;
/// std::nullopt when none is that near. An edge through `from` itself counts
/// at distance 0.
std::optional<double> ray_cast(const std::vector<Ring>& rings, Vec2 from, Vec2 dir, double max_m);

}  // namespace sectornav
