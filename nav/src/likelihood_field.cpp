#include "sectornav/nav/likelihood_field.hpp"

#include <algorithm>
#include <cmath>

namespace sectornav::nav {

LikelihoodField::LikelihoodField(const Map& map, double resolution_m, double max_distance_m,
                                 double margin_m)
    : LikelihoodField(extract_features(map), resolution_m, max_distance_m, margin_m) {}

LikelihoodField::LikelihoodField(const std::vector<Feature>& features, double resolution_m,
                                 double max_distance_m, double margin_m)
    : resolution_(resolution_m), max_distance_(max_distance_m) {
  Box2 b;
  for (const Feature& f : features) {
    b.expand(f.a);
    b.expand(f.b);
  }
  if (b.min.x > b.max.x) b = {{0, 0}, {0, 0}};
  origin_ = b.min - Vec2{margin_m, margin_m};
  width_ = static_cast<int>(std::ceil((b.max.x - b.min.x + 2 * margin_m) / resolution_m));
  height_ = static_cast<int>(std::ceil((b.max.y - b.min.y + 2 * margin_m) / resolution_m));
  cells_.assign(static_cast<std::size_t>(width_) * height_, static_cast<float>(max_distance_m));
  const auto cell = [&](double v, double o) {
    return static_cast<int>(std::floor((v - o) / resolution_m));
  };
  // Each wall writes its distance into the cells of its bounding box grown
  // by the cap: the work is the walls' area of influence, not cells x walls.
  for (const Feature& f : features) {
    if (f.kind != FeatureKind::Wall) continue;
    const int x0 = std::max(0, cell(std::min(f.a.x, f.b.x) - max_distance_m, origin_.x));
    const int x1 = std::min(width_ - 1, cell(std::max(f.a.x, f.b.x) + max_distance_m, origin_.x));
    const int y0 = std::max(0, cell(std::min(f.a.y, f.b.y) - max_distance_m, origin_.y));
    const int y1 = std::min(height_ - 1, cell(std::max(f.a.y, f.b.y) + max_distance_m, origin_.y));
    for (int y = y0; y <= y1; ++y) {
      for (int x = x0; x <= x1; ++x) {
        const Vec2 p = origin_ + Vec2{(x + 0.5) * resolution_m, (y + 0.5) * resolution_m};
        float& d = cells_[static_cast<std::size_t>(y) * width_ + x];
        d = std::min(d, static_cast<float>(distance_to_segment(p, f.a, f.b)));
      }
    }
  }
}

}  // namespace sectornav::nav
