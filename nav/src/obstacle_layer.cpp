#include "sectornav/nav/obstacle_layer.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace sectornav::nav {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Clips [a, b] to the half-plane left of the line through o along d
// (cross(d, p - o) >= 0); false when nothing is left.
bool clip_left(Vec2 o, Vec2 d, Vec2& a, Vec2& b) {
  const double sa = cross(d, a - o), sb = cross(d, b - o);
  if (sa < 0.0 && sb < 0.0) return false;
  if (sa < 0.0) a = a + (b - a) * (sa / (sa - sb));
  if (sb < 0.0) b = b + (a - b) * (sb / (sb - sa));
  return true;
}

}  // namespace

ObstacleLayer::ObstacleLayer(const Map& map, const SonarDef& sonar, ObstacleLayerDef def)
    : map_(map),
      def_(def),
      beam_half_angle_rad_(sonar.beam_half_angle_rad),
      max_range_m_(std::min(def.max_range_m, sonar.max_range_m)) {
  const Box2 b = map.bounds();
  origin_ = b.min;
  nx_ = std::max(1, static_cast<int>(std::ceil((b.max.x - b.min.x) / def_.cell_m)));
  ny_ = std::max(1, static_cast<int>(std::ceil((b.max.y - b.min.y) / def_.cell_m)));
  cells_.assign(static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_), Cell{});
}

Vec2 ObstacleLayer::center_of(int ix, int iy) const {
  return origin_ + Vec2{(ix + 0.5) * def_.cell_m, (iy + 0.5) * def_.cell_m};
}

double ObstacleLayer::evidence_at(const Cell& c, double t_s) const {
  if (c.evidence <= 0.0f && c.contact <= 0.0f) return 0.0;
  const double dt = std::max(0.0, t_s - c.t_s);
  return std::max(c.evidence * std::exp2(-dt / def_.half_life_s),
                  c.contact * std::exp2(-dt / def_.contact_half_life_s));
}

void ObstacleLayer::update(int index, double t_s, double delta, bool contact) {
  Cell& c = cells_[static_cast<std::size_t>(index)];
  const bool was = c.evidence > 0.0f || c.contact > 0.0f;
  const double dt = std::max(0.0, t_s - c.t_s);
  double e = c.evidence * std::exp2(-dt / def_.half_life_s);
  double k = c.contact * std::exp2(-dt / def_.contact_half_life_s);
  (contact ? k : e) += delta;
  if (delta > 0.0) (contact ? c.touched_s : c.supported_s) = t_s;
  e = std::clamp(e, 0.0, def_.max_evidence);
  k = std::clamp(k, 0.0, def_.max_evidence);
  c.evidence = static_cast<float>(e < 0.05 ? 0.0 : e);
  c.contact = static_cast<float>(k < 0.05 ? 0.0 : k);
  c.t_s = t_s;
  active_ += static_cast<long>(c.evidence > 0.0f || c.contact > 0.0f) - static_cast<long>(was);
}

void ObstacleLayer::vacate(int index, double t_s, double amount, double still_since_s) {
  Cell& c = cells_[static_cast<std::size_t>(index)];
  if (def_.traffic_memory_s <= 0.0) {
    update(index, t_s, -amount);
    return;
  }
  const bool traffic = t_s - c.vacated_s <= def_.traffic_memory_s;
  const double before = c.evidence * std::exp2(-std::max(0.0, t_s - c.t_s) / def_.half_life_s);
  update(index, t_s, -(traffic ? def_.max_evidence : amount));
  if (before >= def_.confirm && c.evidence < def_.confirm && c.supported_s >= still_since_s)
    c.vacated_s = t_s;
}

ObstacleLayer::Span ObstacleLayer::span(Vec2 lo, Vec2 hi) const {
  const auto index = [&](double v, double o) {
    return static_cast<int>(std::floor((v - o) / def_.cell_m));
  };
  return {std::max(0, index(lo.x, origin_.x)), std::min(nx_ - 1, index(hi.x, origin_.x)),
          std::max(0, index(lo.y, origin_.y)), std::min(ny_ - 1, index(hi.y, origin_.y))};
}

template <class F>
void ObstacleLayer::for_cells_in_cone(Vec2 o, double axis, double half, double range_m,
                                      F&& f) const {
  // The cone's bounding box: the apex and the arc's extreme points.
  double lo_x = o.x, hi_x = o.x, lo_y = o.y, hi_y = o.y;
  for (const double a : {axis - half, axis, axis + half}) {
    const Vec2 p = o + Vec2{std::cos(a), std::sin(a)} * range_m;
    lo_x = std::min(lo_x, p.x), hi_x = std::max(hi_x, p.x);
    lo_y = std::min(lo_y, p.y), hi_y = std::max(hi_y, p.y);
  }
  const auto [x0, x1, y0, y1] = span({lo_x, lo_y}, {hi_x, hi_y});
  const Vec2 ax{std::cos(axis), std::sin(axis)};
  const double cos_half = std::cos(half);
  for (int iy = y0; iy <= y1; ++iy)
    for (int ix = x0; ix <= x1; ++ix) {
      const Vec2 d = center_of(ix, iy) - o;
      const double r = norm(d);
      if (r > range_m || r <= 0.0 || dot(d, ax) < cos_half * r) continue;
      f(iy * nx_ + ix, r);
    }
}

