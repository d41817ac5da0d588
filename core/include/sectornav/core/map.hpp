#pragma once
/// \file
/// The polygonal map a robot knows: one boundary polygon and obstacle
/// polygons strictly inside it (DESIGN.md, "Definitions"). Free space is the
/// inside of the boundary minus the obstacles.

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "sectornav/core/geometry.hpp"
#include "sectornav/core/region_grid.hpp"

namespace sectornav {

/// What is wrong with a candidate map, located by polygon and vertex so that a
/// reader can point at the offending input.
struct MapProblem {
  int polygon = -1;  ///< -1: the boundary; k >= 0: obstacle k.
  int vertex = -1;   ///< Vertex index inside that polygon, -1 for the whole polygon.
  std::string message;
};

/// Checks one ring on its own: at least 3 vertices, no repeated vertex, no
/// three consecutive collinear vertices, non-zero area, no self-intersection.
/// `tolerance_m` is the distance under which points count as coincident.
std::optional<MapProblem> check_ring(const Ring& ring, double tolerance_m);

/// Checks a whole map: every ring, obstacles strictly inside the boundary,
/// touching neither it nor each other.
std::optional<MapProblem> check_map(const Ring& boundary, const std::vector<Ring>& obstacles);

/// A valid map. Rings are stored with free space on their left: the boundary
/// counter-clockwise, the obstacles clockwise, whatever the input orientation.
class Map {
 public:
  Map() = default;
  /// Builds a map; throws std::invalid_argument with check_map()'s message if
  /// the input is not a valid map.
  Map(Ring boundary, std::vector<Ring> obstacles);

  const Ring& boundary() const { return rings_.front(); }
  std::size_t obstacle_count() const { return rings_.size() - 1; }
  const Ring& obstacle(std::size_t k) const { return rings_[k + 1]; }
  /// All rings, boundary first, each with free space on the left of every edge.
  const std::vector<Ring>& rings() const { return rings_; }
  /// Every edge of every ring as a segment, in the rings' order.
  const std::vector<std::pair<Vec2, Vec2>>& walls() const { return walls_; }

  /// True when p lies in the open free space (not on a wall).
  bool in_free_space(Vec2 p) const;
  /// True when p lies in free space or on its boundary (within 1e-12 m).
  bool in_closed_free_space(Vec2 p) const;
  /// Distance from p to the nearest wall, metres.
  double clearance(Vec2 p) const;
  /// Area of free space, square metres.
  double free_area() const;
  Box2 bounds() const { return bounding_box(rings_.front()); }

 private:
  /// A uniform grid of the walls for clearance(), built for maps of more
  /// than kIndexFrom walls (a scanned building's thousands): the nearest
  /// wall is searched ring of cells by ring of cells, with the same
  /// distances as the linear scan, so the result is the same double.
  struct WallGrid {
    static constexpr std::size_t kIndexFrom = 128;
    Vec2 origin;
    double cell_m = 0.0;
    int width = 0, height = 0;
    std::vector<std::uint32_t> cell_begin;  ///< CSR: walls of cell c are [begin[c], begin[c+1]).
    std::vector<std::uint32_t> cell_walls;
    bool empty() const { return width == 0; }
    void build(const Box2& bounds, const std::vector<std::pair<Vec2, Vec2>>& walls);
    /// The clearance of p, or a negative value when p lies outside the grid.
    double nearest(Vec2 p, const std::vector<std::pair<Vec2, Vec2>>& walls) const;
  };
  std::vector<Ring> rings_{Ring{}};
  std::vector<std::pair<Vec2, Vec2>> walls_;
  WallGrid grid_;
  /// The open free space on a grid (RegionGrid, 1 inside, 0 outside): the
  /// same answer as the rings' test for points of cells no wall meets.
  RegionGrid free_;
  /// in_free_space() by the rings alone.
  bool in_free_space_exact(Vec2 p) const;
};

}  // namespace sectornav
