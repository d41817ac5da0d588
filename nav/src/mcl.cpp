#include "sectornav/nav/mcl.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace sectornav::nav {

using sectors::FeatureKind;

Mcl::Mcl(const sectors::SectorMap& map, MclDef def) : map_(map), def_(def), rng_(def.seed) {}

double Mcl::expected_range(Vec2 o, double axis) const {
  const SonarDef& s = map_.sonar();
  const auto& features = map_.features();
  double best = 1e300;
  const int n = std::max(1, def_.fan_rays);
  const double cos_inc = std::cos(s.max_incidence_rad);
  for (int i = 0; i < n; ++i) {
    const double a =
        axis + (n == 1 ? 0.0 : def_.beam_half_angle_rad * (-1.0 + 2.0 * i / (n - 1.0)));
    const Vec2 d{std::cos(a), std::sin(a)};
    double t_hit = 1e300;
    const sectors::Feature* hit = nullptr;
    for (const sectors::Feature& f : features) {
      if (f.kind != FeatureKind::Wall) continue;
      const Vec2 e = f.b - f.a;
      const double den = cross(d, e);
      if (den == 0.0) continue;
      const double t = cross(f.a - o, e) / den, u = cross(f.a - o, d) / den;
      if (t > 1e-9 && t < t_hit && u >= 0.0 && u <= 1.0) {
        t_hit = t;
        hit = &f;
      }
    }
    if (hit && -dot(d, hit->normal) >= cos_inc && t_hit >= s.min_range_m && t_hit <= s.max_range_m)
      best = std::min(best, t_hit);
  }
  const double cos_half = std::cos(def_.beam_half_angle_rad);
  const Vec2 ax{std::cos(axis), std::sin(axis)};
  for (const sectors::Feature& f : features) {
    if (f.kind != FeatureKind::Corner) continue;
    const Vec2 to = f.a - o;
    const double r = norm(to);
    if (r < s.min_range_m || r > s.max_range_m || r >= best) continue;
    if (dot(to, ax) < cos_half * r) continue;
    const Vec2 back = -to;
    if (!(cross(f.wedge_from, back) > 0.0 && cross(back, f.wedge_to) > 0.0)) continue;
    best = r;  // visibility is not checked: corners hidden behind walls are rare in a beam
  }
  return best < 1e299 ? best : -1.0;
}

double Mcl::weight_raycast(const Eigen::Vector3d& x, const robot::Scan& scan,
                           const std::vector<std::size_t>& beams) const {
  const double max_r = map_.sonar().max_range_m;
  double log_w = 0.0;
  for (const std::size_t i : beams) {
    const robot::ScanReading& r = scan.readings[i];
    // The beam in the particle's frame: rotate the odometry frame of the scan.
    const double dth = x.z() - scan.start.heading_rad;
    const Vec2 origin = Vec2{x.x(), x.y()} + rotated(r.origin - scan.start.position(), dth);
    const double expected = expected_range(origin, r.bearing_rad + dth);
    double p;
    if (!r.reading.range_m) {
      p = expected < 0 ? 0.8 : 0.1;  // no echo: likely when nothing should echo
    } else {
      const double z = *r.reading.range_m;
      const double hit_p =
          expected < 0
              ? 0.0
              : std::exp(-0.5 * std::pow((z - expected) / (def_.hit_sigma_m + 0.01 * expected), 2));
      p = (1.0 - def_.random_weight) * hit_p + def_.random_weight * 0.05 / max_r;
    }
    log_w += std::log(std::max(p, 1e-12));
  }
  return log_w;
}

double Mcl::weight_sectors(const Eigen::Vector3d& x, const std::vector<MeasuredFeature>& measured,
                           double odometry_heading) const {
  const auto sector = map_.locate({x.x(), x.y()});
  if (!sector) return -1e9;
  const auto& features = map_.features();
  const Vec2 p{x.x(), x.y()};
  double log_w = 0.0;
  for (const MeasuredFeature& m : measured) {
    const double world_bearing = x.z() + (m.bearing_rad - odometry_heading);
    double best = 1e300;
    for (const std::uint32_t f : map_.features_of(*sector)) {
      const sectors::Feature& feat = features[f];
      bool on_line = false;
      const Vec2 q = echo_point(feat, p, &on_line);
      const double r = norm(q - p);
      const double b = on_line ? bearing(-feat.normal) : bearing(q - p);
      const double sb = feat.kind == FeatureKind::Wall ? 0.05 : 0.15;
      const double d2 = std::pow((m.range_m - r) / (def_.hit_sigma_m + 0.01 * r), 2) +
                        std::pow(wrap_angle(world_bearing - b) / sb, 2);
      best = std::min(best, d2);
    }
    // An unexplained region (unknown obstacle, ghost) costs a fixed amount.
    log_w += std::max(-0.5 * best, std::log(def_.random_weight * 0.05));
  }
  return log_w;
}

