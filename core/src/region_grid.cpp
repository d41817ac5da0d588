#include "sectornav/core/region_grid.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

namespace sectornav {

RegionGrid::RegionGrid(const Box2& bounds, double cell_m, std::size_t max_cells,
                       std::vector<Border> borders, const std::function<std::int32_t(Vec2)>& label)
    : borders_(std::move(borders)) {
  const double w = bounds.max.x - bounds.min.x, h = bounds.max.y - bounds.min.y;
  cell_m_ = std::max(cell_m, std::sqrt(w * h / static_cast<double>(max_cells)));
  origin_ = bounds.min - Vec2{cell_m_, cell_m_};
  nx_ = static_cast<int>(std::ceil(w / cell_m_)) + 2;
  ny_ = static_cast<int>(std::ceil(h / cell_m_)) + 2;
  constexpr std::int32_t kUnset = kMixed + 1;
  const std::size_t count = static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_);
  cells_.assign(count, kUnset);
  const auto index = [&](int ix, int iy) {
    return static_cast<std::size_t>(iy) * static_cast<std::size_t>(nx_) +
           static_cast<std::size_t>(ix);
  };
  // Every cell whose closed box meets a border widened by kEps: row by row,
  // the border's x-range within the row.
  constexpr double kEps = 1e-7;
  const auto for_cells = [&](const Border& border, const auto& visit) {
    const Vec2 a = border.a, b = border.b;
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
      for (int ix = c0; ix <= c1; ++ix) visit(index(ix, iy));
    }
  };
  // The cells' borders (CSR): counted, summed to each cell's end, then
  // listed from the last border down, each cell's end moving to its begin.
  cell_begin_.assign(count + 1, 0);
  for (const Border& border : borders_)
    for_cells(border, [&](std::size_t c) {
      cells_[c] = kMixed;
      ++cell_begin_[c];
    });
  for (std::size_t c = 1; c <= count; ++c) cell_begin_[c] += cell_begin_[c - 1];
  cell_borders_.resize(cell_begin_[count]);
  for (std::size_t k = borders_.size(); k-- > 0;)
    for_cells(borders_[k], [&](std::size_t c) {
      cell_borders_[--cell_begin_[c]] = static_cast<std::uint32_t>(k);
    });
  const auto cell = [&](int ix, int iy) -> std::int32_t& { return cells_[index(ix, iy)]; };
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

namespace {

// The point of a border nearest p: its squared distance, and whether it
// lies within kNearBorder_m of an end (1 at a, 2 at b; 0 elsewhere).
struct Foot {
  double d2;
  int end;
};
Foot foot(Vec2 p, const RegionGrid::Border& s) {
  constexpr double k2 = RegionGrid::kNearBorder_m * RegionGrid::kNearBorder_m;
  const Vec2 d = s.b - s.a;
  const double len2 = dot(d, d);
  if (len2 == 0.0) return {dot(p - s.a, p - s.a), 1};  // no way along it: locate() yields
  const double along = dot(p - s.a, d);                // |d| times the foot's distance from a
  const double rest = len2 - along;                    // |d| times its distance from b
  if (along < 0.0 || along * along < k2 * len2) return {dot(p - s.a, p - s.a), 1};
  if (rest < 0.0 || rest * rest < k2 * len2) return {dot(p - s.b, p - s.b), 2};
  const Vec2 q = s.a + d * (along / len2);
  return {dot(p - q, p - q), 0};
}

}  // namespace