double ObstacleLayer::map_range_in_cone(Vec2 o, double axis, double half, double max_m) const {
  const Vec2 left{std::cos(axis + half), std::sin(axis + half)};
  const Vec2 right{std::cos(axis - half), std::sin(axis - half)};
  double best = kInf;
  for (auto [a, b] : map_.walls()) {
    // Quick reject: the segment's nearest point is beyond what matters.
    if (distance_to_segment(o, a, b) >= std::min(best, max_m)) continue;
    if (!clip_left(o, right, a, b)) continue;  // left of the right edge
    if (!clip_left(o, -left, a, b)) continue;  // right of the left edge
    best = std::min(best, distance_to_segment(o, a, b));
  }
  return best <= max_m ? best : kInf;
}

bool ObstacleLayer::add_reading(const Pose2& mount, std::optional<double> range_m, double t_s,
                                double slack_m, bool arcs, double still_since_s) {
  ++readings_;
  if (!range_m || *range_m > max_range_m_) return false;  // silence proves nothing here
  const double r = *range_m;
  const Vec2 o = mount.position();
  const double half = beam_half_angle_rad_;
  const double map_r = map_range_in_cone(o, mount.heading_rad, half, r + def_.margin_m + slack_m);
  const bool unexplained = r + def_.margin_m + slack_m < map_r;
  // Clearing: the cells nearer than the echo by more than a cell.
  if (active_ > 0)
    for_cells_in_cone(o, mount.heading_rad, half, r - 1.5 * def_.cell_m, [&](int i, double) {
      if (cells_[static_cast<std::size_t>(i)].evidence > 0.0f)
        vacate(i, t_s, def_.clear, still_since_s);
    });
  if (!unexplained || !arcs) return unexplained;
  ++unexplained_;
  // The arc, weighted by where in the beam a cell lies: the echo most likely
  // came from near the axis (a Gaussian of a quarter of the beam's width), so
  // that the arcs from several vantage points meet on the object while their
  // ends, where one reading says little, stay below the confirmation.
  const double band = 0.5 * def_.cell_m;
  const Vec2 ax{std::cos(mount.heading_rad), std::sin(mount.heading_rad)};
  const double sigma = 0.5 * half;
  for_cells_in_cone(o, mount.heading_rad, half, r + band, [&](int i, double d) {
    if (d < r - band) return;
    const Vec2 c = center_of(i % nx_, i / nx_) - o;
    const double off = std::atan2(cross(ax, c), dot(ax, c)) / sigma;
    update(i, t_s, def_.hit * std::exp(-0.5 * off * off));
  });
  return true;
}

bool ObstacleLayer::add_region(Vec2 center, double bearing, double range_m, double t_s,
                               double slack_m) {
  if (range_m > max_range_m_) return false;
  const double map_r =
      map_range_in_cone(center, bearing, beam_half_angle_rad_, range_m + def_.margin_m + slack_m);
  if (!(range_m + def_.margin_m + slack_m < map_r)) return false;
  ++unexplained_;
  const Vec2 p = center + Vec2{std::cos(bearing), std::sin(bearing)} * range_m;
  const Vec2 d{def_.cell_m, def_.cell_m};
  const auto [x0, x1, y0, y1] = span(p - d, p + d);
  for (int iy = y0; iy <= y1; ++iy)
    for (int ix = x0; ix <= x1; ++ix)
      if (norm(center_of(ix, iy) - p) <= def_.cell_m)
        update(iy * nx_ + ix, t_s, def_.confirm + def_.hit);
  return true;
}

void ObstacleLayer::add_contact(Vec2 p, double radius_m, double t_s) {
  const auto [x0, x1, y0, y1] = span(p - Vec2{radius_m, radius_m}, p + Vec2{radius_m, radius_m});
  for (int iy = y0; iy <= y1; ++iy)
    for (int ix = x0; ix <= x1; ++ix)
      if (norm(center_of(ix, iy) - p) <= radius_m) {
        const int i = iy * nx_ + ix;
        update(i, t_s, def_.max_evidence, true);
      }
}

void ObstacleLayer::clear() {
  std::fill(cells_.begin(), cells_.end(), Cell{});
  active_ = 0;
}

