#include "sectornav/core/features.hpp"

namespace sectornav {

std::vector<Feature> extract_features(const Map& map) {
  std::vector<Feature> walls, corners;
  const auto& rings = map.rings();
  for (int r = 0; r < static_cast<int>(rings.size()); ++r) {
    const Ring& ring = rings[r];
    const int n = static_cast<int>(ring.size());
    for (int i = 0; i < n; ++i) {
      const Vec2 a = ring[i], b = ring[(i + 1) % n];
      Feature w;
      w.kind = FeatureKind::Wall;
      w.a = a;
      w.b = b;
      w.normal = normalized(perp_left(b - a));  // free space is on the left
      w.ring = r;
      w.index = i;
      walls.push_back(w);
      const Vec2 u = ring[(i + n - 1) % n];
      if (cross(a - u, b - a) > 0.0) {  // left turn: free-space angle below 180 degrees
        Feature c;
        c.kind = FeatureKind::Corner;
        c.a = c.b = a;
        c.wedge_from = normalized(b - a);
        c.wedge_to = normalized(u - a);
        c.normal = normalized(c.wedge_from + c.wedge_to);
        c.ring = r;
        c.index = i;
        corners.push_back(c);
      }
    }
  }
  std::vector<Feature> all = std::move(walls);
  all.insert(all.end(), corners.begin(), corners.end());
  for (std::size_t k = 0; k < all.size(); ++k) all[k].id = static_cast<std::uint32_t>(k);
  return all;
}

}  // namespace sectornav
