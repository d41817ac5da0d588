#pragma once
/// \file
/// The EKF baseline (section III-B's suggestion, method "ekf"): the same
/// data association as the sector localizer — the matches proposed by the
/// sector that holds the prior mean (else by the candidate sector with the
/// most) — then one extended Kalman update per matched feature, linearised
/// about that feature, with an innovation gate at
/// LocalizerDef::chi2_quantile (99 %, two degrees of freedom). Precise when
/// two updates in independent directions pass the gate, relaxed with one.

#include "sectornav/nav/localizer.hpp"
#include "sectornav/nav/sector_localizer.hpp"

namespace sectornav::nav {

class EkfLocalizer final : public Localizer {
 public:
  /// `map` must outlive the localizer.
  EkfLocalizer(const sectors::SectorMap& map, LocalizerDef def = {});
  Localization localize(const Belief& prior, const robot::Scan& scan) const override;
  const char* name() const override { return "ekf"; }

 private:
  SectorLocalizer sectors_;  ///< The data association.
};

}  // namespace sectornav::nav
