#include "sectornav/nav/belief.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace sectornav::nav {

Belief Belief::at(const Pose2& p, double sxy, double sh) {
  Belief b;
  b.mean = {p.x_m, p.y_m, p.heading_rad};
  b.cov = Eigen::Vector3d(sxy * sxy, sxy * sxy, sh * sh).asDiagonal();
  return b;
}

bool fuse_agreeing(const Belief& estimate, Belief& fix) {
  Eigen::Vector3d d = estimate.mean - fix.mean;
  d.z() = wrap_angle(d.z());
  const Eigen::Matrix3d s = estimate.cov + fix.cov;
  if (!(d.dot(s.ldlt().solve(d)) < 11.34)) return false;  // 99 % of chi-square, 3 dof
  const Eigen::Matrix3d gain = fix.cov * s.inverse();
  fix.mean = fix.mean + gain * d;
  fix.mean.z() = wrap_angle(fix.mean.z());
  fix.cov = (Eigen::Matrix3d::Identity() - gain) * fix.cov;
  return true;
}

Ellipse sigma_ellipse(const Eigen::Matrix2d& cov, Vec2 center, double k) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(0.5 * (cov + cov.transpose()));
  const Eigen::Vector2d ev = es.eigenvalues().cwiseMax(0.0);  // ascending
  const Eigen::Vector2d major = es.eigenvectors().col(1);
  Ellipse e;
  e.center = center;
  e.semi_major_m = k * std::sqrt(ev(1));
  e.semi_minor_m = k * std::sqrt(ev(0));
  e.angle_rad = std::atan2(major.y(), major.x());
  return e;
}

Ellipse Belief::ellipse(double k) const {
  return sigma_ellipse(cov.topLeftCorner<2, 2>(), {mean.x(), mean.y()}, k);
}

OdometryStep odometry_step(const Pose2& a, const Pose2& b) {
  OdometryStep s;
  const double dx = b.x_m - a.x_m, dy = b.y_m - a.y_m;
  const double d = std::hypot(dx, dy);
  const double dth = wrap_angle(b.heading_rad - a.heading_rad);
  if (d < 1e-9) {
    s.rot2_rad = dth;
    return s;
  }
  double dir = wrap_angle(std::atan2(dy, dx) - a.heading_rad);
  s.trans_m = d;
  if (std::abs(dir) > 0.5 * std::numbers::pi) {  // backwards
    dir = wrap_angle(dir + std::numbers::pi);
    s.trans_m = -d;
  }
  s.rot1_rad = dir;
  s.rot2_rad = wrap_angle(dth - dir);
  return s;
}

void propagate(Belief& b, const OdometryStep& s, const MotionModelDef& m) {
  const double th = b.mean.z() + s.rot1_rad;
  const double c = std::cos(th), sn = std::sin(th);
  Eigen::Matrix3d g = Eigen::Matrix3d::Identity();
  g(0, 2) = -s.trans_m * sn;
  g(1, 2) = s.trans_m * c;
  Eigen::Matrix3d v;
  v << -s.trans_m * sn, c, 0.0,  //
      s.trans_m * c, sn, 0.0,    //
      1.0, 0.0, 1.0;
  const double r1 = s.rot1_rad * s.rot1_rad, r2 = s.rot2_rad * s.rot2_rad,
               t = s.trans_m * s.trans_m;
  const Eigen::Vector3d noise(m.alpha1 * r1 + m.alpha2 * t, m.alpha3 * t + m.alpha4 * (r1 + r2),
                              m.alpha1 * r2 + m.alpha2 * t);
  b.mean.x() += s.trans_m * c;
  b.mean.y() += s.trans_m * sn;
  b.mean.z() = wrap_angle(b.mean.z() + s.rot1_rad + s.rot2_rad);
  b.cov = g * b.cov * g.transpose() + v * noise.asDiagonal() * v.transpose();
}

MotionTracker::MotionTracker(const MotionModelDef& model, const Pose2& odometry, double segment_m,
                             double segment_rad)
    : model_(model), last_(odometry), segment_m_(segment_m), segment_rad_(segment_rad) {}

void MotionTracker::update(Belief& b, const Pose2& odometry) {
  const double d = std::hypot(odometry.x_m - last_.x_m, odometry.y_m - last_.y_m);
  const double a = std::abs(wrap_angle(odometry.heading_rad - last_.heading_rad));
  if (d < segment_m_ && a < segment_rad_) return;
  propagate(b, odometry_step(last_, odometry), model_);
  last_ = odometry;
}

void MotionTracker::turned(Belief& b, double angle_rad, const Pose2& odometry) {
  // The end pose alone would show only what the turn left over (a full turn
  // looks like none); the model's noise grows with all of it.
  const int n = std::max(1, static_cast<int>(std::ceil(std::abs(angle_rad) / segment_rad_)));
  for (int i = 0; i < n; ++i) propagate(b, OdometryStep{angle_rad / n, 0.0, 0.0}, model_);
  b.mean.z() = wrap_angle(b.mean.z());
  last_ = odometry;
}

void MotionTracker::flush(Belief& b, const Pose2& odometry) {
  propagate(b, odometry_step(last_, odometry), model_);
  last_ = odometry;
}

}  // namespace sectornav::nav
