#include "sectornav/sim/world_def.hpp"

#include <cmath>

namespace sectornav::sim {

Vec2 Mover::position_at(double t_s) const {
  if (path.size() < 2 || speed_mps <= 0.0 || t_s <= 0.0)
    return path.empty() ? Vec2{} : path.front();
  double total = 0.0;
  for (std::size_t i = 0; i + 1 < path.size(); ++i) total += norm(path[i + 1] - path[i]);
  if (total <= 0.0) return path.front();
  double s = speed_mps * t_s;
  if (loop) {
    s = std::fmod(s, 2.0 * total);
    if (s > total) s = 2.0 * total - s;  // on the way back
  } else if (s >= total) {
    return path.back();
  }
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    const double len = norm(path[i + 1] - path[i]);
    if (s <= len && len > 0.0) return path[i] + (path[i + 1] - path[i]) * (s / len);
    s -= len;
  }
  return path.back();
}

Ring Mover::polygon_at(double t_s) const {
  const Vec2 c = position_at(t_s);
  Ring out;
  for (const Vec2 v : polygon) out.push_back(c + v);
  return out;
}

}  // namespace sectornav::sim