void ObstacleLayer::forget_unsupported(Vec2 center, double radius_m, double since_s, double t_s,
                                       bool contacts, double still_since_s) {
  if (active_ == 0) return;
  const auto [x0, x1, y0, y1] =
      span(center - Vec2{radius_m, radius_m}, center + Vec2{radius_m, radius_m});
  for (int iy = y0; iy <= y1; ++iy)
    for (int ix = x0; ix <= x1; ++ix) {
      const int i = iy * nx_ + ix;
      const Cell& c = cells_[static_cast<std::size_t>(i)];
      const bool sonar = c.evidence > 0.0f && c.supported_s < since_s;
      const bool touch = contacts && c.contact > 0.0f && c.touched_s < since_s;
      if ((!sonar && !touch) || norm(center_of(ix, iy) - center) > radius_m) continue;
      if (sonar) vacate(i, t_s, def_.max_evidence, still_since_s);
      if (touch) update(i, t_s, -def_.max_evidence, true);
    }
}

std::vector<ObstacleCell> ObstacleLayer::confirmed_within(Vec2 p, double t_s,
                                                          double within_m) const {
  std::vector<ObstacleCell> out;
  if (active_ == 0) return out;
  const auto [x0, x1, y0, y1] = span(p - Vec2{within_m, within_m}, p + Vec2{within_m, within_m});
  for (int iy = y0; iy <= y1; ++iy)
    for (int ix = x0; ix <= x1; ++ix) {
      const Vec2 c = center_of(ix, iy);
      if (norm(c - p) > within_m) continue;
      const double e = evidence_at(cells_[static_cast<std::size_t>(iy * nx_ + ix)], t_s);
      if (e >= def_.confirm) out.push_back({c, e});
    }
  return out;
}

std::vector<ObstacleCell> ObstacleLayer::confirmed(double t_s) const {
  std::vector<ObstacleCell> out;
  if (active_ == 0) return out;
  for (int iy = 0; iy < ny_; ++iy)
    for (int ix = 0; ix < nx_; ++ix) {
      const double e = evidence_at(cells_[static_cast<std::size_t>(iy * nx_ + ix)], t_s);
      if (e >= def_.confirm) out.push_back({center_of(ix, iy), e});
    }
  return out;
}

bool ObstacleLayer::evidence_in_cone(Vec2 o, double axis, double half, double range_m, double t_s,
                                     double at_least) const {
  if (active_ == 0) return false;
  bool found = false;
  for_cells_in_cone(o, axis, half, range_m, [&](int i, double) {
    found = found || evidence_at(cells_[static_cast<std::size_t>(i)], t_s) >= at_least;
  });
  return found;
}

double ObstacleLayer::nearest_confirmed(Vec2 p, double t_s, double within_m) const {
  if (active_ == 0) return kInf;
  const auto [x0, x1, y0, y1] = span(p - Vec2{within_m, within_m}, p + Vec2{within_m, within_m});
  double best = kInf;
  for (int iy = y0; iy <= y1; ++iy)
    for (int ix = x0; ix <= x1; ++ix)
      if (evidence_at(cells_[static_cast<std::size_t>(iy * nx_ + ix)], t_s) >= def_.confirm)
        best = std::min(best, norm(center_of(ix, iy) - p));
  return best <= within_m ? best : kInf;
}

template <class F>
void ObstacleLayer::for_traffic_within(Vec2 p, double t_s, double within_m, F&& f) const {
  if (def_.traffic_memory_s <= 0.0) return;
  const auto [x0, x1, y0, y1] = span(p - Vec2{within_m, within_m}, p + Vec2{within_m, within_m});
  for (int iy = y0; iy <= y1; ++iy)
    for (int ix = x0; ix <= x1; ++ix) {
      const double v = cells_[static_cast<std::size_t>(iy * nx_ + ix)].vacated_s;
      if (t_s - v > def_.traffic_memory_s) continue;
      const double d = norm(center_of(ix, iy) - p);
      if (d <= within_m) f(d, v);
    }
}

double ObstacleLayer::nearest_traffic(Vec2 p, double t_s, double within_m) const {
  double best = kInf;
  for_traffic_within(p, t_s, within_m, [&](double d, double) { best = std::min(best, d); });
  return best;
}

double ObstacleLayer::last_vacated(Vec2 p, double t_s, double within_m) const {
  double latest = -kInf;
  for_traffic_within(p, t_s, within_m, [&](double, double v) { latest = std::max(latest, v); });
  return latest;
}

bool ObstacleLayer::new_confirmed_within(Vec2 p, double t_s, double within_m,
                                         const std::vector<Vec2>& known) const {
  if (active_ == 0) return false;
  const auto [x0, x1, y0, y1] = span(p - Vec2{within_m, within_m}, p + Vec2{within_m, within_m});
  const auto before = [](Vec2 a, Vec2 b) { return a.y < b.y || (a.y == b.y && a.x < b.x); };
  for (int iy = y0; iy <= y1; ++iy)
    for (int ix = x0; ix <= x1; ++ix) {
      const Vec2 c = center_of(ix, iy);
      if (norm(c - p) > within_m) continue;
      if (evidence_at(cells_[static_cast<std::size_t>(iy * nx_ + ix)], t_s) < def_.confirm)
        continue;
      if (!std::binary_search(known.begin(), known.end(), c, before)) return true;
    }
  return false;
}

}  // namespace sectornav::nav
