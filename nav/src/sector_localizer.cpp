#include "sectornav/nav/sector_localizer.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <optional>

#include "expected_regions.hpp"
#include "sector_residuals.hpp"
#include "sectornav/core/stats.hpp"

namespace sectornav::nav {

using sectors::FeatureKind;
using namespace detail;

Vec2 echo_point(const sectors::Feature& f, Vec2 p, bool* on_line) {
  if (f.kind == FeatureKind::Corner) {
    if (on_line) *on_line = false;
    return f.a;
  }
  const Vec2 e = f.b - f.a;
  const double t = dot(p - f.a, e) / dot(e, e);
  if (on_line) *on_line = t > 0.0 && t < 1.0;
  return f.a + e * std::clamp(t, 0.0, 1.0);
}

namespace {

double angle_gap(const sectors::AngleInterval& iv, double a) {
  // 0 inside the interval, else the angular distance to its nearer end.
  if (iv.contains(a)) return 0.0;
  const double to_start = std::abs(wrap_angle(a - iv.start_rad));
  const double to_end = std::abs(wrap_angle(a - (iv.start_rad + iv.width_rad)));
  return std::min(to_start, to_end);
}

// Sutherland-Hodgman: the part of `subject` inside the convex counter-
// clockwise polygon `clip`.
Ring clip_convex(const Ring& subject, const Ring& clip) {
  Ring out = subject;
  for (std::size_t i = 0; i < clip.size() && !out.empty(); ++i) {
    const Vec2 a = clip[i], b = clip[(i + 1) % clip.size()];
    const Ring in = std::move(out);
    out.clear();
    for (std::size_t j = 0; j < in.size(); ++j) {
      const Vec2 p = in[j], q = in[(j + 1) % in.size()];
      const double sp = orient(a, b, p), sq = orient(a, b, q);
      if (sp >= 0) out.push_back(p);
      if ((sp >= 0) != (sq >= 0)) out.push_back(p + (q - p) * (sp / (sp - sq)));
    }
  }
  return out;
}

}  // namespace

const char* kind_name(LocalizationKind k) {
  switch (k) {
    case LocalizationKind::Precise:
      return "precise";
    case LocalizationKind::Relaxed:
      return "relaxed";
    case LocalizationKind::Failed:
      return "failed";
  }
  return "failed";
}

void enclose_slab_cut(const Eigen::Vector2d& c, const Eigen::Matrix2d& a, const Eigen::Vector2d& n,
                      double d, double w, Eigen::Vector2d& c_out, Eigen::Matrix2d& a_out) {
  auto member = [&](double l, Eigen::Vector2d& cc, Eigen::Matrix2d& aa) {
    const Eigen::Matrix2d b = a + l * n * n.transpose() / (w * w);
    const Eigen::Vector2d bv = a * c + l * d * n / (w * w);
    cc = b.ldlt().solve(bv);
    const double rho = 1.0 + l - c.dot(a * c) - l * d * d / (w * w) + bv.dot(cc);
    if (rho <= 1e-15) return false;
    aa = b / rho;
    return true;
  };
  c_out = c;
  a_out = a;
  double best_det = a.determinant();  // larger det: smaller ellipse
  // The area is unimodal in l: golden-section search on log(l).
  double lo = -12.0, hi = 12.0;
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  auto det_at = [&](double t) {
    Eigen::Vector2d cc;
    Eigen::Matrix2d aa;
    return member(std::exp(t), cc, aa) ? aa.determinant() : -1.0;
  };
  double x1 = hi - g * (hi - lo), x2 = lo + g * (hi - lo);
  double f1 = det_at(x1), f2 = det_at(x2);
  for (int it = 0; it < 80; ++it) {
    if (f1 > f2) {
      hi = x2;
      x2 = x1;
      f2 = f1;
      x1 = hi - g * (hi - lo);
      f1 = det_at(x1);
    } else {
      lo = x1;
      x1 = x2;
      f1 = f2;
      x2 = lo + g * (hi - lo);
      f2 = det_at(x2);
    }
  }
  Eigen::Vector2d cc;
  Eigen::Matrix2d aa;
  if (member(std::exp(0.5 * (lo + hi)), cc, aa) && aa.determinant() > best_det) {
    c_out = cc;
    a_out = aa;
  }
}

SectorLocalizer::SectorLocalizer(const sectors::SectorMap& map, LocalizerDef def)
    : map_(map), def_(def) {}

Localization SectorLocalizer::localize(const Belief& prior, const robot::Scan& scan) const {
  return localize(prior, extract_features(scan, def_.rcd), scan.start.heading_rad, &scan);
}

namespace {

/// What every step of one localization shares: the map, the settings, the
/// prior and the odometry heading the scan's bearings are relative to.
struct ScanFrame {
  const sectors::SectorMap& map;
  const LocalizerDef& def;
  const Belief& prior;
  double odometry_heading;
  const robot::Scan* scan;  ///< The scan the regions came from, if known.
  Vec2 p0;                  ///< The prior's mean position.
  double sigma_th;          ///< The prior's heading sigma.
  /// The expected scans computed so far (least squares starts every
  /// hypothesis from the prior's mean): pose, its sector, the regions.
  struct Expected {
    Eigen::Vector3d at;
    std::uint32_t sector;
    std::vector<ExpectedRegion> regions;
  };
  mutable std::vector<Expected> expected;

