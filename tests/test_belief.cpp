// The belief and the odometry motion model: the ellipse against its
// covariance, the mean against exact composition, the Jacobians against
// finite differences, and the default noise against the simulator's default
// slip (the truth inside the 3-sigma ellipse in >= 97% of steps).

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "scenario/scenario.hpp"
#include "sectornav/core/rng.hpp"
#include "sectornav/nav/belief.hpp"
#include "sectornav/sim/sim_robot.hpp"

namespace sectornav::nav {
namespace {

TEST(Belief, EllipseOfACovariance) {
  Eigen::Matrix2d c;
  c << 4.0, 0.0, 0.0, 1.0;
  const Ellipse e = sigma_ellipse(c, {1, 2}, 3.0);
  EXPECT_NEAR(e.semi_major_m, 6.0, 1e-12);
  EXPECT_NEAR(e.semi_minor_m, 3.0, 1e-12);
  EXPECT_NEAR(std::abs(std::cos(e.angle_rad)), 1.0, 1e-12);
  // Rotated by 30 degrees: R diag(4, 1) R^T.
  const double a = std::numbers::pi / 6;
  Eigen::Matrix2d r;
  r << std::cos(a), -std::sin(a), std::sin(a), std::cos(a);
  const Ellipse f = sigma_ellipse(r * c * r.transpose(), {0, 0}, 1.0);
  EXPECT_NEAR(f.semi_major_m, 2.0, 1e-12);
  EXPECT_NEAR(std::abs(wrap_angle(2 * (f.angle_rad - a))), 0.0, 1e-9);
}

TEST(Belief, MeanFollowsTheOdometryIncrementExactly) {
  const Pose2 a{1.0, 2.0, 0.3}, b{1.7, 2.9, -2.5};
  Belief x = Belief::at({5.0, -1.0, 1.2}, 0.1, 0.05);
  propagate(x, odometry_step(a, b), MotionModelDef{});
  // The same increment in the belief's frame.
  const Vec2 d = rotated(b.position() - a.position(), 1.2 - 0.3);
  EXPECT_NEAR(x.mean.x(), 5.0 + d.x, 1e-12);
  EXPECT_NEAR(x.mean.y(), -1.0 + d.y, 1e-12);
  EXPECT_NEAR(wrap_angle(x.mean.z() - (1.2 + wrap_angle(b.heading_rad - a.heading_rad))), 0.0,
              1e-12);
  // Backwards motion keeps its sign.
  const OdometryStep back = odometry_step({0, 0, 0}, {-0.5, 0, 0});
  EXPECT_NEAR(back.trans_m, -0.5, 1e-12);
  EXPECT_NEAR(back.rot1_rad, 0.0, 1e-12);
  EXPECT_NEAR(back.rot2_rad, 0.0, 1e-12);
}

// The covariance update G S G^T + V M V^T: G and V against finite differences
// of the mean update.
TEST(Belief, JacobiansMatchFiniteDifferences) {
  const OdometryStep s{0.2, 0.8, -0.4};
  auto f = [&](const Eigen::Vector3d& x, const Eigen::Vector3d& u) {
    Belief b;
    b.mean = x;
    propagate(b, {u(0), u(1), u(2)}, MotionModelDef{0, 0, 0, 0});
    return b.mean;
  };
  const Eigen::Vector3d x0(1.0, -2.0, 0.7), u0(s.rot1_rad, s.trans_m, s.rot2_rad);
  // With S = I and no control noise, the new covariance is G G^T.
  Belief b;
  b.mean = x0;
  b.cov = Eigen::Matrix3d::Identity();
  propagate(b, s, MotionModelDef{0, 0, 0, 0});
  Eigen::Matrix3d g, v;
  const double h = 1e-6;
  for (int k = 0; k < 3; ++k) {
    Eigen::Vector3d dx = Eigen::Vector3d::Zero(), du = Eigen::Vector3d::Zero();
    dx(k) = h;
    du(k) = h;
    g.col(k) = (f(x0 + dx, u0) - f(x0 - dx, u0)) / (2 * h);
    v.col(k) = (f(x0, u0 + du) - f(x0, u0 - du)) / (2 * h);
  }
  EXPECT_LT((b.cov - g * g.transpose()).norm(), 1e-6);
  // With S = 0 and unit control noise the covariance is V V^T.
  Belief c;
  c.mean = x0;
  const double t2 = s.trans_m * s.trans_m;
  // Choose alphas so that M = I: a1 r^2 + a2 t^2 = 1 for both rotations needs r1 = r2;
  const OdometryStep sym{0.3, 0.8, 0.3};
  const double r2 = 0.09;
  MotionModelDef m{1.0 / (2 * r2), 1.0 / (2 * t2), 1.0 / (2 * t2), 1.0 / (4 * r2)};
  propagate(c, sym, m);
  const Eigen::Vector3d u1(sym.rot1_rad, sym.trans_m, sym.rot2_rad);
  for (int k = 0; k < 3; ++k) {
    Eigen::Vector3d du = Eigen::Vector3d::Zero();
    du(k) = h;
    v.col(k) = (f(x0, u1 + du) - f(x0, u1 - du)) / (2 * h);
  }
  EXPECT_LT((c.cov - v * v.transpose()).norm(), 1e-6);
}

// Long random drives of the simulated AmigoBot with its default slip: the
// belief propagated from odometry with the default model contains the true
// position in its 3-sigma ellipse in >= 97% of steps.
TEST(Belief, DefaultModelBoundsTheSimulatorsDefaultSlip) {
  const Scenario sc = parse_scenario(R"(units: m
map: {boundary: [[0,0],[40,0],[40,40],[0,40]]}
robot: {start: [20, 20, 0], goal: [30, 30]}
sonar: {min_range: 0.1, max_range: 3, max_incidence: 15}
)",
                                     "hall.yaml");
  int steps = 0, inside = 0;
  double mahalanobis2 = 0.0;
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    Scenario s = sc;
    s.sim.seed = seed;
    sim::SimRobot robot(sim_robot_def(s));
    Rng rng(100 + seed);
    Belief b = Belief::at(s.robot.start, 0.001, 0.001);
    MotionTracker tracker(s.motion, robot.odometry().pose);
    double v = 0, w = 0;
    for (int k = 0; k < 300 * 20; ++k) {  // 300 s at 20 Hz
      if (k % 40 == 0) {                  // a new random command every 2 s
        v = -0.2 + 0.8 * rng.uniform();
        w = -1.2 + 2.4 * rng.uniform();
        const Pose2 t = robot.true_pose();
        const Vec2 to_centre = Vec2{20, 20} - t.position();
        if (norm(to_centre) > 12.0) {  // head back to the middle
          v = 0.4;
          w = 1.5 * wrap_angle(bearing(to_centre) - t.heading_rad);
        }
      }
      robot.command_velocity(v, w);
      robot.wait_until(robot.now() + 0.05);
      tracker.update(b, robot.odometry().pose);
      if (k % 20 == 19) {  // every second
        tracker.flush(b, robot.odometry().pose);
        const Vec2 t = robot.true_pose().position();
        ++steps;
        if (b.ellipse(3.0).contains(t)) ++inside;
        const Eigen::Vector2d d(t.x - b.mean.x(), t.y - b.mean.y());
        mahalanobis2 += d.dot(b.cov.topLeftCorner<2, 2>().ldlt().solve(d));
      }
    }
  }
  const double rate = static_cast<double>(inside) / steps;
  std::printf(
      "truth inside the 3-sigma ellipse in %.1f%% of %d steps; mean squared "
      "Mahalanobis distance %.2f (2 if the model were exact)\n",
      100 * rate, steps, mahalanobis2 / steps);
  EXPECT_GE(rate, 0.97);
  // Not conservative by much either: a sigma twice too big would give 0.5
  // (measured: 1.03).
  EXPECT_GT(mahalanobis2 / steps, 0.5);
}

