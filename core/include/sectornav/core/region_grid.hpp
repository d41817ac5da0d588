#pragma once
/// \file
/// A uniform grid that answers "which region holds p" for most points
/// without the exact test: the cells that no segment of a set meets are
/// labelled by the region that holds them. Each 4-connected run of such
/// cells lies in one connected piece of the plane less the segments, so one
/// exact answer, at the centre of the run's first cell, labels the run.
/// A cell that a segment meets (widened by 1e-7 m, far more than the
/// rounding of the segments' end points) keeps the segments that meet it,
/// each a border with the labels of its two sides: a point there takes the
/// side of its nearest border where it lies (or the wedge, at the nearest
/// border's end, between the borders that meet there), and only points
/// where floating point cannot tell are left to the exact test.
/// Used by Map::in_free_space and the sectors' point location.
#include <cstdint>
#include <functional>
#include <limits>
#include <utility>
#include <vector>

#include "sectornav/core/geometry.hpp"

namespace sectornav {

class RegionGrid {
 public:
  /// The label of a cell a segment meets (and of points outside the grid).
  static constexpr std::int32_t kMixed = std::numeric_limits<std::int32_t>::min();

  /// A segment between two regions: `left` holds the points just to the
  /// left of the way from a to b, `right` those just to its right.
  struct Border {
    Vec2 a, b;
    std::int32_t left, right;
  };
  /// How near a border (or a tie between two) the borders' answer yields to
  /// the exact test, metres; and how near the vertex where the nearest
  /// borders meet, where the wedge's sides turn with its rounding.
  static constexpr double kNearBorder_m = 1e-9;
  static constexpr double kNearVertex_m = 1e-6;

  RegionGrid() = default;
  /// A grid of `cell_m` cells (coarser when `bounds` would need more than
  /// `max_cells`) over `bounds`, plus a cell all round; `label(p)` is the
  /// exact answer for a point that no border passes through (greater than
  /// kMixed + 1, which marks a cell not yet labelled). The borders' labels
  /// must be label()'s answers on their sides.
  RegionGrid(const Box2& bounds, double cell_m, std::size_t max_cells, std::vector<Border> borders,
             const std::function<std::int32_t(Vec2)>& label);

  /// The label of the cell that holds p, or kMixed.
  std::int32_t at(Vec2 p) const {
    const double fx = (p.x - origin_.x) / cell_m_, fy = (p.y - origin_.y) / cell_m_;
    if (!(fx >= 0.0 && fy >= 0.0 && fx < nx_ && fy < ny_)) return kMixed;
    return cells_[static_cast<std::size_t>(static_cast<int>(fy)) * static_cast<std::size_t>(nx_) +
                  static_cast<std::size_t>(static_cast<int>(fx))];
  }
  /// The label of the region that holds p: the cell's, or in a cell that
  /// borders meet, the borders' answer. kMixed where that answer is not
  /// certain: within kNearBorder_m of a border or of a tie between the
  /// nearest borders, within kNearVertex_m of the vertex where they meet,
  /// and outside the grid.
  std::int32_t locate(Vec2 p) const;
  bool empty() const { return cells_.empty(); }
  double cell_m() const { return cell_m_; }
  /// Cells a segment meets, of all (for records and tests).
  std::size_t mixed() const;
  std::size_t size() const { return cells_.size(); }

 private:
  Vec2 origin_;
  double cell_m_ = 1.0;
  int nx_ = 0, ny_ = 0;
  std::vector<std::int32_t> cells_;
  std::vector<Border> borders_;
  std::vector<std::uint32_t> cell_begin_;    ///< CSR: the borders of cell c are
  std::vector<std::uint32_t> cell_borders_;  ///< [begin[c], begin[c + 1]).
};

}  // namespace sectornav
