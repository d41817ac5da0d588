#pragma once
/// \file
/// Scannable sectors (DESIGN.md, "Definitions"; the paper's sections II and
/// III-A): the visibility polygon of every feature under the sonar limits, their
/// overlay into maximal regions of constant feature set, and the queries the
/// localizer needs. Geometry is computed with CGAL's exact kernel behind this
/// header; everything here is plain doubles in metres and radians.

#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "sectornav/core/geometry.hpp"
#include "sectornav/core/map.hpp"
#include "sectornav/core/sonar.hpp"
#include "sectornav/sectors/line_of_sight.hpp"

namespace sectornav::sectors {

/// How to build the sectors.
struct SectorMapDef {
  /// Sweep: one aggregated arrangement of all visibility-polygon edges, faces
  /// labelled by a walk from the unbounded face (the default, fast).
  /// BooleanFig4: the paper's Fig. 2/Fig. 4 procedure of repeated Boolean
  /// operations on generalized polygons (the reference; quadratic).
  enum class Overlay { Sweep, BooleanFig4 };
  Overlay overlay = Overlay::Sweep;
  /// Largest distance between an arc and its polyline, as a fraction of max_range.
  double chord_error_fraction = 0.001;
};

/// The region from which one feature is scannable: zero or more components,
/// each a polygon with holes.
struct VisibilityRegion {
  std::uint32_t feature = 0;
  std::vector<PolygonWithHoles> components;
  double area_m2 = 0.0;
};

/// A maximal connected region of free space with a constant set of scannable features.
struct Sector {
  std::uint32_t id = 0;
  std::vector<std::uint32_t> features;  ///< Sorted feature ids.
  double area_m2 = 0.0;
  PolygonWithHoles polygon;
  Box2 bounds;
  std::size_t visibility_number() const { return features.size(); }
};

/// A closed interval [lo, hi].
struct Interval {
  double lo = 0.0;
  double hi = 0.0;
  bool contains(double v) const { return v >= lo && v <= hi; }
};

/// An interval of directions: counter-clockwise from start_rad over width_rad
/// (width 2*pi: every direction).
struct AngleInterval {
  double start_rad = 0.0;
  double width_rad = 0.0;
  bool contains(double angle_rad) const;
};

/// What a robot standing anywhere in a sector can expect of one of its
/// features (the paper's "expected feature boundary", Fig. 7/8): the ranges
/// and the world-frame bearings at which the sonar hears it.
struct ExpectedFeature {
  std::uint32_t feature = 0;
  /// Wall: distance to the wall's line (a perpendicular echo), widened to
  /// distance / cos(max_incidence) for oblique echoes, within the sonar
  /// limits. Corner: distance to the vertex.
  Interval range_m;
  /// Wall: the direction of -normal +- max_incidence. Corner: the directions
  /// from points of the sector to the vertex.
  AngleInterval bearing_rad;
};

/// Time spent in each stage of SectorMap::build, seconds of wall time.
struct SectorMapTimings {
  double visibility_s = 0.0;
  double overlay_s = 0.0;
  double locator_s = 0.0;
  double total_s() const { return visibility_s + overlay_s + locator_s; }
};

/// The features, visibility regions and sectors of a map, with queries.
/// Move-only; it owns an exact point-location structure.
///
/// Threads: the exact kernel inside is built without CGAL's thread-safe lazy
/// evaluation (it cost a sixth of the run time). Build and query SectorMaps
/// from one thread at a time; separate processes are fine.
class SectorMap {
 public:
  static SectorMap build(const Map& map, const SonarDef& sonar, const SectorMapDef& def = {});
  SectorMap(SectorMap&&) noexcept;
  SectorMap& operator=(SectorMap&&) noexcept;
  SectorMap(const SectorMap&) = delete;
  SectorMap& operator=(const SectorMap&) = delete;
  ~SectorMap();

  const std::vector<Feature>& features() const { return features_; }
  const std::vector<VisibilityRegion>& visibility() const { return visibility_; }
  const std::vector<Sector>& sectors() const { return sectors_; }
  const SonarDef& sonar() const { return sonar_; }
  const SectorMapTimings& timings() const { return timings_; }

  /// The sector containing p, or nullopt outside free space. O(log n) with the
  /// Sweep overlay (landmark point location). A point on a sector border may
  /// be reported in either neighbour.
  std::optional<std::uint32_t> locate(Vec2 p) const;
  /// Ids of the sectors whose closure meets the ellipse.
  std::vector<std::uint32_t> sectors_in(const Ellipse& ellipse) const;
  /// The features scannable from the sector.
  const std::vector<std::uint32_t>& features_of(std::uint32_t sector) const {
    return sectors_.at(sector).features;
  }
  /// Ranges and bearings of a feature of the sector, over all points of the
  /// sector (or of `within`, a polygon inside it, when given).
  ExpectedFeature expected(std::uint32_t sector, std::uint32_t feature,
                           const Ring* within = nullptr) const;

  /// Largest visibility number over all sectors.
  std::size_t max_visibility_number() const;
  /// histogram[k] = number of sectors with visibility number k.
  std::vector<std::size_t> visibility_histogram() const;

  struct Locator;  ///< Opaque exact point location (defined with CGAL).

 private:
  SectorMap() = default;
  std::vector<Feature> features_;
  std::vector<VisibilityRegion> visibility_;
  std::vector<Sector> sectors_;
  SonarDef sonar_;
  SectorMapTimings timings_;
  std::unique_ptr<Locator> locator_;
  /// The sectors by the cells of a grid over the map that their bounds
  /// meet, ascending: sectors_in's candidates.
  struct Buckets {
    Vec2 origin;
    double cell_m = 0.0;
    int nx = 0, ny = 0;
    std::vector<std::vector<std::uint32_t>> ids;
    /// The cells of the grid that the box `b` meets (clamped to the grid).
    void cells(const Box2& b, int& x0, int& x1, int& y0, int& y1) const;
  } buckets_;
  void index_sectors(const Box2& bounds);
};

/// The overlay alone: scannable sectors of free space from any set of
/// regions, region i standing for feature i (outer boundaries and holes in
/// either orientation). SectorMap::build uses the same code on visibility
/// regions; this entry point serves other sensors' regions and tests.
std::vector<Sector> overlay_regions(const Map& map,
                                    const std::vector<std::vector<PolygonWithHoles>>& regions,
                                    SectorMapDef::Overlay method = SectorMapDef::Overlay::Sweep);

}  // namespace sectornav::sectors
