#include "sectornav/nav/mcl.hpp"

#include "sectornav/core/ray_cast.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <utility>

namespace sectornav::nav {

using sectors::FeatureKind;

Mcl::Mcl(const sectors::SectorMap& map, MclDef def, const LikelihoodField* field)
    : map_(map), def_(def), field_(field) {
  if (def_.model == MclDef::Model::LikelihoodField && !field_) {
    own_field_ = std::make_unique<LikelihoodField>(map.features());
    field_ = own_field_.get();
  }
}

const char* Mcl::name() const {
  switch (def_.model) {
    case MclDef::Model::RayCast:
      return "mcl-raycast";
    case MclDef::Model::LikelihoodField:
      return "mcl-field";
    case MclDef::Model::Sectors:
      return "mcl";
  }
  return "mcl";
}

double Mcl::expected_range(Vec2 o, double axis) const {
  const SonarDef& s = map_.sonar();
  const auto& features = map_.features();
  double best = 1e300;
  const int n = std::max(1, def_.fan_rays);
  const double cos_inc = std::cos(s.max_incidence_rad);
  for (int i = 0; i < n; ++i) {
    const double a =
        axis + (n == 1 ? 0.0 : map_.sonar().beam_half_angle_rad * (-1.0 + 2.0 * i / (n - 1.0)));
    const Vec2 d{std::cos(a), std::sin(a)};
    double t_hit = 1e300;
    const sectors::Feature* hit = nullptr;
    for (const sectors::Feature& f : features) {
      if (f.kind != FeatureKind::Wall) continue;
      const auto h = ray_segment(o, d, f.a, f.b);
      if (h && h->t > 1e-9 && h->t < t_hit && h->u >= 0.0 && h->u <= 1.0) {
        t_hit = h->t;
        hit = &f;
      }
    }
    if (hit && -dot(d, hit->normal) >= cos_inc && t_hit >= s.min_range_m && t_hit <= s.max_range_m)
      best = std::min(best, t_hit);
  }
  const double cos_half = std::cos(map_.sonar().beam_half_angle_rad);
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

double Mcl::weight_field(const Eigen::Vector3d& x, const robot::Scan& scan,
                         const std::vector<std::size_t>& beams) const {
  const double max_r = map_.sonar().max_range_m;
  const double s2 = 2.0 * def_.field_sigma_m * def_.field_sigma_m;
  const double dth = x.z() - scan.start.heading_rad;
  const double c = std::cos(dth), sn = std::sin(dth);
  double log_w = 0.0;
  for (const std::size_t i : beams) {
    const robot::ScanReading& r = scan.readings[i];
    if (!r.reading.range_m) continue;  // as AMCL leaves out max-range readings
    const Vec2 o = r.origin - scan.start.position();
    const Vec2 origin{x.x() + c * o.x - sn * o.y, x.y() + sn * o.x + c * o.y};
    const double a = r.bearing_rad + dth;
    const Vec2 end = origin + Vec2{std::cos(a), std::sin(a)} * *r.reading.range_m;
    const double d = field_->distance(end);
    const double p =
        (1.0 - def_.random_weight) * std::exp(-d * d / s2) + def_.random_weight / max_r;
    log_w += std::log(p);
  }
  return log_w;
}

double Mcl::weight(const Eigen::Vector3d& x, const robot::Scan& scan,
                   const std::vector<std::size_t>& beams,
                   const std::vector<MeasuredFeature>& measured) const {
  switch (def_.model) {
    case MclDef::Model::RayCast:
      return weight_raycast(x, scan, beams);
    case MclDef::Model::LikelihoodField:
      return weight_field(x, scan, beams);
    case MclDef::Model::Sectors:
      break;
  }
  return weight_sectors(x, measured, scan.start.heading_rad);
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

namespace {

// Low-variance resampling of `x` by the normalised weights `w`.
std::vector<Eigen::Vector3d> resample(const std::vector<Eigen::Vector3d>& x,
                                      const std::vector<double>& w, Rng& rng) {
  const std::size_t n = x.size();
  std::vector<Eigen::Vector3d> next(n);
  const double r0 = rng.uniform() / n;
  double c = w[0];
  std::size_t k = 0;
  for (std::size_t m = 0; m < n; ++m) {
    const double u = r0 + static_cast<double>(m) / n;
    while (u > c && k + 1 < n) c += w[++k];
    next[m] = x[k];
  }
  return next;
}

// Weighted mean (circular for the heading) and covariance of particles
// whose weights sum to 1.
Belief weighted_belief(const std::vector<Eigen::Vector3d>& x, const std::vector<double>& w) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  double cs = 0, sn = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    mean.head<2>() += w[i] * x[i].head<2>();
    cs += w[i] * std::cos(x[i].z());
    sn += w[i] * std::sin(x[i].z());
  }
  mean.z() = std::atan2(sn, cs);
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (std::size_t i = 0; i < x.size(); ++i) {
    Eigen::Vector3d d = x[i] - mean;
    d.z() = wrap_angle(d.z());
    cov += w[i] * d * d.transpose();
  }
  Belief b;
  b.mean = mean;
  b.cov = cov + 1e-8 * Eigen::Matrix3d::Identity();
  return b;
}

}  // namespace

void Mcl::update(std::vector<Eigen::Vector3d>& x, std::vector<double>& w, const robot::Scan& scan,
                 const std::vector<MeasuredFeature>& measured, Eigen::Matrix3d rough,
                 Rng& rng) const {
  std::vector<std::size_t> beams;
  const std::size_t nr = scan.readings.size();
  const std::size_t step = std::max<std::size_t>(1, nr / static_cast<std::size_t>(def_.beams));
  for (std::size_t i = 0; i < nr; i += step) beams.push_back(i);
  const std::size_t n = x.size();
  w.resize(n);
  const int passes = std::max(1, def_.iterations);
  for (int it = 0; it < passes; ++it) {
    for (std::size_t i = 0; i < n; ++i) w[i] = weight(x[i], scan, beams, measured);
    const double mx = *std::max_element(w.begin(), w.end());
    double sum = 0.0;
    for (double& v : w) sum += (v = std::exp(v - mx));
    for (double& v : w) v /= sum;
    if (it + 1 == passes) break;
    // Resampling, then roughening shrinking with each pass.
    x = resample(x, w, rng);
    rough *= 0.25;
    const Eigen::Matrix3d lr = Eigen::LLT<Eigen::Matrix3d>(rough).matrixL();
    for (auto& p : x) {
      p += lr * Eigen::Vector3d(rng.normal(), rng.normal(), rng.normal());
      p.z() = wrap_angle(p.z());
    }
  }
}

Localization Mcl::localize(const Belief& prior, const robot::Scan& scan) const {
  Rng rng(def_.seed);
  const int n = std::max(10, def_.particles);
  const Eigen::LLT<Eigen::Matrix3d> llt(prior.cov);
  const Eigen::Matrix3d l = llt.matrixL();
  std::vector<Eigen::Vector3d> x(n);
  for (auto& p : x) {
    const Eigen::Vector3d z(rng.normal(), rng.normal(), rng.normal());
    p = prior.mean + l * z;
    p.z() = wrap_angle(p.z());
  }
  std::vector<double> w;
  Localization out;
  out.measured = extract_features(scan);
  update(x, w, scan, out.measured, prior.cov, rng);
  out.belief = weighted_belief(x, w);
  out.kind = mcl_kind(prior.cov, out.belief.cov);
  return out;
}

Localization Mcl::localize_global(const Map& free, const std::vector<robot::Scan>& scans,
                                  const std::vector<OdometryStep>& steps,
                                  const MotionModelDef& motion) const {
  Rng rng(def_.seed);
  const std::size_t n = static_cast<std::size_t>(std::max(10, def_.particles));
  const Box2 b = free.bounds();
  std::vector<Eigen::Vector3d> x;
  x.reserve(n);
  while (x.size() < n) {
    const Vec2 p{b.min.x + rng.uniform() * (b.max.x - b.min.x),
                 b.min.y + rng.uniform() * (b.max.y - b.min.y)};
    const double h = wrap_angle(2 * std::numbers::pi * rng.uniform());
    if (free.in_free_space(p)) x.emplace_back(p.x, p.y, h);
  }
  // Roughening on a scan: a few centimetres and degrees, as the particles'
  // spacing is far coarser than the sonar's accuracy.
  const Eigen::Matrix3d rough = Eigen::Vector3d(0.1 * 0.1, 0.1 * 0.1, 0.1 * 0.1).asDiagonal();
  std::vector<double> w;
  std::vector<MeasuredFeature> measured;
  for (std::size_t k = 0; k < scans.size(); ++k) {
    if (k > 0) {
      // Sample the odometry motion model (Probabilistic Robotics, table 5.6).
      x = resample(x, w, rng);
      const OdometryStep& s = steps[k - 1];
      const double t2 = s.trans_m * s.trans_m;
      const double sr1 = std::sqrt(motion.alpha1 * s.rot1_rad * s.rot1_rad + motion.alpha2 * t2);
      const double st = std::sqrt(
          motion.alpha3 * t2 + motion.alpha4 * (s.rot1_rad * s.rot1_rad + s.rot2_rad * s.rot2_rad));
      const double sr2 = std::sqrt(motion.alpha1 * s.rot2_rad * s.rot2_rad + motion.alpha2 * t2);
      for (auto& p : x) {
        const double r1 = s.rot1_rad + sr1 * rng.normal();
        const double t = s.trans_m + st * rng.normal();
        const double r2 = s.rot2_rad + sr2 * rng.normal();
        p.x() += t * std::cos(p.z() + r1);
        p.y() += t * std::sin(p.z() + r1);
        p.z() = wrap_angle(p.z() + r1 + r2);
      }
    }
    measured = extract_features(scans[k]);
    update(x, w, scans[k], measured, rough, rng);
  }
  // The best cluster: the particles near the heaviest one.
  const std::size_t best =
      static_cast<std::size_t>(std::max_element(w.begin(), w.end()) - w.begin());
  std::vector<Eigen::Vector3d> cluster;
  std::vector<double> cw;
  double share = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if ((x[i] - x[best]).head<2>().norm() <= def_.cluster_m &&
        std::abs(wrap_angle(x[i].z() - x[best].z())) <= def_.cluster_rad) {
      cluster.push_back(x[i]);
      cw.push_back(w[i]);
      share += w[i];
    }
  }
  for (double& v : cw) v /= share;
  Localization out;
  out.measured = std::move(measured);
  out.belief = weighted_belief(cluster, cw);
  out.kind = share >= def_.cluster_share ? LocalizationKind::Precise : LocalizationKind::Failed;
  return out;
}

}  // namespace sectornav::nav
