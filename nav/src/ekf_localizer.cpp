#include "sectornav/nav/ekf_localizer.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

#include "sector_residuals.hpp"
#include "sectornav/core/stats.hpp"

namespace sectornav::nav {

using namespace detail;

namespace {

// Data association from the sectors: the hypothesis of the sector the prior
// mean stands in, else the one with the most proposed matches.
const Hypothesis* associate(const std::vector<Hypothesis>& hypotheses,
                            std::optional<std::uint32_t> home) {
  const Hypothesis* chosen = nullptr;
  for (const Hypothesis& h : hypotheses) {
    const bool at_home =
        home && std::find(h.sectors.begin(), h.sectors.end(), *home) != h.sectors.end();
    if (at_home) return &h;
    if (!chosen || h.proposed.size() > chosen->proposed.size()) chosen = &h;
  }
  return chosen;
}

// The normalised range and bearing residuals of one match about a pose.
struct MatchResiduals {
  const sectors::SectorMap& map;
  const LocalizerDef& def;
  double odometry_heading;

  Residuals operator()(const Match& m, const Eigen::Vector3d& at) const {
    const sectors::Feature& f = map.features()[m.feature];
    Residuals res;
    add_match(res, f, at, m.measured.range_m, m.measured.bearing_rad - odometry_heading,
              def.range_sigma_m + def.range_sigma_fraction * m.measured.range_m,
              bearing_sigma_at(def, map.sonar(), f, m.measured, {at.x(), at.y()}),
              map.sonar().max_incidence_rad);
    return res;
  }
};

// Iterated update: relinearise all gated matches together about the current
// estimate (Gauss-Newton on the prior and the matches — the iterated EKF),
// which keeps the covariance honest when the prior is wide. When the matches
// disagree more than their noise model says (chi-square per degree of
// freedom above 1), the covariance widens by that factor rather than report
// a confidence the data do not have.
void iterated_update(const MatchResiduals& residuals, const Belief& prior,
                     const std::vector<Match>& matches, Eigen::Vector3d& x, Eigen::Matrix3d& p) {
  const Eigen::Matrix3d p0_inv = prior.cov.inverse();
  Eigen::Matrix3d info = p0_inv;
  for (int iter = 0; iter < 8; ++iter) {
    info = p0_inv;
    Eigen::Vector3d d = x - prior.mean;
    d.z() = wrap_angle(d.z());
    Eigen::Vector3d g = p0_inv * d;
    for (const Match& m : matches) {
      const Residuals res = residuals(m, x);
      for (std::size_t i = 0; i < res.r.size(); ++i) {
        info += res.j[i].transpose() * res.j[i];
        g += res.j[i].transpose() * res.r[i];
      }
    }
    const Eigen::Vector3d step = -info.ldlt().solve(g);
    x += step;
    x.z() = wrap_angle(x.z());
    if (step.head<2>().norm() < 1e-6 && std::abs(step.z()) < 1e-7) break;
  }
  p = info.inverse();
  double chi2 = 0.0;
  for (const Match& m : matches) {
    const Residuals res = residuals(m, x);
    for (const double r : res.r) chi2 += r * r;
  }
  const int dof = 2 * static_cast<int>(matches.size()) - 3;
  if (dof > 0 && chi2 > dof) p *= chi2 / dof;
}

}  // namespace

EkfLocalizer::EkfLocalizer(const sectors::SectorMap& map, LocalizerDef def) : sectors_(map, def) {}

Localization EkfLocalizer::localize(const Belief& prior, const robot::Scan& scan) const {
  Localization sectors = sectors_.localize(prior, scan);
  Localization out;
  out.measured = std::move(sectors.measured);
  out.candidate_sectors = std::move(sectors.candidate_sectors);
  out.belief = prior;
  const Hypothesis* chosen =
      associate(sectors.hypotheses, sectors_.map().locate({prior.mean.x(), prior.mean.y()}));
  if (!chosen) return out;
  const LocalizerDef& def = sectors_.def();
  const MatchResiduals residuals{sectors_.map(), def, scan.start.heading_rad};
  const double gate = chi2_quantile(2, def.chi2_quantile);
  Eigen::Vector3d x = prior.mean;
  Eigen::Matrix3d p = prior.cov;
  // Sequential updates, each match linearised about the estimate of the one
  // before; a match whose innovation fails the gate is an outlier.
  std::vector<Vec2> directions;
  for (const Match& m : chosen->proposed) {
    const Residuals res = residuals(m, x);
    // Normalised residuals: the measurement covariance is the identity.
    Eigen::Matrix<double, 2, 3> j;
    j.row(0) = res.j[0];
    j.row(1) = res.j[1];
    const Eigen::Vector2d innovation(-res.r[0], -res.r[1]);
    const Eigen::Matrix2d s = j * p * j.transpose() + Eigen::Matrix2d::Identity();
    if (innovation.dot(s.ldlt().solve(innovation)) > gate) continue;  // an outlier
    const Eigen::Matrix<double, 3, 2> k = p * j.transpose() * s.inverse();
    x += k * innovation;
    x.z() = wrap_angle(x.z());
    p = (Eigen::Matrix3d::Identity() - k * j) * p;
    out.matches.push_back(m);
    directions.push_back(
        constraint_direction(sectors_.map().features()[m.feature], {x.x(), x.y()}));
  }
  if (!out.matches.empty()) iterated_update(residuals, prior, out.matches, x, p);
  bool independent = false;
  for (std::size_t i = 0; i < directions.size() && !independent; ++i)
    for (std::size_t j = i + 1; j < directions.size() && !independent; ++j)
      independent = std::abs(cross(directions[i], directions[j])) >= def.min_independence;
  out.kind = out.matches.empty() ? LocalizationKind::Failed
             : independent       ? LocalizationKind::Precise
                                 : LocalizationKind::Relaxed;
  out.belief.mean = x;
  out.belief.cov = 0.5 * (p + p.transpose());
  Hypothesis h;
  h.kind = out.kind;
  h.belief = out.belief;
  h.matches = out.matches;
  h.proposed = chosen->proposed;
  h.sectors = chosen->sectors;
  out.hypotheses.push_back(std::move(h));
  return out;
}

}  // namespace sectornav::nav
