#pragma once
/// \file
/// Features of a map (DESIGN.md, "Definitions"): every wall with its free-side
/// normal and every concave corner with its wedge. The sector map, the
/// simulator's echo labels and every output share these ids.

#include <cstdint>
#include <vector>

#include "sectornav/core/map.hpp"

namespace sectornav {

enum class FeatureKind { Wall, Corner };

/// A wall or a concave corner. Walls and corners share one id space: walls of
/// every ring first (boundary, then obstacles, in vertex order), then corners.
struct Feature {
  std::uint32_t id = 0;
  FeatureKind kind = FeatureKind::Wall;
  Vec2 a;           ///< Wall: start point (free space on the left of a->b). Corner: the vertex.
  Vec2 b;           ///< Wall: end point. Corner: equal to a.
  Vec2 normal;      ///< Wall: unit normal into free space. Corner: unit bisector of the wedge.
  Vec2 wedge_from;  ///< Corner: unit direction along one edge; the wedge runs counter-clockwise
  Vec2 wedge_to;    ///< from wedge_from to wedge_to (less than 180 degrees). Walls: unused.
  int ring = 0;     ///< Map ring (0 = boundary, k = obstacle k-1).
  int index = 0;    ///< Wall: edge index (from vertex index to index+1). Corner: vertex index.

  double length_m() const { return norm(b - a); }
};

/// Every wall and concave corner of the map, ids as documented on Feature.
std::vector<Feature> extract_features(const Map& map);

}  // namespace sectornav
