#include "sectornav/core/region_grid.hpp"

#include <algorithm>
#include <cmath>

namespace sectornav {

RegionGrid::RegionGrid(const Box2& bounds, double cell_m, std::size_t max_cells,
                       const std::vector<std::pair<Vec2, Vec2>>& segments,
                       const std::function<std::int32_t(Vec2)>& label) {
  const double w = bounds.max.x - bounds.min.x, h = bounds.max.y - bounds.min.y;
  cell_m_ = std::max(cell_m, std::sqrt(w * h / static_cast<double>(max_cells)));
  origin_ = bounds.min - Vec2{cell_m_, cell_m_};
  nx_ = static_cast<int>(std::ceil(w / cell_m_)) + 2;
  ny_ = static_cast<int>(std::ceil(h / cell_m_)) + 2;
  constexpr std::int32_t kUnset = kMixed + 1;
  cells_.assign(static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_), kUnset);
  const auto cell = [&](int ix, int iy) -> std::int32_t& {
    return cells_[static_cast<std::size_t>(iy) * static_cast<std::size_t>(nx_) +
                  static_cast<std::size_t>(ix)];
  };
  // Every cell whose closed box meets a segment widened by kEps: row by row,
  // the segment's x-range within the row.
  constexpr double kEps = 1e-7;
  for (const auto& segment : segments) {
    const Vec2 a = segment.first, b = segment.second;  // captured below: not a binding
    const double y_lo = std::min(a.y, b.y) - kEps, y_hi = std::max(a.y, b.y) + kEps;
    const int r0 = std::max(0, static_cast<int>(std::floor((y_lo - origin_.y) / cell_m_)));
    const int r1 = std::min(ny_ - 1, static_cast<int>(std::floor((y_hi - origin_.y) / cell_m_)));
    for (int iy = r0; iy <= r1; ++iy) {
      const double lo = std::max(y_lo, origin_.y + iy * cell_m_);
      const double hi = std::min(y_hi, origin_.y + (iy + 1) * cell_m_);
      double x0 = std::min(a.x, b.x), x1 = std::max(a.x, b.x);
      if (std::abs(b.y - a.y) > kEps) {
        const auto x_at = [&](double y) {
          return a.x + (b.x - a.x) * std::clamp((y - a.y) / (b.y - a.y), 0.0, 1.0);
        };
        x0 = std::min(x_at(lo), x_at(hi));
        x1 = std::max(x_at(lo), x_at(hi));
      }
      const int c0 = std::max(0, static_cast<int>(std::floor((x0 - kEps - origin_.x) / cell_m_)));
      const int c1 =
          std::min(nx_ - 1, static_cast<int>(std::floor((x1 + kEps - origin_.x) / cell_m_)));
      for (int ix = c0; ix <= c1; ++ix) cell(ix, iy) = kMixed;
    }
  }
  // Each 4-connected run of the other cells: one exact answer.
  std::vector<std::pair<int, int>> stack;
  for (int iy = 0; iy < ny_; ++iy)
    for (int ix = 0; ix < nx_; ++ix) {
      if (cell(ix, iy) != kUnset) continue;
      const std::int32_t id = label(origin_ + Vec2{(ix + 0.5) * cell_m_, (iy + 0.5) * cell_m_});
      cell(ix, iy) = id;
      stack.assign(1, {ix, iy});
      while (!stack.empty()) {
        const auto [x, y] = stack.back();
        stack.pop_back();
        for (const auto& [dx, dy] : {std::pair{1, 0}, {-1, 0}, {0, 1}, {0, -1}}) {
          const int u = x + dx, v = y + dy;
          if (u < 0 || v < 0 || u >= nx_ || v >= ny_ || cell(u, v) != kUnset) continue;
          cell(u, v) = id;
          stack.emplace_back(u, v);
        }
      }
    }
}

std::size_t RegionGrid::mixed() const {
  return static_cast<std::size_t>(std::count(cells_.begin(), cells_.end(), kMixed));
}

}  // namespace sectornav
