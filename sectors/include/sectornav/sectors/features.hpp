#pragma once
/// \file
/// Features of a map (DESIGN.md, "Definitions"): every wall with its free-side
/// normal and every concave corner with its wedge, and the exact per-point test
/// of "feature f is scannable from p" that everything else is checked against.

#include <cstdint>
#include <vector>

#include "sectornav/core/map.hpp"
#include "sectornav/core/scenario.hpp"

namespace sectornav::sectors {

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

/// One map edge as seen by line-of-sight tests, with free space on its left.
struct OccluderEdge {
  Vec2 a, b;  ///< The edge a->b.
  Vec2 prev;  ///< The vertex before a on its ring, to tell how a line may graze a.
  int ring = 0;
  int index = 0;
  bool reflex_a = false;  ///< Free space turns more than 180 degrees at a.
};

/// Map edges for line-of-sight tests, optionally restricted to a box.
class Occluders {
 public:
  explicit Occluders(const Map& map);
  Occluders(const Map& map, const Box2& box);
  /// The edges that can matter to a feature: those within `reach_m` of it
  /// and, for a wall, not wholly behind its line.
  Occluders(const Map& map, const Feature& feature, double reach_m);
  const std::vector<OccluderEdge>& edges() const { return edges_; }

  /// DESIGN.md's line of sight: the open segment (p, q) neither enters an
  /// obstacle nor leaves the boundary; grazing is allowed. Edges of `skip`
  /// (the feature at q) are ignored, as q lies on them.
  bool sees(Vec2 p, Vec2 q, const Feature* skip = nullptr) const;

 private:
  std::vector<OccluderEdge> edges_;
};

/// The definition of "scannable", evaluated exactly (up to floating point) at
/// one point. O(edges * vertices) per call; the reference for all tests.
class ScannabilityOracle {
 public:
  ScannabilityOracle(const Occluders& occluders, const SonarDef& sonar)
      : occ_(occluders), sonar_(sonar) {}
  bool scannable(const Feature& f, Vec2 p) const;

 private:
  bool wall(const Feature& f, Vec2 p) const;
  bool corner(const Feature& f, Vec2 p) const;
  const Occluders& occ_;
  SonarDef sonar_;
};

}  // namespace sectornav::sectors
