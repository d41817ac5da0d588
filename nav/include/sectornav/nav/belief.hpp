#pragma once
/// \file
/// The pose belief: a mean pose and its 3x3 covariance (x, y, heading; m and
/// rad), with the conservative k-sigma ellipse of its position — the paper's
/// uncertainty region, assumed to contain the true position — and the
/// standard odometry motion model that propagates it (rotation, translation,
/// rotation with noise parameters alpha1...alpha4; Thrun, Burgard and Fox,
/// "Probabilistic Robotics", table 5.6, linearised as in their EKF).

#include <Eigen/Dense>

#include "sectornav/core/geometry.hpp"

namespace sectornav::nav {

/// The odometry motion model (rotation-translation-rotation,
/// Thrun, Burgard and Fox, "Probabilistic Robotics", table 5.6): the
/// scenario's `localizer.alpha1` ... `alpha4`. SI units.
struct MotionModelDef {
  double alpha1 = 0.002;   ///< Rotation variance per squared rotation.
  double alpha2 = 0.0002;  ///< Rotation variance (rad^2) per squared translation (m^2).
  double alpha3 = 0.0008;  ///< Translation variance per squared translation.
  double alpha4 = 0.0001;  ///< Translation variance (m^2) per squared rotation (rad^2).
};

struct Belief {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();  ///< x, y (m), heading (rad).
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();   ///< Covariance of the mean.

  static Belief at(const Pose2& p, double sigma_xy_m, double sigma_heading_rad);
  Pose2 pose() const { return {mean.x(), mean.y(), mean.z()}; }
  /// The k-sigma ellipse of the position (semi-axes k times the standard
  /// deviations along the covariance's principal axes).
  Ellipse ellipse(double k) const;
  double heading_sigma_rad() const { return std::sqrt(std::max(0.0, cov(2, 2))); }
};

/// The product of two independent estimates of the same pose (a precise fix
/// and the moved estimate of the scans before it), where they agree: their
/// difference (heading wrapped) within 99 % of chi-square with 3 degrees of
/// freedom under the sum of their covariances. `fix` unchanged otherwise;
/// false then.
bool fuse_agreeing(const Belief& estimate, Belief& fix);

/// The k-sigma ellipse of a 2x2 position covariance about `center`.
Ellipse sigma_ellipse(const Eigen::Matrix2d& cov, Vec2 center, double k);

/// An odometry increment as rotation, translation, rotation. A backward
/// motion has a negative translation.
struct OdometryStep {
  double rot1_rad = 0.0, trans_m = 0.0, rot2_rad = 0.0;
};
OdometryStep odometry_step(const Pose2& from, const Pose2& to);

/// Applies one odometry increment to the belief: mean by composition,
/// covariance G S G^T + V M V^T with M = diag(a1 r1^2 + a2 t^2,
/// a3 t^2 + a4 (r1^2 + r2^2), a1 r2^2 + a2 t^2).
void propagate(Belief& b, const OdometryStep& step, const MotionModelDef& model);

/// Feeds odometry poses as they come and propagates the belief in segments
/// of at least `segment_m` of travel or `segment_rad` of turn, so that the
/// model's noise does not depend on how often odometry is read (its
/// variances grow with the square of each increment).
class MotionTracker {
 public:
  MotionTracker(const MotionModelDef& model, const Pose2& odometry, double segment_m = 0.1,
                double segment_rad = 0.25);
  /// A new odometry pose; propagates `b` if a segment is complete.
  void update(Belief& b, const Pose2& odometry);
  /// Propagates what remains of the current segment, up to `odometry`.
  void flush(Belief& b, const Pose2& odometry);
  /// Propagates a turn in place of `angle_rad` in total (a 360-degree scan:
  /// about 2 pi) that ended at `odometry`; the mean's heading turns by it,
  /// the position is left to the caller (a turn in place keeps it).
  void turned(Belief& b, double angle_rad, const Pose2& odometry);
  /// Restarts from an odometry pose without propagating (after a relocalisation).
  void reset(const Pose2& odometry) { last_ = odometry; }

 private:
  MotionModelDef model_;
  Pose2 last_;
  double segment_m_, segment_rad_;
};

}  // namespace sectornav::nav
