#pragma once
// What the sector localizer and its EKF share (internal to nav/): the
// predicted bearing of a feature, range and bearing residuals of a match,
// the bearing noise of a measured region and the direction a match
// constrains.

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "sectornav/core/geometry.hpp"
#include "sectornav/nav/sector_localizer.hpp"

namespace sectornav::nav::detail {

using sectors::FeatureKind;

// The directions of wall f's ends seen from p, relative to `back` (the
// direction back along its normal), the smaller first; *swapped when that
// is the end b's.
inline std::pair<double, double> end_angles(const sectors::Feature& f, Vec2 p, double back,
                                            bool* swapped = nullptr) {
  const double a = wrap_angle(bearing(f.a - p) - back), b = wrap_angle(bearing(f.b - p) - back);
  if (swapped) *swapped = a > b;
  return a > b ? std::pair{b, a} : std::pair{a, b};
}

// The bearing at which a region of constant depth of feature f is centred,
// seen from p: the middle of the directions in which f echoes (for a wall,
// the part of its angular extent within max_incidence of its normal; for a
// corner, the direction to it). A wall cut short on one side shifts it.
// With `gradient`, also its gradient in p: the bearing of a point v seen
// from p moves by (v.y - p.y, -(v.x - p.x)) / |v - p|^2; an end of a wall's
// echo clamped at the incidence limit does not move with p, nor does the
// normal's foot.
inline double predicted_centre(const sectors::Feature& f, Vec2 p, double max_incidence,
                               Vec2* gradient = nullptr) {
  const auto toward = [p](Vec2 v) {
    const Vec2 d = v - p;
    const double r2 = std::max(dot(d, d), 1e-18);
    return Vec2{d.y / r2, -d.x / r2};
  };
  if (f.kind == FeatureKind::Corner) {
    if (gradient) *gradient = toward(f.a);
    return bearing(f.a - p);
  }
  const double back = bearing(-f.normal);
  bool swapped = false;
  auto [lo, hi] = end_angles(f, p, back, &swapped);
  Vec2 g_lo, g_hi;
  if (gradient) {
    g_lo = toward(f.a);
    g_hi = toward(f.b);
    if (swapped) std::swap(g_lo, g_hi);
  }
  if (lo < -max_incidence) g_lo = {0.0, 0.0};
  if (hi > max_incidence) g_hi = {0.0, 0.0};
  lo = std::max(lo, -max_incidence);
  hi = std::min(hi, max_incidence);
  if (lo > hi) {  // nothing within the incidence limit: the nearer end
    bool on_line = false;
    const Vec2 q = echo_point(f, p, &on_line);
    if (gradient) *gradient = on_line ? Vec2{0.0, 0.0} : toward(q);
    return bearing(q - p);
  }
  if (gradient) *gradient = (g_lo + g_hi) * 0.5;
  return wrap_angle(back + 0.5 * (lo + hi));
}

// Whether the foot of p on a wall from `a`, `length_m` along the unit
// vector `along`, lies on it (with a margin).
inline bool foot_on_wall(Vec2 a, Vec2 along, double length_m, Vec2 p, double margin) {
  const double s = dot(p - a, along);
  return s >= -margin && s <= length_m + margin;
}

// predicted_centre for many poses of one wall (the global localizer's
// proposals): no bearing where the incidence limit bounds the directions in
// which the wall echoes on both sides (the normal's, most poses), an
// arctangent per end that cuts them, the same as predicted_centre within
// rounding. In the wall's frame (x towards it, y along it) the direction
// to its point t along it, seen from p at s along and `off` in front, is
// atan((t - s) side / off).
class WallView {
 public:
  WallView(const sectors::Feature& f, double max_incidence)
      : f_(f),
        length_(norm(f.b - f.a)),
        along_((f.b - f.a) * (1.0 / length_)),
        side_(dot(along_, perp_left(-f.normal))),
        back_(bearing(-f.normal)),
        max_incidence_(max_incidence),
        tan_incidence_(std::tan(max_incidence)) {}

