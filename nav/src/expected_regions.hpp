#pragma once
// The regions of constant depth a scan would show at a pose if the map were
// all there is (internal to nav/): the sector localizer compares a measured
// region's bearing with the bearing of the region the same feature gives
// here, not with the bare feature's. A region is cut by a nearer echo beside
// it, or runs into a neighbour at nearly its range (a wall and the corner at
// its end), and so is its expected twin: on a scanned building's short walls
// and dense corners such regions put the bare prediction 5-15 degrees off,
// and the heading with it (docs/localization.md, "Expected regions").

#include <Eigen/Dense>
#include <cstdint>
#include <vector>

#include "sectornav/core/sonar.hpp"
#include "sectornav/nav/scan_features.hpp"
#include "sectornav/robot/scan.hpp"
#include "sectornav/sectors/sector_map.hpp"

namespace sectornav::nav::detail {

/// A region of the expected scan and the features its readings heard.
struct ExpectedRegion {
  MeasuredFeature region;  ///< Bearings in the scan's odometry frame, as measured ones.
  /// Each feature heard and by how many of the region's readings, most first
  /// (ties: the lower id).
  std::vector<std::pair<std::uint32_t, int>> heard;
  /// How many of its readings heard feature f.
  int readings_of(std::uint32_t f) const;
};

/// The first echo a transducer at `origin` with beam axis `axis_rad` (world
/// frame) hears from `features` of `map`, by the acoustic model of docs/sim.md: a wall echoes along
/// the direction within the beam nearest its normal, if that is within the incidence limit and on
/// the wall; a concave corner in the beam echoes (a retroreflector) when it is no farther than the
/// echo resolution beyond the first wall echo. Occlusion is not modelled beyond that: the features
/// are those the sector at the pose can scan. Returns the range (or a negative value: no echo) and
/// sets `feature`.
double expected_echo(const std::vector<sectors::Feature>& all,
                     const std::vector<std::uint32_t>& features, const SonarDef& sonar, Vec2 origin,
                     double axis_rad, std::int64_t& feature);

/// The expected regions of `scan` (its readings' transducer positions and
/// beam axes, noiselessly) with the robot at world pose `pose` at the scan's
/// start, grouped by `rcd` as measured regions are.
std::vector<ExpectedRegion> expected_regions(const sectors::SectorMap& map,
                                             const std::vector<std::uint32_t>& features,
                                             const robot::Scan& scan, const Eigen::Vector3d& pose,
                                             const RcdDef& rcd);

}  // namespace sectornav::nav::detail