// Two independent estimates of a pose: their product is the weighted mean
// with the summed information (analytic for diagonal covariances), the
// heading averaged across the wrap at pi; estimates that disagree beyond
// the chi-square test leave the fix as it was. Against a Monte Carlo
// reference: the fused mean of n noisy fixes of one pose has the variance
// the fused covariance says.
TEST(Belief, FusingTwoEstimatesMultipliesTheirGaussians) {
  Belief a = Belief::at({1.0, 2.0, std::numbers::pi - 0.02}, 0.04, 0.1);
  Belief b = Belief::at({1.03, 1.96, -std::numbers::pi + 0.04}, 0.02, 0.05);
  Belief f = b;
  ASSERT_TRUE(fuse_agreeing(a, f));
  // Weights by information: x: (1/16 * 1.0 + 1/4 * 1.03) / (1/16 + 1/4).
  EXPECT_NEAR(f.mean.x(), (1.0 / 16 + 1.03 / 4) / (1.0 / 16 + 1.0 / 4), 1e-12);
  EXPECT_NEAR(f.mean.y(), (2.0 / 16 + 1.96 / 4) / (1.0 / 16 + 1.0 / 4), 1e-12);
  EXPECT_NEAR(f.cov(0, 0), 0.04 * 0.04 * 0.02 * 0.02 / (0.04 * 0.04 + 0.02 * 0.02), 1e-15);
  // Headings pi - 0.02 and -pi + 0.04 (0.06 apart across the wrap), weights 1 : 4.
  EXPECT_NEAR(wrap_angle(f.mean.z() - (std::numbers::pi - 0.02 + 0.8 * 0.06)), 0.0, 1e-12);
  EXPECT_NEAR(f.cov(2, 2), 0.01 * 0.0025 / (0.01 + 0.0025), 1e-15);

  // 0.3 m apart with centimetre sigmas: not the same pose; the fix stays.
  Belief far = Belief::at({1.3, 2.0, std::numbers::pi - 0.02}, 0.04, 0.1);
  Belief g = b;
  EXPECT_FALSE(fuse_agreeing(far, g));
  EXPECT_EQ(g.mean, b.mean);
  EXPECT_EQ(g.cov, b.cov);

  // n fixes of the true pose, each with its own noise, fused in turn: the
  // spread of the result over many repetitions is the fused covariance
  // (over the repetitions where every step agreed; one that did not starts
  // afresh from its fix, with the fix's covariance).
  Rng rng(7);
  const int n = 5, reps = 4000;
  const double sigma = 0.045;
  double sum2 = 0.0;
  int fused_all = 0;
  for (int r = 0; r < reps; ++r) {
    Belief est = Belief::at({rng.normal() * sigma, rng.normal() * sigma, 0.0}, sigma, 0.05);
    bool all = true;
    for (int i = 1; i < n; ++i) {
      Belief fix = Belief::at({rng.normal() * sigma, rng.normal() * sigma, 0.0}, sigma, 0.05);
      all = fuse_agreeing(est, fix) && all;
      est = fix;
    }
    if (!all) continue;
    ++fused_all;
    EXPECT_NEAR(est.cov(0, 0), sigma * sigma / n, 1e-12);
    sum2 += est.mean.x() * est.mean.x();
  }
  EXPECT_GE(fused_all, reps * 95 / 100);  // 99 % agree per step
  EXPECT_NEAR(sum2 / fused_all / (sigma * sigma / n), 1.0, 0.1);
}

}  // namespace
}  // namespace sectornav::nav
