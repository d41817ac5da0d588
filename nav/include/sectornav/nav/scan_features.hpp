#pragma once
/// \file
/// Features from a real scan: regions of constant depth (Leonard and
/// Durrant-Whyte). A sonar hears a wall or a corner over a spread of bearings
/// at nearly the same range, so consecutive readings (in bearing order) of
/// nearly constant range form one region, which is one measured feature:
/// its range, its bearing interval and the bearing of its centre. Groups too
/// short to be a feature, and isolated readings, are rejected.

#include <vector>

#include "sectornav/robot/scan.hpp"

namespace sectornav::nav {

/// Grouping settings.
struct RcdDef {
  double range_tolerance_m = 0.03;         ///< Neighbours closer than this in range group...
  double range_tolerance_fraction = 0.07;  ///< ...or than this fraction of the range.
  double max_gap_rad = 0.15;               ///< A bearing gap wider than this splits a region.
  int min_readings = 3;                    ///< Fewer readings are no feature.
  double min_width_rad = 0.08;             ///< A narrower region is no feature.
  /// A region's ranges all lie within the tolerance of its nearest one, so a
  /// wall seen obliquely (its range creeping from reading to reading, as a
  /// narrow beam or a ray model gives it) does not chain into one region.
  bool constant_depth = true;
};

/// One region of constant depth.
struct MeasuredFeature {
  double range_m = 0.0;           ///< Median range, from the scan centre.
  double bearing_from_rad = 0.0;  ///< Bearing interval, counter-clockwise from...
  double bearing_to_rad = 0.0;    ///< ...to (odometry frame of the scan).
  double bearing_rad = 0.0;       ///< Bearing of the centre of the interval.
  int readings = 0;
  /// How far ahead of the scan's centre, along the centre bearing, the
  /// region's transducers stood (the median over its readings; 0.1-0.15 m
  /// on the AmigoBot): the sonar's range counts from there, so a feature up
  /// to max_range + this from the centre is heard.
  double origin_along_m = 0.0;
  double width_rad() const;
};

/// Regions of constant depth of a scan. Readings are taken in bearing order;
/// each continues the region whose last reading is within `max_gap_rad` in
/// bearing and nearest in range (within the tolerance), so that regions at
/// different ranges may overlap in bearing (the transducers of one stop look
/// along the same bearing from different places, and one may hear a near
/// wall where another hears a far corner). Readings without echo are skipped;
/// a bearing gap wider than `max_gap_rad` ends a region. Ranges are taken
/// from the scan's centre (its start position): while grouping, by adding
/// each transducer's offset along its beam; for the region's range (the
/// median), along the region's centre bearing, the direction from which a
/// wall's or a corner's echo returns.
std::vector<MeasuredFeature> extract_features(const robot::Scan& scan, const RcdDef& def = {});
/// The same, and with `members` the readings of each region (indices into
/// scan.readings, in bearing order), region by region.
std::vector<MeasuredFeature> extract_features(const robot::Scan& scan, const RcdDef& def,
                                              std::vector<std::vector<std::size_t>>* members);

}  // namespace sectornav::nav