  ScanFrame(const sectors::SectorMap& m, const LocalizerDef& d, const Belief& b, double heading,
            const robot::Scan* sc)
      : map(m),
        def(d),
        prior(b),
        odometry_heading(heading),
        scan(sc),
        p0{b.mean.x(), b.mean.y()},
        sigma_th(b.heading_sigma_rad()) {}

  double sigma_r(double r) const { return def.range_sigma_m + def.range_sigma_fraction * r; }
  const sectors::Feature& feature(std::uint32_t f) const { return map.features()[f]; }
  double bearing_sigma(std::uint32_t f, const MeasuredFeature& m, Vec2 at) const {
    return bearing_sigma_at(def, map.sonar(), feature(f), m, at);
  }
};

/// For each feature of sector `s`, the measured feature that fits it best
/// (squared Mahalanobis distance of the innovation, index); `part` is the
/// part of the sector inside the prior's region.
std::map<std::uint32_t, std::pair<double, std::size_t>> best_fits(
    const ScanFrame& fr, std::uint32_t s, const Ring& part,
    const std::vector<MeasuredFeature>& measured) {
  const double k = fr.def.k;
  const Vec2 p0 = fr.p0;
  std::map<std::uint32_t, std::pair<double, std::size_t>> best;
  const Eigen::Matrix2d pos_cov = fr.prior.cov.topLeftCorner<2, 2>();
  for (const std::uint32_t f : fr.map.sectors()[s].features) {
    const sectors::ExpectedFeature fb = fr.map.expected(s, f, &part);
    const sectors::Feature& feat = fr.feature(f);
    const Vec2 q = echo_point(feat, p0);
    const double pred_r = norm(q - p0);
    // What the innovation needs of the feature alone, once, when a region
    // first passes the gates.
    bool predicted = false;
    double pred_b = 0.0, var_along = 0.0, var_across = 0.0;
    for (std::size_t m = 0; m < measured.size(); ++m) {
      const MeasuredFeature& mf = measured[m];
      const double tol_r = k * fr.sigma_r(mf.range_m);
      if (mf.range_m < fb.range_m.lo - tol_r || mf.range_m > fb.range_m.hi + tol_r) continue;
      const double world_bearing = fr.prior.mean.z() + (mf.bearing_rad - fr.odometry_heading);
      // A corner is not heard over more bearings than its beam holds it.
      if (feat.kind == FeatureKind::Corner &&
          mf.width_rad() > widest_region(feat, fr.map.sonar(), fr.def.rcd))
        continue;
      const double sb = fr.bearing_sigma(f, mf, p0);
      const double tol_b = k * std::hypot(fr.sigma_th, sb);
      if (angle_gap(fb.bearing_rad, world_bearing) > tol_b) continue;
      // Squared Mahalanobis distance of the innovation: the prediction
      // from the prior mean is as uncertain as the prior's position along
      // the constraint (and, for a corner's bearing, across it).
      if (!predicted) {
        predicted = true;
        pred_b = predicted_centre(feat, p0, fr.map.sonar().max_incidence_rad);
        const Vec2 dir = constraint_direction(feat, p0);
        const Eigen::Vector2d along(dir.x, dir.y);
        const Eigen::Vector2d across(-along.y(), along.x());
        var_along = along.dot(pos_cov * along);
        var_across = across.dot(pos_cov * across);
      }
      const double var_r = std::pow(fr.sigma_r(mf.range_m), 2) + var_along;
      double var_b = fr.sigma_th * fr.sigma_th + sb * sb;
      if (feat.kind == FeatureKind::Corner) var_b += var_across / std::max(pred_r * pred_r, 1e-6);
      const double score = std::pow(mf.range_m - pred_r, 2) / var_r +
                           std::pow(wrap_angle(world_bearing - pred_b), 2) / var_b;
      auto it = best.find(f);
      if (it == best.end() || score < it->second.first) best[f] = {score, m};
    }
  }
  return best;
}

/// One hypothesis per distinct set of matches that the candidate sectors
/// propose (sectors that agree share one), in the order of their match sets.
std::vector<Hypothesis> propose(const ScanFrame& fr, const std::vector<std::uint32_t>& candidates,
                                const Ring& region_poly,
                                const std::vector<MeasuredFeature>& measured) {
  std::map<std::vector<std::pair<std::size_t, std::uint32_t>>, Hypothesis> by_matches;
  for (const std::uint32_t s : candidates) {
    const sectors::Sector& sector = fr.map.sectors()[s];
    if (sector.features.empty()) continue;
    Ring part = clip_convex(sector.polygon.outer, region_poly);
    if (part.size() < 3) part = sector.polygon.outer;
    // A measured feature goes to one map feature only: the best-scoring.
    std::map<std::size_t, std::pair<double, std::uint32_t>> owner;
    for (const auto& [f, sm] : best_fits(fr, s, part, measured)) {
      auto it = owner.find(sm.second);
      if (it == owner.end() || sm.first < it->second.first) owner[sm.second] = {sm.first, f};
    }
    std::vector<std::pair<std::size_t, std::uint32_t>> key;
    for (const auto& [m, sf] : owner) key.emplace_back(m, sf.second);
    if (key.empty()) continue;
    auto [it, fresh] = by_matches.try_emplace(key);
    it->second.sectors.push_back(s);
    if (!fresh) continue;
    Hypothesis& h = it->second;
    for (const auto& [m, f] : key) h.matches.push_back({measured[m], f});
    h.proposed = h.matches;
  }
  std::vector<Hypothesis> out;
  out.reserve(by_matches.size());
  for (auto& [key, h] : by_matches) out.push_back(std::move(h));
  return out;
}

/// Expected regions are taken again where the pose has moved more than this
/// from where they were.
constexpr double kExpectedStale_m = 0.02, kExpectedStale_rad = 0.02;

/// A match's bearing model from its expected twin: the residual is
/// measured centre - (predicted_centre + offset), with noise sigma (0: the
/// feature's usual noise, bearing_sigma_at).
struct BearingModel {
  double offset = 0.0;
  double sigma = 0.0;
};

/// The turn that most of the edge differences (`from`, `to` of each twin
/// found) lie within `edge` of: 0 unless another gathers kConsensusMargin
/// edges more; of those that gather as many, the smallest. (Measured on the
/// office floor, trial by trial: a margin of one edge turned one decided
/// pose 3° off, of two none; docs/localization.md.)
constexpr int kConsensusMargin = 2;

/// A match's twin (none: no expected region fits it) and how far the
/// measured region's edges are from the twin's.
struct TwinEdges {
  const ExpectedRegion* region = nullptr;
  double from = 0.0, to = 0.0;
};

double edge_consensus(const std::vector<TwinEdges>& twins, double edge) {
  const auto agreeing = [&](double c) {
    int n = 0;
    for (const TwinEdges& t : twins)
      if (t.region) n += (std::abs(t.from - c) <= edge) + (std::abs(t.to - c) <= edge);
    return n;
  };
  int best = agreeing(0.0) + kConsensusMargin - 1;
  double shift = 0.0;
  for (const TwinEdges& t : twins)
    if (t.region)
      for (const double c : {t.from, t.to}) {
        const int n = agreeing(c);
        if (n > best || (n == best && shift != 0.0 && std::abs(c) < std::abs(shift))) {
          best = n;
          shift = c;
        }
      }
  return shift;
}

/// For each match, its bearing model at x from the region its feature gives
/// in the expected scan there (detail::expected_regions), the twin: where
/// both edges of the measured region lie within expected_edge_rad of the
/// twin's, the twin's centre with the wall's bearing noise, corner or wall;
/// where one does, that edge with expected_edge_sigma_rad; else (and where
/// the scan is not known, the sector at x not found or there is no twin)
/// the bare feature's predicted centre with its usual noise. With
/// expected_edge_consensus, "within" is of the edges' consensus turn.
std::vector<BearingModel> bearing_models(const ScanFrame& fr, const std::vector<Match>& matches,
                                         const Eigen::Vector3d& x) {
  std::vector<BearingModel> models(matches.size());
  if (!fr.scan || !fr.def.expected_regions) return models;
  const Vec2 p{x.x(), x.y()};
  const std::optional<std::uint32_t> s = fr.map.locate(p);
  if (!s) return models;
  const auto same = [&](const ScanFrame::Expected& e) {
    return e.sector == *s && (e.at - x).head<2>().norm() <= kExpectedStale_m &&
           std::abs(wrap_angle(e.at.z() - x.z())) <= kExpectedStale_rad;
  };
  auto it = std::find_if(fr.expected.begin(), fr.expected.end(), same);
  if (it == fr.expected.end()) {
    fr.expected.push_back(
        {x, *s, expected_regions(fr.map, fr.map.features_of(*s), *fr.scan, x, fr.def.rcd)});
    it = fr.expected.end() - 1;
  }
  const std::vector<ExpectedRegion>& expected = it->regions;
  const double mi = fr.map.sonar().max_incidence_rad;
  const double edge = fr.def.expected_edge_rad;
  std::vector<TwinEdges> twins(matches.size());
  for (std::size_t i = 0; i < matches.size(); ++i) {
    const Match& m = matches[i];
    // The twin: of the expected regions near the measured one, the one
    // with most readings of the feature (it may hear a neighbour too).
    int most = 0;
    for (const ExpectedRegion& e : expected) {
      const int n = e.readings_of(m.feature);
      if (n > most && std::abs(wrap_angle(e.region.bearing_rad - m.measured.bearing_rad)) <=
                          fr.def.expected_region_gap_rad) {
        most = n;
        twins[i].region = &e;
      }
    }
    if (!twins[i].region) continue;
    const MeasuredFeature& twin = twins[i].region->region;
    twins[i].from = wrap_angle(m.measured.bearing_from_rad - twin.bearing_from_rad);
    twins[i].to = wrap_angle(m.measured.bearing_to_rad - twin.bearing_to_rad);
  }
  const double shift = fr.def.expected_edge_consensus ? edge_consensus(twins, edge) : 0.0;
  for (std::size_t i = 0; i < matches.size(); ++i) {
    const Match& m = matches[i];
    const TwinEdges& t = twins[i];
    if (!t.region) continue;
    const bool from_ok = std::abs(t.from - shift) <= edge, to_ok = std::abs(t.to - shift) <= edge;
    double wanted = 0.0;  // the residual at x
    if (from_ok && to_ok) {
      wanted = wrap_angle(m.measured.bearing_rad - t.region->region.bearing_rad);
      models[i].sigma = fr.def.bearing_sigma_rad;
    } else if (from_ok || to_ok) {
      wanted = from_ok ? t.from : t.to;
      models[i].sigma = fr.def.expected_edge_sigma_rad;
    } else {
      continue;
    }
    const double measured = x.z() + (m.measured.bearing_rad - fr.odometry_heading);
    models[i].offset =
        wrap_angle(measured - predicted_centre(fr.feature(m.feature), p, mi) - wanted);
  }
  return models;
}

/// Gauss-Newton from the prior mean over the matches: false when the normal
/// equations are singular; else `x`, the normal matrix and the residuals.
bool least_squares(const ScanFrame& fr, const std::vector<Match>& matches, Eigen::Vector3d& x,
                   Eigen::Matrix3d& jtj, Residuals& res) {
  x = fr.prior.mean;
  Eigen::Vector3d models_at = x;
  std::vector<BearingModel> models = bearing_models(fr, matches, x);
  for (int it = 0; it < 15; ++it) {
    if ((x.head<2>() - models_at.head<2>()).norm() > kExpectedStale_m ||
        std::abs(wrap_angle(x.z() - models_at.z())) > kExpectedStale_rad) {
      models_at = x;
      models = bearing_models(fr, matches, x);
    }
    res = {};
    for (std::size_t i = 0; i < matches.size(); ++i) {
      const Match& m = matches[i];
      const double sb = models[i].sigma > 0.0
                            ? models[i].sigma
                            : fr.bearing_sigma(m.feature, m.measured, {x.x(), x.y()});
      add_match(res, fr.feature(m.feature), x, m.measured.range_m,
                m.measured.bearing_rad - fr.odometry_heading, fr.sigma_r(m.measured.range_m), sb,
                fr.map.sonar().max_incidence_rad, models[i].offset);
    }
    jtj.setZero();
    Eigen::Vector3d jtr = Eigen::Vector3d::Zero();
    for (std::size_t i = 0; i < res.r.size(); ++i) {
      jtj += res.j[i].transpose() * res.j[i];
      jtr += res.j[i].transpose() * res.r[i];
    }
    if (std::abs(jtj.determinant()) < 1e-12) return false;
    const Eigen::Vector3d dx = -jtj.ldlt().solve(jtr);
    x += dx;
    x.z() = wrap_angle(x.z());
    if (dx.head<2>().norm() < 1e-7 && std::abs(dx.z()) < 1e-7) break;
  }
  return true;
}

/// Whether some two matches constrain independent directions.
bool has_independent_pair(const ScanFrame& fr, const std::vector<Match>& matches) {
  for (std::size_t i = 0; i < matches.size(); ++i)
    for (std::size_t j = i + 1; j < matches.size(); ++j)
      if (std::abs(cross(constraint_direction(fr.feature(matches[i].feature), fr.p0),
                         constraint_direction(fr.feature(matches[j].feature), fr.p0))) >=
          fr.def.min_independence)
        return true;
  return false;
}

/// A precise fix's covariance is at most this (position: 1 m squared; heading:
/// 0.5 rad squared): beyond, the matches do not fix the pose.
constexpr double kMaxPreciseVar_m2 = 1.0, kMaxPreciseVar_rad2 = 0.25;

/// Precise localization: least squares, dropping the worst match while the
/// residuals fail the chi-square test. Makes `h` precise when it succeeds.
void refine_precise(const ScanFrame& fr, const Eigen::Matrix3d& prior_info, Hypothesis& h) {
  while (h.matches.size() >= 2 && has_independent_pair(fr, h.matches)) {
    Eigen::Vector3d x;
    Eigen::Matrix3d jtj;
    Residuals res;
    if (!least_squares(fr, h.matches, x, jtj, res)) return;
    double chi2 = 0.0;
    std::size_t worst = 0;
    double worst_r = -1.0;
    for (std::size_t m = 0; m < h.matches.size(); ++m) {
      const double r2 = res.r[2 * m] * res.r[2 * m] + res.r[2 * m + 1] * res.r[2 * m + 1];
      chi2 += r2;
      if (r2 > worst_r) {
        worst_r = r2;
        worst = m;
      }
    }
    const int dof = static_cast<int>(res.r.size()) - 3;
    if (chi2 > chi2_quantile(std::max(dof, 1), fr.def.chi2_quantile)) {
      h.matches.erase(h.matches.begin() + static_cast<long>(worst));
      continue;
    }
    // Matches that fix the position in theory but leave the normal
    // equations all but singular (a corner nearly on a wall's line) fix
    // nothing: a covariance of metres is no precise fix (and one of 1e13
    // made the fusion of global localization's confirmation NaN).
    const Eigen::Matrix3d cov = jtj.inverse();
    if (!cov.allFinite() || cov(0, 0) + cov(1, 1) > kMaxPreciseVar_m2 ||
        cov(2, 2) > kMaxPreciseVar_rad2)
      return;
    h.kind = LocalizationKind::Precise;
    h.belief.mean = x;
    h.belief.cov = cov;
    // Widen by the chi-square per degree of freedom when the matches
    // disagree more than their noise model says.
    if (dof > 0 && chi2 > dof) h.belief.cov *= chi2 / dof;
    h.chi2 = chi2;
    const Eigen::Vector3d dprior(x.x() - fr.prior.mean.x(), x.y() - fr.prior.mean.y(),
                                 wrap_angle(x.z() - fr.prior.mean.z()));
    h.prior_distance2 = dprior.dot(prior_info * dprior);
    return;
  }
}

/// A match's strip (an annulus flattened to one) about the ellipse (c, a):
/// unit normal n, offset d and half-width w.
struct Strip {
  Eigen::Vector2d n;
  double d = 0.0, w = 0.0;
};

Strip strip_of(const ScanFrame& fr, const Match& m, const Eigen::Vector2d& c,
               const Eigen::Matrix2d& a) {
  const sectors::Feature& f = fr.feature(m.feature);
  const Vec2 pc{c.x(), c.y()};
  bool on_line = false;
  const Vec2 q = echo_point(f, pc, &on_line);
  Strip st;
  st.w = fr.def.k * fr.sigma_r(m.measured.range_m);
  if (on_line) {
    st.n = {f.normal.x, f.normal.y};
    st.d = dot(f.a, f.normal) + m.measured.range_m;
  } else {
    // An annulus about q, flattened to a strip across the ellipse and
    // widened by the arc's sagitta over the ellipse's extent.
    const Vec2 u = normalized(pc - q);
    st.n = {u.x, u.y};
    st.d = dot(q, u) + m.measured.range_m;
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(a);
    const double extent = 2.0 / std::sqrt(std::max(es.eigenvalues()(0), 1e-18));
    st.w += extent * extent / (8.0 * std::max(m.measured.range_m, 1e-3));
  }
  return st;
}

/// How far a strip lies from the ellipse's centre, in units of the distance
/// at which it would miss the ellipse.
double strip_offset(const Strip& st, const Eigen::Vector2d& c, const Eigen::Matrix2d& a) {
  return std::abs(st.n.dot(c) - st.d) / (st.w + std::sqrt(st.n.dot(a.inverse() * st.n)));
}

/// Relaxed localization: cut the k-sigma ellipse by each match's strip or
/// annulus; the heading follows each bearing as a one-dimensional Kalman
/// update. Matches whose strip misses the ellipse are dropped.
void refine_relaxed(const ScanFrame& fr, Hypothesis& h) {
  const double k = fr.def.k;
  const Belief& prior = fr.prior;
  Eigen::Vector2d c = prior.mean.head<2>();
  Eigen::Matrix2d a = (prior.cov.topLeftCorner<2, 2>() * k * k).inverse();
  double th = prior.mean.z(), var_th = prior.cov(2, 2);
  // The strips nearest the prior cut first, so that one far strip (an
  // object in front of a wall) cannot pull the ellipse away from the
  // strips that agree with the prior.
  std::vector<std::pair<double, std::size_t>> order;
  for (std::size_t i = 0; i < h.matches.size(); ++i)
    order.emplace_back(strip_offset(strip_of(fr, h.matches[i], c, a), c, a), i);
  std::stable_sort(order.begin(), order.end(),
                   [](const auto& x, const auto& y) { return x.first < y.first; });
  std::vector<Match> kept;
  for (const auto& [unused, index] : order) {
    const Match& m = h.matches[index];
    const Vec2 pc{c.x(), c.y()};
    const Strip st = strip_of(fr, m, c, a);
    // A strip that misses the ellipse contradicts the prior: the measured
    // feature is something else (an object the map lacks, in front of the
    // wall and parallel to it, is the common case).
    if (strip_offset(st, c, a) > 1.0) continue;
    kept.push_back(m);
    Eigen::Vector2d c2;
    Eigen::Matrix2d a2;
    enclose_slab_cut(c, a, st.n, st.d, st.w, c2, a2);
    c = c2;
    a = a2;
    // Heading from the bearing, as a one-dimensional Kalman update.
    const double expected =
        predicted_centre(fr.feature(m.feature), pc, fr.map.sonar().max_incidence_rad);
    const double measured_th =
        wrap_angle(expected - (m.measured.bearing_rad - fr.odometry_heading));
    const double vb = std::pow(fr.bearing_sigma(m.feature, m.measured, pc), 2);
    const double gain = var_th / (var_th + vb);
    th = wrap_angle(th + gain * wrap_angle(measured_th - th));
    var_th = (1.0 - gain) * var_th;
  }
  h.matches = std::move(kept);
  h.kind = h.matches.empty() ? LocalizationKind::Failed : LocalizationKind::Relaxed;
  h.belief.mean = {c.x(), c.y(), th};
  h.belief.cov.setZero();
  h.belief.cov.topLeftCorner<2, 2>() = a.inverse() / (k * k);
  h.belief.cov(2, 2) = var_th;
  h.chi2 = 0.0;
  const Eigen::Vector2d dp = c - prior.mean.head<2>();
  h.prior_distance2 = dp.dot(prior.cov.topLeftCorner<2, 2>().inverse() * dp);
}

}  // namespace

Localization SectorLocalizer::localize(const Belief& prior,
                                       const std::vector<MeasuredFeature>& measured,
                                       double odometry_heading, const robot::Scan* scan) const {
  Localization out;
  out.measured = measured;
  out.belief = prior;
  const ScanFrame frame(map_, def_, prior, odometry_heading, scan);
  const Ellipse region = prior.ellipse(def_.k);
  out.candidate_sectors = map_.sectors_in(region);

  const Eigen::Matrix3d prior_info = prior.cov.inverse();
  std::vector<Hypothesis> hyps;
  for (Hypothesis& h : propose(frame, out.candidate_sectors, region.outer_polygon(32), measured)) {
    refine_precise(frame, prior_info, h);
    if (h.kind != LocalizationKind::Precise && !h.matches.empty()) refine_relaxed(frame, h);
    if (h.kind != LocalizationKind::Failed) hyps.push_back(std::move(h));
  }
  std::sort(hyps.begin(), hyps.end(), [](const Hypothesis& x, const Hypothesis& y) {
    if (x.kind != y.kind) return x.kind == LocalizationKind::Precise;
    // More agreeing matches first: every one has passed the residual test.
    if (x.matches.size() != y.matches.size()) return x.matches.size() > y.matches.size();
    return x.score() < y.score();
  });
  out.hypotheses = std::move(hyps);
  if (!out.hypotheses.empty()) {
    const Hypothesis& best = out.hypotheses.front();
    out.kind = best.kind;
    out.belief = best.belief;
    out.matches = best.matches;
  }
  return out;
}

}  // namespace sectornav::nav
