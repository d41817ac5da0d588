#pragma once
/// \file
/// The likelihood field of a map (Thrun, Burgard and Fox, "Probabilistic
/// Robotics", section 6.4; AMCL's default laser model): a grid that holds,
/// for each cell centre, the distance to the nearest wall, capped at
/// `max_distance_m` (beyond it a reading's end point is as unlikely as
/// anywhere). A reading's end point is then scored by one look-up instead of
/// a ray cast.

#include <cstddef>
#include <vector>

#include "sectornav/core/features.hpp"
#include "sectornav/core/geometry.hpp"
#include "sectornav/core/map.hpp"

namespace sectornav::nav {

class LikelihoodField {
 public:
  /// The field of `map`'s walls over its bounding box grown by `margin_m`
  /// (end points outside it count as `max_distance_m` away), cells of
  /// `resolution_m`. Exact: each cell holds the Euclidean distance from its
  /// centre to the nearest wall segment (when below the cap).
  LikelihoodField(const Map& map, double resolution_m = 0.02, double max_distance_m = 0.5,
                  double margin_m = 1.0);
  /// The same from the walls among `features` (a sector map's).
  LikelihoodField(const std::vector<Feature>& features, double resolution_m = 0.02,
                  double max_distance_m = 0.5, double margin_m = 1.0);

  /// The distance from `p` to the nearest wall as the field holds it: that
  /// of the centre of the cell holding p (at most resolution/sqrt(2) off),
  /// capped at max_distance_m.
  double distance(Vec2 p) const {
    const std::ptrdiff_t i = cell_of(p);
    return i < 0 ? max_distance_ : cells_[static_cast<std::size_t>(i)];
  }
  /// Whether `p` lies on the field's grid (elsewhere distance() answers
  /// the cap).
  bool covers(Vec2 p) const { return cell_of(p) >= 0; }
  double max_distance_m() const { return max_distance_; }
  double resolution_m() const { return resolution_; }
  int width() const { return width_; }
  int height() const { return height_; }

 private:
  /// The index of the cell holding `p`; -1 off the grid.
  std::ptrdiff_t cell_of(Vec2 p) const {
    const double fx = (p.x - origin_.x) / resolution_, fy = (p.y - origin_.y) / resolution_;
    if (!(fx >= 0.0 && fy >= 0.0 && fx < width_ && fy < height_)) return -1;
    return static_cast<std::ptrdiff_t>(static_cast<std::size_t>(fy) * width_ +
                                       static_cast<std::size_t>(fx));
  }
  Vec2 origin_;
  double resolution_, max_distance_;
  int width_ = 0, height_ = 0;
  std::vector<float> cells_;
};

}  // namespace sectornav::nav