std::int32_t RegionGrid::locate(Vec2 p) const {
  const double fx = (p.x - origin_.x) / cell_m_, fy = (p.y - origin_.y) / cell_m_;
  if (!(fx >= 0.0 && fy >= 0.0 && fx < nx_ && fy < ny_)) return kMixed;
  const std::size_t c =
      static_cast<std::size_t>(static_cast<int>(fy)) * static_cast<std::size_t>(nx_) +
      static_cast<std::size_t>(static_cast<int>(fx));
  if (cells_[c] != kMixed) return cells_[c];
  // The region of p reaches its nearest border: the side of that border
  // where p lies, or at its end, the wedge between the borders that meet
  // there where p lies. The nearest border of p's cell bounds the search:
  // a border as near meets a cell of the box that far about p.
  double near2 = std::numeric_limits<double>::infinity();
  for (std::uint32_t i = cell_begin_[c]; i < cell_begin_[c + 1]; ++i)
    near2 = std::min(near2, foot(p, borders_[cell_borders_[i]]).d2);
  const double reach = std::sqrt(near2) + 2.0 * kNearBorder_m;
  const int x0 = std::max(0, static_cast<int>(std::floor((p.x - reach - origin_.x) / cell_m_)));
  const int x1 =
      std::min(nx_ - 1, static_cast<int>(std::floor((p.x + reach - origin_.x) / cell_m_)));
  const int y0 = std::max(0, static_cast<int>(std::floor((p.y - reach - origin_.y) / cell_m_)));
  const int y1 =
      std::min(ny_ - 1, static_cast<int>(std::floor((p.y + reach - origin_.y) / cell_m_)));
  const auto each = [&](const auto& visit) {
    for (int iy = y0; iy <= y1; ++iy)
      for (int ix = x0; ix <= x1; ++ix) {
        const std::size_t k = static_cast<std::size_t>(iy) * static_cast<std::size_t>(nx_) +
                              static_cast<std::size_t>(ix);
        for (std::uint32_t i = cell_begin_[k]; i < cell_begin_[k + 1]; ++i) visit(cell_borders_[i]);
      }
  };
  double best2 = near2;
  each([&](std::uint32_t k) { best2 = std::min(best2, foot(p, borders_[k]).d2); });
  const double best = std::sqrt(best2);
  if (best < kNearBorder_m) return kMixed;
  // The borders within a tie of the nearest, each once.
  const double tie2 = (best + kNearBorder_m) * (best + kNearBorder_m);
  std::array<std::uint32_t, 16> near;
  std::size_t n = 0;
  bool full = false;
  each([&](std::uint32_t k) {
    if (full || foot(p, borders_[k]).d2 > tie2) return;
    if (std::find(near.begin(), near.begin() + static_cast<long>(n), k) !=
        near.begin() + static_cast<long>(n))
      return;
    if (n == near.size()) {
      full = true;
      return;
    }
    near[n++] = k;
  });
  if (full) return kMixed;
  if (n == 1 && foot(p, borders_[near[0]]).end == 0) {
    const Border& s = borders_[near[0]];
    return cross(s.b - s.a, p - s.a) > 0.0 ? s.left : s.right;
  }
  // A vertex: every border within the tie must end there (all that end
  // there are within it), and the wedge's sides be told apart.
  const Border* at_end = nullptr;
  Vec2 v;
  for (std::size_t i = 0; i < n && !at_end; ++i)
    if (const Foot f = foot(p, borders_[near[i]]); f.end != 0) {
      at_end = &borders_[near[i]];
      v = f.end == 1 ? at_end->a : at_end->b;
    }
  if (!at_end || best < kNearVertex_m) return kMixed;
  const Vec2 t = p - v;
  // Counter-clockwise from each border's way out of v to p: the least turn
  // is the border just clockwise of p, whose left side p lies on.
  double least = std::numeric_limits<double>::infinity(), second = least;
  std::int32_t out = kMixed;
  for (std::size_t i = 0; i < n; ++i) {
    const Border& s = borders_[near[i]];
    const bool from_a = s.a == v;
    if (!from_a && !(s.b == v)) return kMixed;
    const Vec2 u = from_a ? s.b - s.a : s.a - s.b;
    if (u.x == 0.0 && u.y == 0.0) return kMixed;
    double turn = std::atan2(cross(u, t), dot(u, t));
    if (turn < 0.0) turn += 2.0 * std::numbers::pi;
    if (turn < least) {
      second = least;
      least = turn;
      out = from_a ? s.left : s.right;
    } else {
      second = std::min(second, turn);
    }
  }
  constexpr double kApart_rad = 1e-6;  // far above the sides' rounding at kNearVertex_m
  if (second - least < kApart_rad || least < kApart_rad ||
      least > 2.0 * std::numbers::pi - kApart_rad)
    return kMixed;
  return out;
}

std::size_t RegionGrid::mixed() const {
  return static_cast<std::size_t>(std::count(cells_.begin(), cells_.end(), kMixed));
}

}  // namespace sectornav