  double length_m() const { return length_; }
  Vec2 along() const { return along_; }
  /// Whether p's foot on the wall's line lies on the wall (with a margin).
  bool foot_on(Vec2 p, double margin) const {
    return foot_on_wall(f_.a, along_, length_, p, margin);
  }
  /// The world bearing of the wall's echo region seen from p: exactly the
  /// normal's (bearing(-normal)) where neither end cuts it.
  double centre(Vec2 p) const {
    const double s = dot(p - f_.a, along_), off = dot(p - f_.a, f_.normal);
    const double half = off * tan_incidence_;
    if (off > 0.0 && s >= half && length_ - s >= half) return back_;
    if (off <= 0.0) return predicted_centre(f_, p, max_incidence_);  // behind its line
    const double ta = -s * side_ / off, tb = (length_ - s) * side_ / off;
    const double t_lo = std::min(ta, tb), t_hi = std::max(ta, tb);
    // No direction within the limit: the nearer end echoes.
    if (t_lo >= tan_incidence_ || t_hi <= -tan_incidence_)
      return wrap_angle(back_ + std::atan(t_lo > 0.0 ? t_lo : t_hi));
    const double lo = t_lo > -tan_incidence_ ? std::atan(t_lo) : -max_incidence_;
    const double hi = t_hi < tan_incidence_ ? std::atan(t_hi) : max_incidence_;
    return wrap_angle(back_ + 0.5 * (lo + hi));
  }

 private:
  const sectors::Feature& f_;
  double length_;
  Vec2 along_;
  double side_, back_, max_incidence_, tan_incidence_;
};

struct Residuals {
  std::vector<double> r;
  std::vector<Eigen::RowVector3d> j;
};

inline void add_match(Residuals& out, const sectors::Feature& f, const Eigen::Vector3d& x,
                      double range, double rel_bearing, double sr, double sb, double max_incidence,
                      double centre_offset = 0.0) {
  const Vec2 p{x.x(), x.y()};
  bool on_line = false;
  const Vec2 q = echo_point(f, p, &on_line);
  if (on_line) {
    // Distance to the wall's line (the nearest echo comes back along -normal).
    out.r.push_back((dot(p - f.a, f.normal) - range) / sr);
    out.j.emplace_back(f.normal.x / sr, f.normal.y / sr, 0.0);
  } else {
    const Vec2 d = q - p;
    const double dist = std::max(norm(d), 1e-9);
    out.r.push_back((dist - range) / sr);
    out.j.emplace_back(-d.x / dist / sr, -d.y / dist / sr, 0.0);
  }
  // Bearing of the region's centre and its gradient.
  Vec2 dc;
  const double c = predicted_centre(f, p, max_incidence, &dc) + centre_offset;
  out.r.push_back(wrap_angle(x.z() + rel_bearing - c) / sb);
  out.j.emplace_back(-dc.x / sb, -dc.y / sb, 1.0 / sb);
}

// The widest region one feature gives: a corner is heard while the beam
// holds it, a wall while the beam holds a direction within max_incidence of
// its normal; plus a bearing gap of slack for the scan's stops.
inline double widest_region(const sectors::Feature& f, const SonarDef& sonar, const RcdDef& rcd) {
  const double incidence = f.kind == FeatureKind::Wall ? sonar.max_incidence_rad : 0.0;
  return 2.0 * (sonar.beam_half_angle_rad + incidence) + rcd.max_gap_rad;
}

// Centre-bearing noise of the region `m` of feature f seen from p. A wall
// whose perpendicular from p misses it echoes from its end only, over a few
// degrees at the incidence limit, and its region is cut as unevenly as a
// corner's; a region wider than one wall can be is two features run
// together (a wall and the corner at its end, at nearly the same range),
// and its centre is off the wall's normal; a region narrower than
// `cut_region_share` of a whole wall's (the beam holding a direction within
// max_incidence of the normal, either side) was cut — by the wall's end, a
// nearer echo beside it — on one side or both, and its centre is off the
// normal by as much as was cut. All three get the corner's noise.
inline double bearing_sigma_at(const LocalizerDef& def, const SonarDef& sonar,
                               const sectors::Feature& f, const MeasuredFeature& m, Vec2 p) {
  if (f.kind == FeatureKind::Corner) return def.corner_bearing_sigma_rad;
  bool on_line = false;
  echo_point(f, p, &on_line);
  const bool merged = m.width_rad() > widest_region(f, sonar, def.rcd);
  const bool cut = m.width_rad() < def.cut_region_share * 2.0 *
                                       (sonar.beam_half_angle_rad + sonar.max_incidence_rad);
  return on_line && !merged && !cut ? def.bearing_sigma_rad : def.corner_bearing_sigma_rad;
}

// Direction in which a match constrains position.
inline Vec2 constraint_direction(const sectors::Feature& f, Vec2 p) {
  bool on_line = false;
  const Vec2 q = echo_point(f, p, &on_line);
  return on_line ? f.normal : normalized(p - q);
}

}  // namespace sectornav::nav::detail
