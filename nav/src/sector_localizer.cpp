#include "sectornav/nav/sector_localizer.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>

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
  return localize(prior, extract_features(scan, def_.rcd), scan.start.heading_rad);
}

Localization SectorLocalizer::localize(const Belief& prior,
                                       const std::vector<MeasuredFeature>& measured,
                                       double odometry_heading) const {
  Localization out;
  out.measured = measured;
  out.belief = prior;
  const double k = def_.k;
  const Ellipse region = prior.ellipse(k);
  const Ring region_poly = region.outer_polygon(32);
  const double sigma_th = prior.heading_sigma_rad();
  const Vec2 p0{prior.mean.x(), prior.mean.y()};
  const auto& features = map_.features();
  out.candidate_sectors = map_.sectors_in(region);
  auto sigma_r = [&](double r) { return def_.range_sigma_m + def_.range_sigma_fraction * r; };

  // Hypotheses keyed by their match set: sectors that agree share one.
  std::map<std::vector<std::pair<std::size_t, std::uint32_t>>, Hypothesis> by_matches;
  for (const std::uint32_t s : out.candidate_sectors) {
    const sectors::Sector& sector = map_.sectors()[s];
    if (sector.features.empty()) continue;
    Ring part = clip_convex(sector.polygon.outer, region_poly);
    if (part.size() < 3) part = sector.polygon.outer;
    // The best measured feature for each of the sector's features.
    std::map<std::uint32_t, std::pair<double, std::size_t>> best;
    for (const std::uint32_t f : sector.features) {
      const sectors::ExpectedFeature fb = map_.expected(s, f, &part);
      const sectors::Feature& feat = features[f];
      const Vec2 q = echo_point(feat, p0);
      const double pred_r = norm(q - p0);
      for (std::size_t m = 0; m < measured.size(); ++m) {
        const MeasuredFeature& mf = measured[m];
        const double tol_r = k * sigma_r(mf.range_m);
        if (mf.range_m < fb.range_m.lo - tol_r || mf.range_m > fb.range_m.hi + tol_r) continue;
        const double world_bearing = prior.mean.z() + (mf.bearing_rad - odometry_heading);
        // A corner is not heard over more bearings than its beam holds it.
        if (feat.kind == FeatureKind::Corner &&
            mf.width_rad() > widest_region(feat, map_.sonar(), def_.rcd))
          continue;
        const double sb = bearing_sigma_at(def_, map_.sonar(), feat, mf, p0);
        const double tol_b = k * std::hypot(sigma_th, sb);
        if (angle_gap(fb.bearing_rad, world_bearing) > tol_b) continue;
        const double pred_b = predicted_centre(feat, p0, map_.sonar().max_incidence_rad);
        // Squared Mahalanobis distance of the innovation: the prediction
        // from the prior mean is as uncertain as the prior's position along
        // the constraint (and, for a corner's bearing, across it).
        const Vec2 dir = constraint_direction(feat, p0);
        const Eigen::Vector2d along(dir.x, dir.y);
        const Eigen::Vector2d across(-along.y(), along.x());
        const Eigen::Matrix2d pos_cov = prior.cov.topLeftCorner<2, 2>();
        const double var_r = std::pow(sigma_r(mf.range_m), 2) + along.dot(pos_cov * along);
        double var_b = sigma_th * sigma_th + sb * sb;
        if (feat.kind == FeatureKind::Corner)
          var_b += across.dot(pos_cov * across) / std::max(pred_r * pred_r, 1e-6);
        const double score = std::pow(mf.range_m - pred_r, 2) / var_r +
                             std::pow(wrap_angle(world_bearing - pred_b), 2) / var_b;
        auto it = best.find(f);
        if (it == best.end() || score < it->second.first) best[f] = {score, m};
      }
    }
    // A measured feature goes to one map feature only: the best-scoring.
    std::map<std::size_t, std::pair<double, std::uint32_t>> owner;
    for (const auto& [f, sm] : best) {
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

  const Eigen::Matrix3d prior_info = prior.cov.inverse();
  std::vector<Hypothesis> hyps;
  for (auto& [key, h0] : by_matches) {
    Hypothesis h = h0;
    // Precise: least squares, dropping the worst match while the residuals
    // fail the chi-square test.
    while (h.matches.size() >= 2) {
      bool independent = false;
      for (std::size_t i = 0; i < h.matches.size() && !independent; ++i)
        for (std::size_t j = i + 1; j < h.matches.size() && !independent; ++j)
          independent = std::abs(cross(constraint_direction(features[h.matches[i].feature], p0),
                                       constraint_direction(features[h.matches[j].feature], p0))) >=
                        def_.min_independence;
      if (!independent) break;
      Eigen::Vector3d x = prior.mean;
      Eigen::Matrix3d jtj;
      Residuals res;
      bool ok = true;
      for (int it = 0; it < 15; ++it) {
        res = {};
        for (const Match& m : h.matches)
          add_match(
              res, features[m.feature], x, m.measured.range_m,
              m.measured.bearing_rad - odometry_heading, sigma_r(m.measured.range_m),
              bearing_sigma_at(def_, map_.sonar(), features[m.feature], m.measured, {x.x(), x.y()}),
              map_.sonar().max_incidence_rad);
        jtj.setZero();
        Eigen::Vector3d jtr = Eigen::Vector3d::Zero();
        for (std::size_t i = 0; i < res.r.size(); ++i) {
          jtj += res.j[i].transpose() * res.j[i];
          jtr += res.j[i].transpose() * res.r[i];
        }
        if (std::abs(jtj.determinant()) < 1e-12) {
          ok = false;
          break;
        }
        const Eigen::Vector3d dx = -jtj.ldlt().solve(jtr);
        x += dx;
        x.z() = wrap_angle(x.z());
        if (dx.head<2>().norm() < 1e-7 && std::abs(dx.z()) < 1e-7) break;
      }
      if (!ok) break;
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
      if (chi2 > chi2_quantile(std::max(dof, 1), def_.chi2_quantile)) {
        h.matches.erase(h.matches.begin() + static_cast<long>(worst));
        continue;
      }
      h.kind = LocalizationKind::Precise;
      h.belief.mean = x;
      h.belief.cov = jtj.inverse();
      // Widen by the chi-square per degree of freedom when the matches
      // disagree more than their noise model says.
      if (dof > 0 && chi2 > dof) h.belief.cov *= chi2 / dof;
      h.chi2 = chi2;
      const Eigen::Vector3d dprior(x.x() - prior.mean.x(), x.y() - prior.mean.y(),
                                   wrap_angle(x.z() - prior.mean.z()));
      h.prior_distance2 = dprior.dot(prior_info * dprior);
      break;
    }
    if (h.kind != LocalizationKind::Precise && !h.matches.empty()) {
      // Relaxed: cut the k-sigma ellipse by each match's strip or annulus.
      Eigen::Vector2d c = prior.mean.head<2>();
      Eigen::Matrix2d a = (prior.cov.topLeftCorner<2, 2>() * k * k).inverse();
      double th = prior.mean.z(), var_th = prior.cov(2, 2);
      // Each match's strip (or annulus flattened to one) about the ellipse (c, a).
      struct Strip {
        Eigen::Vector2d n;
        double d = 0.0, w = 0.0;
      };
      const auto strip_of = [&](const Match& m, const Eigen::Vector2d& c,
                                const Eigen::Matrix2d& a) {
        const sectors::Feature& f = features[m.feature];
        const Vec2 pc{c.x(), c.y()};
        bool on_line = false;
        const Vec2 q = echo_point(f, pc, &on_line);
        Strip st;
        st.w = k * sigma_r(m.measured.range_m);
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
      };
      // How far a strip lies from the ellipse's centre, in units of the
      // distance at which it would miss the ellipse.
      const auto offset = [](const Strip& st, const Eigen::Vector2d& c, const Eigen::Matrix2d& a) {
        return std::abs(st.n.dot(c) - st.d) / (st.w + std::sqrt(st.n.dot(a.inverse() * st.n)));
      };
      // The strips nearest the prior cut first, so that one far strip (an
      // object in front of a wall) cannot pull the ellipse away from the
      // strips that agree with the prior.
      std::vector<std::pair<double, std::size_t>> order;
      for (std::size_t i = 0; i < h.matches.size(); ++i)
        order.emplace_back(offset(strip_of(h.matches[i], c, a), c, a), i);
      std::stable_sort(order.begin(), order.end(),
                       [](const auto& x, const auto& y) { return x.first < y.first; });
      std::vector<Match> kept;
      for (const auto& [unused, index] : order) {
        const Match& m = h.matches[index];
        const sectors::Feature& f = features[m.feature];
        const Vec2 pc{c.x(), c.y()};
        const Strip st = strip_of(m, c, a);
        const Eigen::Vector2d n = st.n;
        const double d = st.d, w = st.w;
        // A strip that misses the ellipse contradicts the prior: the
        // measured feature is something else (an object the map lacks, in
        // front of the wall and parallel to it, is the common case).
        if (offset(st, c, a) > 1.0) continue;
        kept.push_back(m);
        Eigen::Vector2d c2;
        Eigen::Matrix2d a2;
        enclose_slab_cut(c, a, n, d, w, c2, a2);
        c = c2;
        a = a2;
        // Heading from the bearing, as a one-dimensional Kalman update.
        const double expected = predicted_centre(f, pc, map_.sonar().max_incidence_rad);
        const double measured_th =
            wrap_angle(expected - (m.measured.bearing_rad - odometry_heading));
        const double vb = std::pow(bearing_sigma_at(def_, map_.sonar(), f, m.measured, pc), 2);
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
