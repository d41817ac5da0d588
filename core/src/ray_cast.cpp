#include "sectornav/core/ray_cast.hpp"

#include <cmath>

namespace sectornav {

std::optional<double> ray_cast(const std::vector<Ring>& rings, Vec2 from, Vec2 dir, double max_m) {
  std::optional<double> best;
  for (const Ring& r : rings)
    for (std::size_t i = 0; i < r.size(); ++i) {
      const Vec2 a = r[i], b = r[(i + 1) % r.size()];
      const Vec2 e = b - a;
      const double den = cross(dir, e);
      if (std::abs(den) < 1e-15) continue;  // parallel: a grazing ray meets the next edge
      const Vec2 w = a - from;
      const double t = cross(w, e) / den;    // along the ray
      const double u = cross(w, dir) / den;  // along the edge, 0..1
      if (t < 0.0 || t > max_m || u < 0.0 || u > 1.0) continue;
      if (!best || t < *best) best = t;
    }
  return best;
}

}  // namespace sectornav
