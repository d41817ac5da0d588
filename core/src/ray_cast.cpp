#include "sectornav/core/ray_cast.hpp"

#include <cmath>

namespace sectornav {

std::optional<double> ray_cast(const std::vector<Ring>& rings, Vec2 from, Vec2 dir, double max_m) {
  std::optional<double> best;
  for (const Ring& r : rings)
    for (std::size_t i = 0; i < r.size(); ++i) {
      // Parallel: a grazing ray meets the next edge.
      const auto h = ray_segment(from, dir, r[i], r[(i + 1) % r.size()], 1e-15);
      if (!h || h->t < 0.0 || h->t > max_m || h->u < 0.0 || h->u > 1.0) continue;
      if (!best || h->t < *best) best = h->t;
    }
  return best;
}

}  // namespace sectornav