LocalizationKind mcl_kind(const Eigen::Matrix3d& prior, const Eigen::Matrix3d& posterior) {
  // The generalized eigenvalues of (posterior, prior) over the position are
  // the posterior's variance over the prior's along the directions where
  // that ratio is least and greatest.
  const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::Matrix2d> ratio(
      posterior.topLeftCorner<2, 2>(), prior.topLeftCorner<2, 2>(), Eigen::EigenvaluesOnly);
  if (ratio.info() != Eigen::Success) return LocalizationKind::Failed;
  const double fixed = kMclFixedVarianceRatio;
  if (ratio.eigenvalues().maxCoeff() <= fixed) return LocalizationKind::Precise;
  if (ratio.eigenvalues().minCoeff() <= fixed) return LocalizationKind::Relaxed;
  return LocalizationKind::Failed;
}

Localization Mcl::localize(const Belief& prior, const robot::Scan& scan) {
  const int n = std::max(10, def_.particles);
  const Eigen::LLT<Eigen::Matrix3d> llt(prior.cov);
  const Eigen::Matrix3d l = llt.matrixL();
  std::vector<Eigen::Vector3d> x(n);
  for (auto& p : x) {
    const Eigen::Vector3d z(rng_.normal(), rng_.normal(), rng_.normal());
    p = prior.mean + l * z;
    p.z() = wrap_angle(p.z());
  }
  std::vector<std::size_t> beams;
  const std::size_t nr = scan.readings.size();
  const std::size_t step = std::max<std::size_t>(1, nr / static_cast<std::size_t>(def_.beams));
  for (std::size_t i = 0; i < nr; i += step) beams.push_back(i);
  const std::vector<MeasuredFeature> measured = extract_features(scan);
  std::vector<double> w(n);
  Eigen::Matrix3d rough = prior.cov;
  for (int it = 0; it < std::max(1, def_.iterations); ++it) {
    for (int i = 0; i < n; ++i)
      w[i] = def_.model == MclDef::Model::RayCast
                 ? weight_raycast(x[i], scan, beams)
                 : weight_sectors(x[i], measured, scan.start.heading_rad);
    const double mx = *std::max_element(w.begin(), w.end());
    double sum = 0.0;
    for (double& v : w) sum += (v = std::exp(v - mx));
    for (double& v : w) v /= sum;
    if (it + 1 == std::max(1, def_.iterations)) break;
    // Low-variance resampling, then roughening shrinking with each pass.
    std::vector<Eigen::Vector3d> next(n);
    const double r0 = rng_.uniform() / n;
    double c = w[0];
    int k = 0;
    for (int m = 0; m < n; ++m) {
      const double u = r0 + static_cast<double>(m) / n;
      while (u > c && k + 1 < n) c += w[++k];
      next[m] = x[k];
    }
    rough *= 0.25;
    const Eigen::Matrix3d lr = Eigen::LLT<Eigen::Matrix3d>(rough).matrixL();
    for (auto& p : next) {
      p += lr * Eigen::Vector3d(rng_.normal(), rng_.normal(), rng_.normal());
      p.z() = wrap_angle(p.z());
    }
    x.swap(next);
  }
  // Weighted mean (circular for the heading) and covariance.
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  double cs = 0, sn = 0;
  for (int i = 0; i < n; ++i) {
    mean.head<2>() += w[i] * x[i].head<2>();
    cs += w[i] * std::cos(x[i].z());
    sn += w[i] * std::sin(x[i].z());
  }
  mean.z() = std::atan2(sn, cs);
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (int i = 0; i < n; ++i) {
    Eigen::Vector3d d = x[i] - mean;
    d.z() = wrap_angle(d.z());
    cov += w[i] * d * d.transpose();
  }
  Localization out;
  out.measured = measured;
  out.belief.mean = mean;
  out.belief.cov = cov + 1e-8 * Eigen::Matrix3d::Identity();
  out.kind = mcl_kind(prior.cov, out.belief.cov);
  return out;
}

}  // namespace sectornav::nav
