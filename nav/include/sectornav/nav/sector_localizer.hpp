#pragma once
/// \file
/// The paper's localizer (section III-B, Fig. 7 to 9). From the prior belief
/// and one scan:
///
/// 1. S = the sectors that meet the prior's k-sigma ellipse.
/// 2. For each sector, the expected feature boundary (FB) of each of its
///    features: the range interval over the part of the sector inside the
///    ellipse, and the bearing interval widened by the heading uncertainty.
/// 3. Each measured feature (region of constant depth) that falls in an FB is
///    matched to that feature (the FB whose prediction from the prior is
///    nearest, if several).
/// 4. Matches that constrain position in two independent directions (two
///    non-parallel walls, a wall and a corner, two corners): precise
///    localization by Gauss-Newton least squares on x, y and heading (walls
///    as line distances, corners as point distances, bearings for the
///    heading), covariance from the Jacobian, and a chi-square residual test
///    that drops the worst match until the rest agree.
/// 5. One match: relaxed localization — the ellipse is cut by the feature's
///    strip (wall) or annulus (corner) and replaced by an ellipse enclosing
///    the intersection (Fig. 8 and 9); the heading is updated from the
///    bearing.
/// 6. Every sector gives a hypothesis; they are ranked precise before relaxed,
///    then by residual and agreement with the prior. Measured features that
///    match nothing (an unknown obstacle, a ghost) are left out.

#include <string>
#include <vector>

#include "sectornav/core/sonar.hpp"
#include "sectornav/nav/belief.hpp"
#include "sectornav/nav/localizer.hpp"
#include "sectornav/nav/scan_features.hpp"
#include "sectornav/sectors/sector_map.hpp"

namespace sectornav::nav {

/// The localizer (the sector localizer, its EKF and the global localizer
/// built on it): the scenario's `localizer.sigma_k` is `k`, the size of the
/// uncertainty region that the navigator and the subgoals use too; the other
/// fields are the sonar-feature noise model, not in the file.
struct LocalizerDef {
  /// The navigator's tracking method (localizer_names(); the scenario's
  /// `localizer.method`); global localization always uses the sectors.
  std::string method = "sectors";
  double k = 3.0;                      ///< Size of the uncertainty region, sigmas.
  double range_sigma_m = 0.02;         ///< Range noise of a measured feature, constant part...
  double range_sigma_fraction = 0.01;  ///< ...and per metre of range.
  /// Centre-bearing noise of a wall's region of constant depth: symmetric
  /// about the normal, it gives the heading to about a degree.
  double bearing_sigma_rad = 0.03;
  /// The same for a corner: its region is often cut on one side by the
  /// nearer echo of an adjoining wall, so its centre is a poor bearing.
  double corner_bearing_sigma_rad = 0.15;
  /// A wall's region narrower than this share of a whole wall's (2 (beam
  /// half-angle + max incidence): 60 degrees with the paper's sonar) was cut
  /// on a side, and its centre bearing has the corner's noise. 0 (none) for
  /// tracking; the global localizer refines with its own share
  /// (GlobalLocalizerDef::cut_region_share, docs/localization.md).
  double cut_region_share = 0.0;
  double chi2_quantile = 0.99;     ///< Residual test: reject above this chi-square quantile.
  double min_independence = 0.35;  ///< |sin| of the angle between two constraint directions.
  /// Precise localization compares a region's bearing with that of the
  /// region its feature gives in the scan expected at the estimate (the
  /// scan's own transducer positions, the map's features only), where the
  /// scan is known: a region cut by a nearer echo or run into a neighbour's
  /// is expected so too (docs/localization.md, "Expected regions"). Off
  /// for tracking, where it costs four times the localization; the global
  /// localizer turns it on for the hypotheses it fixes again.
  bool expected_regions = false;
  /// The expected region of a match's feature is its twin when its centre
  /// is this near the measured region's.
  double expected_region_gap_rad = 0.35;
  /// A measured region's edge is its twin's where they are this near; its
  /// bearing then has this noise when the other edge is not.
  double expected_edge_rad = 0.07;
  double expected_edge_sigma_rad = 0.05;
  /// The edges are taken by the turn most of them agree on, not by their
  /// agreement with the twins at the estimate: at an estimate whose heading
  /// is off, every uncut edge is off its twin's by that error and the cut
  /// ones by more. The shift that most edges lie within expected_edge_rad
  /// of (0 unless another gathers more) says which edges to take. Mends a
  /// heading several degrees off; used only to settle global localization's
  /// best pose (GlobalLocalizer::settle, docs/localization.md).
  bool expected_edge_consensus = false;
  RcdDef rcd;  ///< How regions of constant depth are grouped.
};

/// The paper's localizer (method "sectors"): hypotheses from the sectors
/// whose features explain the scan, tested by their residuals.
class SectorLocalizer final : public Localizer {
 public:
  /// `map` must outlive the localizer.
  SectorLocalizer(const sectors::SectorMap& map, LocalizerDef def = {});

  /// Localizes from a scan taken where `prior` was the belief about the
  /// robot at the scan's start. Bearings of the scan are in its odometry
  /// frame; `prior` is in the world frame.
  Localization localize(const Belief& prior, const robot::Scan& scan) const override;
  const char* name() const override { return "sectors"; }
  /// The same from already extracted features; `odometry_heading_rad` is the
  /// odometry heading at the scan's start (bearings are relative to it);
  /// `scan`, when given, is the scan they came from (for the expected
  /// regions, LocalizerDef::expected_regions).
  Localization localize(const Belief& prior, const std::vector<MeasuredFeature>& measured,
                        double odometry_heading_rad, const robot::Scan* scan = nullptr) const;

  const LocalizerDef& def() const { return def_; }
  const sectors::SectorMap& map() const { return map_; }

 private:
  const sectors::SectorMap& map_;
  LocalizerDef def_;
};

/// The point of feature f that a sonar at p ranges: the wall point nearest to
/// p (its perpendicular foot when that lies on the wall; then *on_line is
/// true), or the corner's vertex.
Vec2 echo_point(const sectors::Feature& f, Vec2 p, bool* on_line = nullptr);

/// The smallest member of the family E(l) = {x : (x-c)^T A (x-c) +
/// l (n.x - d)^2 / w^2 <= 1 + l}, l >= 0, that encloses the intersection of
/// the ellipse (x-c)^T A (x-c) <= 1 and the slab |n.x - d| <= w. Returns the
/// enclosing ellipse as centre and shape matrix (x-c')^T A' (x-c') <= 1.
void enclose_slab_cut(const Eigen::Vector2d& c, const Eigen::Matrix2d& a, const Eigen::Vector2d& n,
                      double d, double w, Eigen::Vector2d& c_out, Eigen::Matrix2d& a_out);

}  // namespace sectornav::nav
