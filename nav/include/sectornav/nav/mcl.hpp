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
///   expected features, against the regions of constant depth of the scan;
/// - `LikelihoodField`: AMCL's default model (Thrun, Burgard and Fox,
///   section 6.4): each reading's end point along its beam's axis is scored
///   by its distance to the nearest wall in a precomputed distance map, a
///   hit / random mixture; readings without an echo are left out, as AMCL
///   leaves out max-range readings.
/// Tracking refines a belief (`localize`); global localization
/// (`localize_global`) starts from particles spread uniformly over the free
/// space, as AMCL's global initialisation does, and follows a sequence of
/// scans and odometry moves.
/// Seeded, with low-variance resampling.

#include <cstdint>
#include <memory>
#include <vector>

#include "sectornav/core/map.hpp"
#include "sectornav/core/rng.hpp"
#include "sectornav/nav/belief.hpp"
#include "sectornav/nav/likelihood_field.hpp"
#include "sectornav/nav/localizer.hpp"
#include "sectornav/nav/sector_localizer.hpp"

namespace sectornav::nav {

struct MclDef {
  enum class Model { RayCast, Sectors, LikelihoodField };
  Model model = Model::RayCast;
  int particles = 1000;
  int beams = 60;    ///< Readings of the scan used by the ray-cast model.
  int fan_rays = 5;  ///< Rays per beam of the ray-cast model (across the sector map's sonar beam).
  double hit_sigma_m = 0.03;    ///< Range noise of the ray-cast model (plus 1 % of range).
  double random_weight = 0.2;   ///< Share of unexplained readings (unknown obstacles, ghosts).
  int iterations = 3;           ///< Measurement updates on the one scan (with roughening between).
  double field_sigma_m = 0.05;  ///< Likelihood field: spread of an end point about the wall.
  /// Global localization: the best cluster (particles within these of the
  /// heaviest) must hold this share of the weight to count as localized.
  double cluster_m = 0.25, cluster_rad = 0.26, cluster_share = 0.5;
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

/// Monte Carlo localization, with the perceptual model of its definition:
/// the methods "mcl" (sectors), "mcl-raycast" and "mcl-field".
class Mcl final : public Localizer {
 public:
  /// `map` (and its features) must outlive the filter, and `field` when
  /// given; the likelihood-field model without one builds its own from the
  /// sector map's walls (a precomputation best shared between filters).
  Mcl(const sectors::SectorMap& map, MclDef def = {}, const LikelihoodField* field = nullptr);

  /// Draws particles from the prior, weighs them by the scan and returns the
  /// particles' mean and covariance, of the kind `mcl_kind` gives.
  /// Deterministic: every call draws from a generator seeded with the
  /// definition's seed.
  Localization localize(const Belief& prior, const robot::Scan& scan) const override;

  /// Global localization from `scans` (at least one) with the odometry
  /// `steps` between them (one fewer): particles uniform over the free space
  /// of `free` (headings uniform), weighed by each scan, resampled, moved by
  /// each step through the odometry motion model. The result is the best
  /// cluster's mean and covariance; precise when the cluster holds
  /// `cluster_share` of the weight, failed otherwise.
  const char* name() const override;

  Localization localize_global(const Map& free, const std::vector<robot::Scan>& scans,
                               const std::vector<OdometryStep>& steps,
                               const MotionModelDef& motion) const;

  /// Expected first-echo range of a beam (ray-cast model), or a negative
  /// value when nothing echoes.
  double expected_range(Vec2 origin, double axis_rad) const;

 private:
  double weight_raycast(const Eigen::Vector3d& x, const robot::Scan& scan,
                        const std::vector<std::size_t>& beams) const;
  double weight_field(const Eigen::Vector3d& x, const robot::Scan& scan,
                      const std::vector<std::size_t>& beams) const;
  double weight(const Eigen::Vector3d& x, const robot::Scan& scan,
                const std::vector<std::size_t>& beams,
                const std::vector<MeasuredFeature>& measured) const;
  /// Weighs `x` by the scan and its regions `measured` (def_.iterations
  /// times, resampling and roughening by `rough` shrinking between); leaves
  /// normalised weights.
  void update(std::vector<Eigen::Vector3d>& x, std::vector<double>& w, const robot::Scan& scan,
              const std::vector<MeasuredFeature>& measured, Eigen::Matrix3d rough, Rng& rng) const;
  double weight_sectors(const Eigen::Vector3d& x, const std::vector<MeasuredFeature>& measured,
                        double odometry_heading) const;

  const sectors::SectorMap& map_;
  MclDef def_;
  std::unique_ptr<LikelihoodField> own_field_;
  const LikelihoodField* field_ = nullptr;
};

}  // namespace sectornav::nav
