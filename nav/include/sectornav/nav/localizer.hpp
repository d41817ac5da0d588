#pragma once
/// \file
/// The localizer interface (as OMPL's planners: one abstract class, made by
/// name): `localize(prior, scan)` turns the belief before a scan into the
/// belief after it. Implementations, each in its own file: the sector
/// localizer ("sectors", sector_localizer.hpp), its EKF ("ekf",
/// ekf_localizer.hpp) and Monte Carlo localization with the sectors',
/// ray-casting's or the likelihood field's perceptual model ("mcl",
/// "mcl-raycast", "mcl-field", mcl.hpp). The command line, eval-localize and
/// the navigator make them through make_localizer().

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "sectornav/nav/belief.hpp"
#include "sectornav/nav/scan_features.hpp"
#include "sectornav/robot/scan.hpp"
#include "sectornav/sectors/sector_map.hpp"

namespace sectornav::nav {

enum class LocalizationKind { Precise, Relaxed, Failed };
const char* kind_name(LocalizationKind k);

/// One measured feature and the map feature it was given.
struct Match {
  MeasuredFeature measured;
  std::uint32_t feature = 0;
};

/// One hypothesis: what one sector (or several with the same matches) says.
struct Hypothesis {
  LocalizationKind kind = LocalizationKind::Failed;
  Belief belief;                ///< The estimate and its covariance.
  std::vector<Match> matches;   ///< The matches it rests on.
  std::vector<Match> proposed;  ///< The matches its sectors proposed (before the residual test).
  std::vector<std::uint32_t> sectors;  ///< The sectors that proposed it.
  double chi2 = 0.0;                   ///< Sum of squared normalised residuals (precise).
  double prior_distance2 = 0.0;  ///< Squared Mahalanobis distance of the estimate to the prior.
  double score() const { return chi2 + prior_distance2; }
};

/// The result of one localization.
struct Localization {
  LocalizationKind kind = LocalizationKind::Failed;
  Belief belief;                       ///< The new belief (the prior, unchanged, when it failed).
  std::vector<Match> matches;          ///< Of the best hypothesis.
  std::vector<Hypothesis> hypotheses;  ///< All, best first (the paper's region L).
  std::vector<MeasuredFeature> measured;         ///< Every region of constant depth of the scan.
  std::vector<std::uint32_t> candidate_sectors;  ///< S.
};

class Localizer {
 public:
  virtual ~Localizer() = default;
  /// The method's name ("sectors", "ekf", "mcl", "mcl-raycast", "mcl-field").
  virtual const char* name() const = 0;
  /// Localizes from a scan taken where `prior` was the belief about the
  /// robot at the scan's start. Bearings of the scan are in its odometry
  /// frame; `prior` is in the world frame. Deterministic.
  virtual Localization localize(const Belief& prior, const robot::Scan& scan) const = 0;
};

struct LocalizerDef;
struct MclDef;
class LikelihoodField;

/// The tracking methods make_localizer() knows, in the order tools list them.
const std::vector<std::string>& localizer_names();

/// The localizer named `name` over `map` (which must outlive it, as `field`
/// when given). `def` is the sector localizer's definition (the EKF's too);
/// `mcl` the particle filter's, whose model the name chooses; the
/// likelihood-field model without `field` builds its own. Throws
/// std::invalid_argument for an unknown name.
std::unique_ptr<Localizer> make_localizer(std::string_view name, const sectors::SectorMap& map,
                                          const LocalizerDef& def, const MclDef& mcl,
                                          const LikelihoodField* field = nullptr);

}  // namespace sectornav::nav
