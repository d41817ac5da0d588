#include "sectornav/nav/local_controller.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace sectornav::nav {

namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

}  // namespace

std::vector<VfhPoint> local_obstacles(const ObstacleLayer& layer, const Map& map, Vec2 p,
                                      double t_s, double window_m, double wall_window_m,
                                      double wall_sample_m) {
  std::vector<VfhPoint> points;
  for (const ObstacleCell& c : layer.confirmed_within(p, t_s, window_m))
    points.push_back({c.center, 1.0, 0.75 * layer.cell_m()});
  for (const Ring& ring : map.rings())
    for (std::size_t i = 0; i < ring.size(); ++i) {
      const Vec2 a = ring[i], b = ring[(i + 1) % ring.size()];
      if (distance_to_segment(p, a, b) >= wall_window_m) continue;
      const int n = std::max(1, static_cast<int>(std::ceil(norm(b - a) / wall_sample_m)));
      for (int k = 0; k <= n; ++k) {
        const Vec2 q = a + (b - a) * (static_cast<double>(k) / n);
        if (norm(q - p) < wall_window_m) points.push_back({q, 1.0});
      }
    }
  return points;
}

VfhPlus::VfhPlus(double radius_m, VfhDef def) : radius_m_(radius_m), def_(def) {
  def_.sectors = std::max(8, def_.sectors);
}

void VfhPlus::reset() {
  primary_.clear();
  blocked_.clear();
  previous_.reset();
}

int VfhPlus::sector_of(double rad) const {
  const double a = std::fmod(std::fmod(rad, kTwoPi) + kTwoPi, kTwoPi);
  return std::min(def_.sectors - 1, static_cast<int>(a / (kTwoPi / def_.sectors)));
}

double VfhPlus::direction_of(int sector) const {
  return wrap_angle((sector + 0.5) * (kTwoPi / def_.sectors));
}

std::optional<VfhChoice> VfhPlus::choose(const Pose2& pose, double target_rad,
                                         const std::vector<VfhPoint>& points) {
  const int n = def_.sectors;
  const double width = kTwoPi / n;
  const double enlarged = radius_m_ + def_.safety_m;
  // 1. The primary histogram.
  std::vector<double> h(static_cast<std::size_t>(n), 0.0);
  const Vec2 o = pose.position();
  for (const VfhPoint& q : points) {
    const Vec2 d = q.p - o;
    const double r = norm(d);
    if (r >= def_.window_m) continue;
    const double m =
        std::clamp(q.certainty, 0.0, 1.0) * (1.0 - (r / def_.window_m) * (r / def_.window_m));
    const double reach = enlarged + q.radius_m;
    const double gamma = r <= reach ? 0.5 * std::numbers::pi : std::asin(reach / r);
    const double beta = std::atan2(d.y, d.x);
    const int k0 = static_cast<int>(std::floor((beta - gamma) / width));
    const int k1 = static_cast<int>(std::floor((beta + gamma) / width));
    for (int k = k0; k <= k1; ++k) h[static_cast<std::size_t>(((k % n) + n) % n)] += m;
  }
  // 2. The binary histogram, with hysteresis against the last one (the
  // first call takes the middle band as blocked).
  std::vector<char> b(static_cast<std::size_t>(n), 0);
  for (int k = 0; k < n; ++k) {
    const double v = h[static_cast<std::size_t>(k)];
    const bool before =
        blocked_.size() == b.size() ? blocked_[static_cast<std::size_t>(k)] != 0 : v > def_.low;
    b[static_cast<std::size_t>(k)] = v > def_.high ? 1 : v < def_.low ? 0 : before;
  }
  primary_ = std::move(h);
  blocked_ = std::move(b);
  const auto free = [&](int k) {
    return blocked_[static_cast<std::size_t>(((k % n) + n) % n)] == 0;
  };
  const auto density = [&](int k) {
    // Smoothed over the sector and its neighbours, relative to `high`.
    double s = 0.0;
    for (int j = -1; j <= 1; ++j) s += primary_[static_cast<std::size_t>(((k + j) % n + n) % n)];
    return std::clamp(s / (3.0 * def_.high), 0.0, 1.0);
  };

  const int kt = sector_of(target_rad);
  // A free target direction is taken as it is: the roadmap's path keeps its
  // clearance, and a path follower should not be pulled to a valley's centre.
  if (free(kt)) {
    previous_ = kt;
    return VfhChoice{wrap_angle(target_rad), density(kt), true};
  }
  // 4. Candidates from the valleys (3. needs no mask: the robot turns in place).
  int start = -1;  // a blocked sector to start the circular walk from
  for (int k = 0; k < n && start < 0; ++k)
    if (!free(k)) start = k;
  std::vector<int> candidates;
  for (int i = 1; i <= n;) {
    const int k = start + i;
    if (!free(k)) {
      ++i;
      continue;
    }
    int w = 0;
    while (w < n && free(k + w)) ++w;
    const int left = k, right = k + w - 1;
    if (w <= def_.wide) {
      candidates.push_back(((left + (w - 1) / 2) % n + n) % n);
    } else {
      candidates.push_back(((left + def_.wide / 2) % n + n) % n);
      candidates.push_back(((right - def_.wide / 2) % n + n) % n);
    }
    i += w;
  }
  if (candidates.empty()) {
    previous_.reset();
    return std::nullopt;
  }
  const auto delta = [&](int a, int c) {
    const int d = std::abs(a - c) % n;
    return std::min(d, n - d);
  };
  const int kh = sector_of(pose.heading_rad);
  int best = candidates.front();
  double best_cost = 1e300;
  std::sort(candidates.begin(), candidates.end());
  for (const int c : candidates) {
    const double cost = def_.mu_target * delta(c, kt) + def_.mu_heading * delta(c, kh) +
                        def_.mu_previous * (previous_ ? delta(c, *previous_) : 0);
    if (cost < best_cost) {
      best_cost = cost;
      best = c;
    }
  }
  previous_ = best;
  return VfhChoice{direction_of(best), density(best), false};
}

}  // namespace sectornav::nav
