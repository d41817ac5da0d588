#pragma once
/// \file
/// Monte Carlo localization, the baseline beside the sector localizer: a
/// particle filter with the same odometry motion model and a sonar model that
/// knows the incidence limit and the range limits, with two perceptual
/// models:
/// - `RayCast`: per particle and beam, the expected first echo by casting a
///   fan of rays against the map (an echo where a ray meets a wall within
///   max_incidence, or a concave corner in the beam), compared with the
///   reading in a hit / random / no-echo mixture;
/// - `Sectors`: the paper's fast model (section III-B, "the probability can
///   be obtained quickly"): the particle's precomputed sector and its
///   expected features, against the regions of constant depth of the scan.
/// Seeded, with low-variance resampling.

#include <cstdint>
#include <vector>

#include "sectornav/core/rng.hpp"
#include "sectornav/nav/belief.hpp"
#include "sectornav/nav/sector_localizer.hpp"

namespace sectornav::nav {

struct MclDef {
  enum class Model { RayCast, Sectors };
  Model model = Model::RayCast;
  int particles = 1000;
  int beams = 60;    ///< Readings of the scan used by the ray-cast model.
  int fan_rays = 5;  ///< Rays per beam of the ray-cast model.
  double beam_half_angle_rad = 15.0 * 3.14159265358979323846 / 180.0;
  double hit_sigma_m = 0.03;   ///< Range noise of the ray-cast model (plus 1 % of range).
  double random_weight = 0.2;  ///< Share of unexplained readings (unknown obstacles, ghosts).
  int iterations = 3;          ///< Measurement updates on the one scan (with roughening between).
  std::uint64_t seed = 1;
};

/// The variance ratio below which a direction counts as fixed by the scan:
/// the standard deviation halved.
inline constexpr double kMclFixedVarianceRatio = 0.25;

/// The kind of a particle filter's result, defined to mean what it means for
/// the sector localizer: precise when the scan fixed the position in every
/// direction (as two independent matches do), relaxed when in one direction
/// only (as one wall, or two parallel walls, do), failed when in none. A
/// direction is fixed when the posterior's position standard deviation along
/// it is at most half the prior's (`kMclFixedVarianceRatio` of the variance).
LocalizationKind mcl_kind(const Eigen::Matrix3d& prior, const Eigen::Matrix3d& posterior);

class Mcl {
 public:
  /// `map` (and its features) must outlive the filter.
  Mcl(const sectors::SectorMap& map, MclDef def = {});

  /// Draws particles from the prior, weighs them by the scan and returns the
  /// particles' mean and covariance, of the kind `mcl_kind` gives.
  /// Deterministic for a seed.
  Localization localize(const Belief& prior, const robot::Scan& scan);

  /// Expected first-echo range of a beam (ray-cast model), or a negative
  /// value when nothing echoes.
  double expected_range(Vec2 origin, double axis_rad) const;

 private:
  double weight_raycast(const Eigen::Vector3d& x, const robot::Scan& scan,
                        const std::vector<std::size_t>& beams) const;
  double weight_sectors(const Eigen::Vector3d& x, const std::vector<MeasuredFeature>& measured,
                        double odometry_heading) const;

  const sectors::SectorMap& map_;
  MclDef def_;
  Rng rng_;
};

}  // namespace sectornav::nav
