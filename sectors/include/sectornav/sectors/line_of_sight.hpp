#pragma once
/// \file
/// Line of sight against the map's edges, and the exact per-point test of
/// "feature f is scannable from p" that everything else is checked against.
/// The features themselves (walls and concave corners) are in core/features.hpp.

#include <cstdint>
#include <vector>

#include "sectornav/core/features.hpp"
#include "sectornav/core/map.hpp"
#include "sectornav/core/sonar.hpp"

namespace sectornav::sectors {

// Features themselves live in core, so that the simulator can label echoes
// with the same ids without depending on this library.
using sectornav::extract_features;
using sectornav::Feature;
using sectornav::FeatureKind;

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
