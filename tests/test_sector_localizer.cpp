// The sector localizer: least squares against noise-free synthetic
// measurements, the predicted bearing's gradient against central
// differences, the slab cut against brute-force sampling, outlier
// rejection, and trials on the lab with the simulated robot.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "../nav/src/sector_residuals.hpp"
#include "scenario/scenario.hpp"
#include "sectornav/core/rng.hpp"
#include "sectornav/core/stats.hpp"
#include "sectornav/nav/global_localizer.hpp"
#include "sectornav/nav/localizer.hpp"
#include "sectornav/nav/mcl.hpp"
#include "sectornav/nav/sector_localizer.hpp"
#include "sectornav/sim/sim_robot.hpp"

namespace sectornav::nav {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kInch = 0.0254;

Scenario lab() {
  return load_scenario(std::string(SECTORNAV_SOURCE_DIR) + "/scenarios/paper_lab.yaml");
}

// Exact measurements of two walls and a corner from a known pose: least
// squares recovers the pose from a prior that is off by 10 cm and 4 degrees.
TEST(SectorLocalizer, LeastSquaresRecoversTheExactPose) {
  const Map room({{0, 0}, {4, 0}, {4, 3}, {0, 3}}, {});
  const sectors::SectorMap sm =
      sectors::SectorMap::build(room, SonarDef::limits(0.1, 3.0, 15 * kDeg));
  const Pose2 truth{1.3, 1.1, 0.4};
  const double odom_heading = 0.25;  // the scan's odometry frame differs from the world's
  auto rel = [&](double world_bearing) {
    return wrap_angle(world_bearing - truth.heading_rad + odom_heading);
  };
  std::vector<MeasuredFeature> m(3);
  m[0].range_m = 1.1;  // bottom wall, straight down
  m[0].bearing_rad = rel(-std::numbers::pi / 2);
  m[1].range_m = 1.3;  // left wall
  m[1].bearing_rad = rel(std::numbers::pi);
  m[2].range_m = std::hypot(1.3, 1.1);  // the corner at the origin
  m[2].bearing_rad = rel(bearing(Vec2{-1.3, -1.1}));
  SectorLocalizer loc(sm);
  const Belief prior = Belief::at({1.2, 1.17, 0.4 + 4 * kDeg}, 0.1, 5 * kDeg);
  const Localization r = loc.localize(prior, m, odom_heading);
  ASSERT_EQ(r.kind, LocalizationKind::Precise);
  EXPECT_NEAR(r.belief.mean.x(), truth.x_m, 1e-6);
  EXPECT_NEAR(r.belief.mean.y(), truth.y_m, 1e-6);
  EXPECT_NEAR(wrap_angle(r.belief.mean.z() - truth.heading_rad), 0.0, 1e-6);
  EXPECT_EQ(r.matches.size(), 3u);
  EXPECT_LT(r.belief.ellipse(3).semi_major_m, 0.1);
}

// A wall's region cut on one side (by the wall's end, or a nearer echo
// beside it) is centred off the wall's normal by half of what was cut: its
// bearing gets the corner's noise, and the heading comes from the whole
// region of the other wall while the cut wall's range still fixes the
// position. Taken at a whole wall's noise instead, its bearing is 6 sigma
// off and the residual test drops the match: no precise localization.
TEST(SectorLocalizer, ACutWallRegionGivesACornersBearing) {
  const Map room({{0, 0}, {4, 0}, {4, 3}, {0, 3}}, {});
  const SonarDef sonar = SonarDef::limits(0.1, 3.0, 15 * kDeg);
  const sectors::SectorMap sm = sectors::SectorMap::build(room, sonar);
  const Pose2 truth{1.3, 1.1, 0.4};
  const double odom_heading = 0.25;
  auto rel = [&](double world_bearing) {
    return wrap_angle(world_bearing - truth.heading_rad + odom_heading);
  };
  // A whole wall's region: the beam holds a direction within the incidence
  // limit of the normal, either side.
  const double whole = sonar.beam_half_angle_rad + sonar.max_incidence_rad;
  const auto region = [](double range, double from, double to) {
    MeasuredFeature f;
    f.range_m = range;
    f.bearing_from_rad = wrap_angle(from);
    f.bearing_to_rad = wrap_angle(to);
    f.bearing_rad = wrap_angle(0.5 * (from + to));
    f.readings = 30;
    return f;
  };
  const double down = rel(-std::numbers::pi / 2), left = rel(std::numbers::pi);
  const std::vector<MeasuredFeature> m{
      // The bottom wall, its region cut 20 degrees short of a whole one on
      // one side: its centre 10 degrees off the normal.
      region(1.1, down - whole, down + whole - 20 * kDeg),
      region(1.3, left - whole, left + whole),  // the left wall, whole
  };
  ASSERT_NEAR(m[0].width_rad(), 2 * whole - 20 * kDeg, 1e-9);
  ASSERT_NEAR(m[1].width_rad(), 2 * whole, 1e-9);
  const auto localize = [&](double cut_region_share) {
    LocalizerDef def;
    def.cut_region_share = cut_region_share;
    const SectorLocalizer loc(sm, def);
    return loc.localize(Belief::at({1.25, 1.15, 0.4 + 2 * kDeg}, 0.1, 5 * kDeg), m, odom_heading);
  };
  const auto wall = std::find_if(sm.features().begin(), sm.features().end(),
                                 [](const auto& f) { return f.kind == FeatureKind::Wall; });
  ASSERT_NE(wall, sm.features().end());
  LocalizerDef def;  // as the global localizer refines
  def.cut_region_share = GlobalLocalizerDef{}.cut_region_share;
  EXPECT_EQ(detail::bearing_sigma_at(def, sonar, *wall, m[0], truth.position()),
            def.corner_bearing_sigma_rad)
      << "a region 20 degrees short of a whole wall's";
  EXPECT_EQ(detail::bearing_sigma_at(def, sonar, *wall, m[1], truth.position()),
            def.bearing_sigma_rad)
      << "a whole wall's region";
  const Localization r = localize(def.cut_region_share);
  ASSERT_EQ(r.kind, LocalizationKind::Precise);
  EXPECT_EQ(r.matches.size(), 2u);
  EXPECT_NEAR(r.belief.mean.x(), truth.x_m, 0.01);
  EXPECT_NEAR(r.belief.mean.y(), truth.y_m, 0.01);
  EXPECT_LT(std::abs(wrap_angle(r.belief.mean.z() - truth.heading_rad)), 1.5 * kDeg);
  EXPECT_NE(localize(0.0).kind, LocalizationKind::Precise)
      << "the cut region taken at a whole wall's noise";
}

// The Jacobian's bearing row: the analytic gradient of the predicted centre
// of every feature of the lab, against central differences (1e-6 m) at
// random points of its sectors, away from the kinks (an end reaching the
// incidence limit, the normal's foot leaving the wall) where the two sides
// differ.
TEST(SectorLocalizer, PredictedBearingGradientIsTheCentralDifference) {
  const Scenario sc = lab();
  const sectors::SectorMap sm = sectors::SectorMap::build(sc.map, sc.sonar);
  const double lim = sc.sonar.max_incidence_rad;
  Rng rng(3);
  const Box2 b = sc.map.bounds();
  int checked = 0, moving = 0;
  while (checked < 3000) {
    const Vec2 p{b.min.x + rng.uniform() * (b.max.x - b.min.x),
                 b.min.y + rng.uniform() * (b.max.y - b.min.y)};
    const auto s = sm.locate(p);
    if (!s) continue;
    for (const std::uint32_t id : sm.sectors()[*s].features) {
      const sectors::Feature& f = sm.features()[id];
      const double h = 1e-6;
      const auto c = [&](Vec2 q) { return detail::predicted_centre(f, q, lim); };
      const Vec2 fd{wrap_angle(c({p.x + h, p.y}) - c({p.x - h, p.y})) / (2 * h),
                    wrap_angle(c({p.x, p.y + h}) - c({p.x, p.y - h})) / (2 * h)};
      // Central differences either side: a kink between them is no test.
      const Vec2 left{wrap_angle(c(p) - c({p.x - h, p.y})) / h,
                      wrap_angle(c(p) - c({p.x, p.y - h})) / h};
      const Vec2 right{wrap_angle(c({p.x + h, p.y}) - c(p)) / h,
                       wrap_angle(c({p.x, p.y + h}) - c(p)) / h};
      if (norm(left - right) > 1e-3 * (1.0 + norm(fd))) continue;
      Vec2 g;
      EXPECT_EQ(detail::predicted_centre(f, p, lim, &g), c(p));  // the same value with it
      ASSERT_NEAR(g.x, fd.x, 1e-4 * (1.0 + norm(fd)))
          << "feature " << id << " at " << p.x << "," << p.y;
      ASSERT_NEAR(g.y, fd.y, 1e-4 * (1.0 + norm(fd)))
          << "feature " << id << " at " << p.x << "," << p.y;
      ++checked;
      moving += norm(fd) > 0.05;
    }
  }
  // Both kinds of answer were met: centres that move with the robot and
  // centres held at the normal or the incidence limit.
  EXPECT_GT(moving, 300);
  EXPECT_LT(moving, checked - 300);
}

// An extra region that fits the bearing window of a wall but not the
// geometry (as an unknown obstacle's echo would) is rejected by the residual
// test and does not move the estimate.

// The global localizer's WallView: the centre of a wall's echo region from
// the wall's own frame, against predicted_centre's bearings, at random
// points in front of every wall of the lab (cut by an end or not, the
// nearer end alone), and one cut wall by hand.
TEST(SectorLocalizer, AWallViewsCentreIsThePredictedCentre) {
  const Scenario sc = lab();
  const sectors::SectorMap sm = sectors::SectorMap::build(sc.map, sc.sonar);
  const double lim = sc.sonar.max_incidence_rad;
  Rng rng(5);
  int on_normal = 0, cut = 0, from_an_end = 0;
  for (const sectors::Feature& f : sm.features()) {
    if (f.kind != sectors::FeatureKind::Wall) continue;
    const detail::WallView view(f, lim);
    const double len = norm(f.b - f.a), back = bearing(-f.normal);
    for (int k = 0; k < 400; ++k) {
      // From a wall's length before its start to one past its end, up to
      // the sonar's range in front.
      const double s = (3.0 * rng.uniform() - 1.0) * len, off = 0.01 + 2.5 * rng.uniform();
      const Vec2 p = f.a + view.along() * s + f.normal * off;
      const double c = view.centre(p), expected = detail::predicted_centre(f, p, lim);
      ASSERT_NEAR(wrap_angle(c - expected), 0.0, 1e-12)
          << "wall " << f.id << " at " << s << ", " << off;
      if (c == back)
        ++on_normal;
      else if (std::abs(wrap_angle(c - back)) < lim)
        ++cut;
      else
        ++from_an_end;
    }
  }
  // All three cases were met.
  EXPECT_GT(on_normal, 100);
  EXPECT_GT(cut, 100);
  EXPECT_GT(from_an_end, 100);

  // A wall from (0, 0) to (1, 0) facing +y, seen from (0.9, 1): its end 0.1
  // m beyond the normal's foot cuts the directions at atan(0.1), the other
  // side at the limit: the centre lies (limit - atan 0.1) / 2 clockwise of
  // the normal.
  sectors::Feature w;
  w.kind = sectors::FeatureKind::Wall;
  w.a = {0.0, 0.0};
  w.b = {1.0, 0.0};
  w.normal = {0.0, 1.0};
  const detail::WallView one(w, lim);
  EXPECT_NEAR(one.centre({0.9, 1.0}), -std::numbers::pi / 2 - 0.5 * (lim - std::atan(0.1)), 1e-12);
  EXPECT_EQ(one.centre({0.5, 1.0}), -std::numbers::pi / 2);  // uncut: the normal's exactly
  EXPECT_TRUE(one.foot_on({1.05, 2.0}, 0.1));
  EXPECT_FALSE(one.foot_on({1.15, 2.0}, 0.1));
}
TEST(SectorLocalizer, ResidualTestRejectsAnInconsistentMatch) {
  const Map room({{0, 0}, {4, 0}, {4, 3}, {0, 3}}, {});
  const sectors::SectorMap sm =
      sectors::SectorMap::build(room, SonarDef::limits(0.1, 3.0, 15 * kDeg));
  const Pose2 truth{1.3, 1.1, 0.0};
  std::vector<MeasuredFeature> m(4);
  m[0].range_m = 1.1;
  m[0].bearing_rad = -std::numbers::pi / 2;
  m[1].range_m = 1.3;
  m[1].bearing_rad = std::numbers::pi;
  m[2].range_m = 1.9;  // the top wall
  m[2].bearing_rad = std::numbers::pi / 2;
  m[3].range_m = 2.45;  // "the right wall", but 25 cm short: something stands in front of it
  m[3].bearing_rad = 0.0;
  SectorLocalizer loc(sm);
  const Localization r = loc.localize(Belief::at({1.35, 1.05, 0.03}, 0.15, 5 * kDeg), m, 0.0);
  ASSERT_EQ(r.kind, LocalizationKind::Precise);
  EXPECT_NEAR(r.belief.mean.x(), truth.x_m, 0.01);
  EXPECT_NEAR(r.belief.mean.y(), truth.y_m, 0.01);
  for (const Match& x : r.matches) EXPECT_NE(x.measured.range_m, 2.45);
}

// The expected feature boundaries over the part of a sector inside an
// ellipse hold the range and bearing of every feature seen from sampled
// points of that part (brute force).
TEST(SectorLocalizer, ExpectedFeatureBoundariesHoldSampledPoints) {
  const Scenario sc = lab();
  const sectors::SectorMap sm = sectors::SectorMap::build(sc.map, sc.sonar);
  const Ellipse e{{2.0, 2.4}, 0.35, 0.2, 0.6};
  const Ring clip = e.outer_polygon(32);
  Rng rng(8);
  int checked = 0;
  for (const std::uint32_t s : sm.sectors_in(e)) {
    const sectors::Sector& sector = sm.sectors()[s];
    for (const std::uint32_t f : sector.features) {
      const sectors::ExpectedFeature fb = sm.expected(s, f);
      const sectors::Feature& feat = sm.features()[f];
      for (int k = 0; k < 200; ++k) {
        const Vec2 p{
            sector.bounds.min.x + rng.uniform() * (sector.bounds.max.x - sector.bounds.min.x),
            sector.bounds.min.y + rng.uniform() * (sector.bounds.max.y - sector.bounds.min.y)};
        if (!inside(sector.polygon, p) || !inside_ring(clip, p)) continue;
        if (feat.kind == sectors::FeatureKind::Wall) {
          const double d = dot(p - feat.a, feat.normal);
          EXPECT_GE(d, fb.range_m.lo - 1e-9);
          EXPECT_LE(d, fb.range_m.hi + 1e-9);
        } else {
          const double r = norm(feat.a - p);
          EXPECT_GE(r, fb.range_m.lo - 1e-9);
          EXPECT_LE(r, fb.range_m.hi + 1e-9);
          EXPECT_TRUE(fb.bearing_rad.contains(bearing(feat.a - p)));
        }
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 100);
}

// The enclosing ellipse of an ellipse cut by a slab contains every point of
// the intersection (brute-force sampling) and is smaller than the ellipse.
TEST(SectorLocalizer, SlabCutEnclosesTheIntersection) {
  Rng rng(4);
  for (int trial = 0; trial < 50; ++trial) {
    const double a1 = 0.2 + rng.uniform(), a2 = 0.1 + 0.5 * rng.uniform(), ang = 3 * rng.uniform();
    Eigen::Matrix2d r;
    r << std::cos(ang), -std::sin(ang), std::sin(ang), std::cos(ang);
    const Eigen::Matrix2d a =
        r * Eigen::Vector2d(1 / (a1 * a1), 1 / (a2 * a2)).asDiagonal() * r.transpose();
    const Eigen::Vector2d c(rng.uniform(), rng.uniform());
    const double na = 6.3 * rng.uniform();
    const Eigen::Vector2d n(std::cos(na), std::sin(na));
    const double d = n.dot(c) + (rng.uniform() - 0.5) * a1, w = 0.02 + 0.2 * rng.uniform();
    Eigen::Vector2d c2;
    Eigen::Matrix2d a2m;
    enclose_slab_cut(c, a, n, d, w, c2, a2m);
    EXPECT_GE(a2m.determinant(), a.determinant() * (1 - 1e-9));  // no bigger
    for (int s = 0; s < 2000; ++s) {
      const Eigen::Vector2d x =
          c + Eigen::Vector2d(2 * rng.uniform() - 1, 2 * rng.uniform() - 1) * a1;
      if ((x - c).dot(a * (x - c)) <= 1 && std::abs(n.dot(x) - d) <= w) {
        ASSERT_LE((x - c2).dot(a2m * (x - c2)), 1 + 1e-9);
      }
    }
  }
}

struct TrialStats {
  int trials = 0, precise = 0, relaxed = 0, failed = 0, inside = 0;
  std::vector<double> pos_err, head_err;  // of precise results (of every result for MCL)
  std::vector<double> all_pos_err;        // of every trial
  static double median(std::vector<double> v) { return sectornav::median(std::move(v)); }
};

// Random true poses of the lab in sectors of visibility >= 2, beliefs drawn
// with sigma 6 in and 5 degrees, one simulated scan with 1% range noise.
// `method` is made by name, as the command line and the navigator make it.
TrialStats lab_trials(int n, std::uint64_t seed, bool with_trash_can,
                      const std::string& method = "sectors") {
  const bool mcl = method.rfind("mcl", 0) == 0;
  Scenario sc = lab();
  if (!with_trash_can) sc.world.unknown_obstacles.clear();
  sc.sonar.range_noise_m = 0.0;
  sc.sonar.range_noise_fraction = 0.01;
  sc.sim.seed = seed;
  const sectors::SectorMap sm = sectors::SectorMap::build(sc.map, sc.sonar);
  sim::SimRobot robot(sim_robot_def(sc));
  Rng rng(seed);
  const Box2 b = sc.map.bounds();
  TrialStats st;
  while (st.trials < n) {
    const Pose2 truth{b.min.x + rng.uniform() * (b.max.x - b.min.x),
                      b.min.y + rng.uniform() * (b.max.y - b.min.y), 6.283 * rng.uniform()};
    if (!sc.map.in_free_space(truth.position()) || sc.map.clearance(truth.position()) < 0.22)
      continue;
    if (robot.world().collides(truth)) continue;
    const auto s = sm.locate(truth.position());
    if (!s || sm.sectors()[*s].visibility_number() < 2) continue;
    robot.place(truth);
    const robot::Scan scan = robot::scan(robot);
    const double sxy = 6 * kInch, sh = 5 * kDeg;
    const Pose2 believed{truth.x_m + sxy * rng.normal(), truth.y_m + sxy * rng.normal(),
                         wrap_angle(truth.heading_rad + sh * rng.normal())};
    const Belief prior = Belief::at(believed, sxy, sh);
    MclDef md;
    md.seed = seed + static_cast<std::uint64_t>(st.trials);
    const auto localizer = make_localizer(method, sm, LocalizerDef{}, md);
    EXPECT_EQ(localizer->name(), method);
    const Localization r = localizer->localize(prior, scan);
    ++st.trials;
    if (r.kind == LocalizationKind::Precise) ++st.precise;
    if (r.kind == LocalizationKind::Relaxed) ++st.relaxed;
    if (r.kind == LocalizationKind::Failed) ++st.failed;
    if (r.belief.ellipse(3).contains(truth.position())) ++st.inside;
    st.all_pos_err.push_back(norm(r.belief.pose().position() - truth.position()));
    if (r.kind == LocalizationKind::Precise || mcl) {
      st.pos_err.push_back(norm(r.belief.pose().position() - truth.position()));
      st.head_err.push_back(std::abs(wrap_angle(r.belief.mean.z() - truth.heading_rad)));
    }
  }
  std::printf(
      "%s: %d trials%s: precise %d, relaxed %d, failed %d; median error %.2f in, %.2f deg; "
      "truth inside 3-sigma %.1f%%\n",
      method.c_str(), st.trials, with_trash_can ? " (trash can)" : "", st.precise, st.relaxed,
      st.failed, st.median(st.pos_err) / kInch, st.median(st.head_err) / kDeg,
      100.0 * st.inside / st.trials);
  return st;
}

// The targets: >= 95% precise, median error <= 1 in and <= 1 degree, the
// truth inside the 3-sigma ellipse in >= 95% of trials. Recorded at this
// seed: 98% precise (the rest are sectors whose two features are parallel
// walls, and a squeeze into a corner), 0.22 in, 0.41 degrees, 100% inside.
TEST(SectorLocalizer, LabTrials) {
  const TrialStats st = lab_trials(200, 11, false);
  EXPECT_GE(st.precise, 190);
  EXPECT_LE(st.median(st.pos_err), 1.0 * kInch);
  EXPECT_LE(st.median(st.head_err), 1.0 * kDeg);
  EXPECT_GE(st.inside, 190);
}

// With the lab's trash can (an unknown obstacle) in the world: its echoes
// match no feature, or fail the residual test, and do not pull the estimate
// (recorded: 98.5% precise, 0.22 in, 99.5% inside).
TEST(SectorLocalizer, LabTrialsWithTheTrashCan) {
  const TrialStats st = lab_trials(200, 12, true);
  EXPECT_GE(st.precise, 190);
  EXPECT_LE(st.median(st.pos_err), 1.0 * kInch);
  EXPECT_GE(st.inside, 190);
}

// The EKF baseline with the same data association, on the same trials
// (recorded: 90% precise, 0.32 in, 97% inside).
TEST(SectorLocalizer, EkfBaselineOnTheLab) {
  const TrialStats st = lab_trials(200, 11, false, "ekf");
  EXPECT_GE(st.precise, 170);
  EXPECT_LE(st.median(st.pos_err), 1.0 * kInch);
  EXPECT_GE(st.inside, 190);
}

// The particle filter with both perceptual models (1000 particles), and the
// sector localizer on the same scans and beliefs: every trial counts, relaxed
// results too.
TEST(SectorLocalizer, MclBaselinesOnTheLab) {
  const TrialStats ray = lab_trials(60, 11, false, "mcl-raycast");
  const TrialStats sec = lab_trials(60, 11, false, "mcl");
  const TrialStats ours = lab_trials(60, 11, false);
  std::printf(
      "median position error over all 60 trials: sectors %.2f in, MCL ray cast %.2f in, "
      "MCL sectors %.2f in\n",
      ours.median(ours.all_pos_err) / kInch, ray.median(ray.all_pos_err) / kInch,
      sec.median(sec.all_pos_err) / kInch);
  // Measured: 0.19 in (ray cast) and 0.35 in (sectors); twice that is a
  // regression, not noise (the trials are seeded).
  EXPECT_LE(ray.median(ray.pos_err), 0.4 * kInch);
  EXPECT_LE(sec.median(sec.pos_err), 0.7 * kInch);
  EXPECT_LE(ours.median(ours.all_pos_err), 1.25 * ray.median(ray.all_pos_err));
}

// AMCL's model, the likelihood field, on the same trials: every trial
// counts. Measured: median 1.2 in over all 60 trials (its end points lie
// along the beam's axis, up to 15 degrees off the wall's normal that the
// echo came along), where the sector localizer has 0.2 in.
TEST(SectorLocalizer, LikelihoodFieldMclOnTheLab) {
  const TrialStats field = lab_trials(60, 11, false, "mcl-field");
  const TrialStats ours = lab_trials(60, 11, false);
  std::printf("median position error over all 60 trials: sectors %.2f in, MCL field %.2f in\n",
              ours.median(ours.all_pos_err) / kInch, field.median(field.all_pos_err) / kInch);
  // The prior's sigma is 6 in: the filter must have narrowed it well.
  EXPECT_LE(field.median(field.all_pos_err), 2.5 * kInch);
  EXPECT_LE(ours.median(ours.all_pos_err), field.median(field.all_pos_err));
}

// The field against the brute-force distance to every wall of the lab, at
// random points over its grid and beyond: equal within the distance from a
// point to its cell's centre, and the cap beyond max_distance.
TEST(LikelihoodField, HoldsTheDistanceToTheNearestWall) {
  const Scenario sc = lab();
  const std::vector<Feature> features = extract_features(sc.map);
  const LikelihoodField field(sc.map, 0.02, 0.5, 1.0);
  Rng rng(3);
  const Box2 b = sc.map.bounds().inflated(1.5);
  int near = 0;
  for (int i = 0; i < 20000; ++i) {
    const Vec2 p{b.min.x + rng.uniform() * (b.max.x - b.min.x),
                 b.min.y + rng.uniform() * (b.max.y - b.min.y)};
    double d = 1e300;
    for (const Feature& f : features)
      if (f.kind == FeatureKind::Wall) d = std::min(d, distance_to_segment(p, f.a, f.b));
    const double got = field.distance(p);
    if (d < 0.45) {
      ++near;
      ASSERT_NEAR(got, d, 0.02 * std::sqrt(0.5) + 1e-6) << p.x << ", " << p.y;
    } else if (d > 0.52) {
      ASSERT_EQ(got, field.max_distance_m()) << p.x << ", " << p.y;
    }
  }
  EXPECT_GT(near, 2000);  // the points near walls were many
}

// Global localization from particles spread over a whole room (5000, as
// AMCL's global initialisation), on a scan, a quarter turn and 0.4 m, and a
// second scan, in a room without symmetry (the likelihood field cannot tell
// a rectangular room from itself turned by 90 or 180 degrees: every end
// point lies on some wall). Seeded: recorded 5 of 10 trials within 0.1 m,
// all five 1 to 15 degrees off in heading (an end point along the beam's
// axis stays near a wall heard at normal incidence for any axis within the
// beam's half angle: the field barely constrains the heading).
TEST(Mcl, GlobalLocalizationFromUniformParticles) {
  Scenario sc = lab();
  sc.world.unknown_obstacles.clear();
  sc.map = Map({{0, 0}, {6, 0}, {6, 2.5}, {3.5, 4}, {0, 3}}, {{{1.5, 1}, {1.5, 1.4}, {1, 1.2}}});
  const sectors::SectorMap sm = sectors::SectorMap::build(sc.map, sc.sonar);
  sim::SimRobot robot(sim_robot_def(sc));
  const LikelihoodField field(sm.features());
  Rng rng(21);
  const Box2 b = sc.map.bounds();
  int found = 0, trials = 0;
  while (trials < 10) {
    const Pose2 truth{b.min.x + rng.uniform() * (b.max.x - b.min.x),
                      b.min.y + rng.uniform() * (b.max.y - b.min.y), 6.283 * rng.uniform()};
    if (!sc.map.in_free_space(truth.position()) || sc.map.clearance(truth.position()) < 0.6)
      continue;
    const double turn = 1.5708, forward = 0.4;
    const double h = wrap_angle(truth.heading_rad + turn);
    const Pose2 moved{truth.x_m + forward * std::cos(h), truth.y_m + forward * std::sin(h), h};
    if (sc.map.clearance(moved.position()) < 0.25 || robot.world().collides(moved)) continue;
    ++trials;
    robot.place(truth);
    const robot::Scan first = robot::scan(robot);
    robot.place(moved);
    const robot::Scan second = robot::scan(robot);
    MclDef md;
    md.model = MclDef::Model::LikelihoodField;
    md.particles = 5000;
    md.seed = 100 + static_cast<std::uint64_t>(trials);
    Mcl filter(sm, md, &field);
    const Localization r =
        filter.localize_global(sc.map, {first, second}, {OdometryStep{turn, forward, 0.0}}, {});
    const double pe = norm(r.belief.pose().position() - moved.position());
    const double he = std::abs(wrap_angle(r.belief.mean.z() - moved.heading_rad));
    std::printf("trial %d: %s, error %.3f m, %.2f deg\n", trials, kind_name(r.kind), pe, he / kDeg);
    if (pe <= 0.1) {
      ++found;
      EXPECT_LE(he, 20 * kDeg);
    }
  }
  EXPECT_GE(found, 4);
}

// The kind of a particle filter's result against hand-made covariances: the
// position fixed in both directions, in one (along a rotated axis too), in
// none.
TEST(Mcl, KindSaysInHowManyDirectionsTheScanFixedThePosition) {
  const Eigen::Matrix3d prior = Eigen::Vector3d(0.04, 0.01, 0.01).asDiagonal();
  auto post = [](double a, double b, double angle) {
    Eigen::Matrix3d c = Eigen::Matrix3d::Identity() * 1e-4;
    const Eigen::Rotation2Dd r(angle);
    c.topLeftCorner<2, 2>() =
        r.matrix() * Eigen::Vector2d(a, b).asDiagonal() * r.matrix().transpose();
    return c;
  };
  EXPECT_EQ(mcl_kind(prior, post(1e-4, 1e-4, 0.0)), LocalizationKind::Precise);
  // Halved sigma in x (0.2 -> 0.1 m) and in y (0.1 -> 0.05 m): just fixed.
  EXPECT_EQ(mcl_kind(prior, post(0.0099, 0.0024, 0.0)), LocalizationKind::Precise);
  EXPECT_EQ(mcl_kind(prior, post(1e-4, 0.012, 0.0)), LocalizationKind::Relaxed);
  EXPECT_EQ(mcl_kind(prior, post(1e-4, 0.05, 0.0)), LocalizationKind::Relaxed);
  // Tight along the diagonal, spread across it (a wall at 45 degrees).
  EXPECT_EQ(mcl_kind(prior, post(1e-4, 0.03, 0.7854)), LocalizationKind::Relaxed);
  EXPECT_EQ(mcl_kind(prior, prior), LocalizationKind::Failed);
  EXPECT_EQ(mcl_kind(prior, post(0.03, 0.008, 0.0)), LocalizationKind::Failed);
}

// Between the corridor's alcoves the sonar hears only the two parallel side
// walls: the particle filter fixes the position across the corridor, not
// along it, as the sector localizer does (relaxed); near the end wall both.
TEST(Mcl, TwoParallelWallsGiveARelaxedResultAndAnAlcoveAPreciseOne) {
  Scenario sc = load_scenario(std::string(SECTORNAV_SOURCE_DIR) + "/scenarios/long_corridor.yaml");
  sc.sim.seed = 5;
  const sectors::SectorMap sm = sectors::SectorMap::build(sc.map, sc.sonar);
  sim::SimRobot robot(sim_robot_def(sc));
  SectorLocalizer loc(sm);
  for (const auto& [truth, expected] :
       {std::pair{Pose2{8.0, 0.7, 0.3}, LocalizationKind::Relaxed},
        std::pair{Pose2{15.1, 0.5, 0.3}, LocalizationKind::Precise}}) {
    robot.place(truth);
    const robot::Scan scan = robot::scan(robot);
    const Belief prior =
        Belief::at({truth.x_m + 0.08, truth.y_m - 0.06, truth.heading_rad}, 0.15, 5 * kDeg);
    for (const auto model : {MclDef::Model::RayCast, MclDef::Model::Sectors}) {
      MclDef md;
      md.model = model;
      Mcl filter(sm, md);
      const Localization r = filter.localize(prior, scan);
      EXPECT_EQ(r.kind, expected) << "MCL model " << static_cast<int>(model) << " at x "
                                  << truth.x_m;
      EXPECT_LT(std::abs(r.belief.mean.y() - truth.y_m), 0.05);  // across the corridor
    }
    EXPECT_EQ(loc.localize(prior, scan).kind, expected) << "sector localizer at x " << truth.x_m;
  }
}

// In a corridor, beside a box the map lacks whose face is parallel to the
// upper wall 0.4 m above the robot: that echo fits the upper wall's strip
// only 0.8 m from where the lower wall puts the robot. The relaxed
// localization cuts the strip nearest the prior first and drops the one that
// then misses the ellipse, in either order of the measurements; without
// the box's echo it gives the same position.
TEST(SectorLocalizer, AStripThatMissesThePriorsEllipseIsDropped) {
  const Map corridor({{0, 0}, {10, 0}, {10, 2}, {0, 2}}, {});
  const sectors::SectorMap sm =
      sectors::SectorMap::build(corridor, SonarDef::limits(0.15, 2.5, 15 * kDeg));
  const Pose2 truth{5.0, 0.8, 0.0};
  MeasuredFeature lower, box;
  lower.range_m = 0.8;
  lower.bearing_rad = -std::numbers::pi / 2;
  box.range_m = 0.4;  // "the upper wall", 0.8 m short
  box.bearing_rad = std::numbers::pi / 2;
  // The prior of a robot that drove a while: wide across the corridor.
  Belief prior = Belief::at({5.0, 0.9, 0.0}, 0.05, 3 * kDeg);
  prior.cov(1, 1) = 0.25 * 0.25;
  SectorLocalizer loc(sm);
  const Localization alone = loc.localize(prior, {lower}, 0.0);
  ASSERT_EQ(alone.kind, LocalizationKind::Relaxed);
  EXPECT_NEAR(alone.belief.mean.y(), truth.y_m, 0.03);
  for (const auto& m :
       {std::vector<MeasuredFeature>{lower, box}, std::vector<MeasuredFeature>{box, lower}}) {
    const Localization r = loc.localize(prior, m, 0.0);
    ASSERT_EQ(r.kind, LocalizationKind::Relaxed);
    EXPECT_NEAR(r.belief.mean.y(), alone.belief.mean.y(), 1e-9);
    EXPECT_NEAR(r.belief.ellipse(3).semi_minor_m, alone.belief.ellipse(3).semi_minor_m, 1e-9);
    for (const Match& x : r.matches) EXPECT_NE(x.measured.range_m, 0.4);
  }
}

}  // namespace
// The factory knows exactly the listed methods, each under its own name, and
// names the known ones when it is asked for another.
TEST(Localizer, TheFactoryMakesEveryListedMethodByName) {
  const Scenario sc = lab();
  const sectors::SectorMap sm = sectors::SectorMap::build(sc.map, sc.sonar);
  ASSERT_EQ(localizer_names().size(), 5u);
  for (const std::string& name : localizer_names())
    EXPECT_EQ(make_localizer(name, sm, LocalizerDef{}, MclDef{})->name(), name);
  try {
    make_localizer("magic", sm, LocalizerDef{}, MclDef{});
    ADD_FAILURE() << "an unknown method was made";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(
        std::string(e.what()).find("'magic' (expected sectors, ekf, mcl, mcl-raycast, mcl-field)"),
        std::string::npos)
        << e.what();
  }
}

}  // namespace sectornav::nav
