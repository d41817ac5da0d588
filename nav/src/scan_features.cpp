#include "sectornav/nav/scan_features.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace sectornav::nav {

namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

double ccw(double from, double to) {  // angle from `from` to `to`, in [0, 2 pi)
  double d = std::fmod(to - from, kTwoPi);
  return d < 0 ? d + kTwoPi : d;
}

struct Item {
  double bearing;  // [0, 2 pi)
  double range;    // from the centre; < 0: no echo
};

}  // namespace

double MeasuredFeature::width_rad() const {
  return ccw(bearing_from_rad, bearing_to_rad);
}

std::vector<MeasuredFeature> extract_features(const robot::Scan& scan, const RcdDef& def) {
  const Vec2 centre = scan.start.position();
  std::vector<Item> items;
  for (const robot::ScanReading& r : scan.readings) {
    const double b = ccw(0.0, r.bearing_rad);
    if (!r.reading.range_m) {
      items.push_back({b, -1.0});
      continue;
    }
    const Vec2 dir{std::cos(r.bearing_rad), std::sin(r.bearing_rad)};
    items.push_back({b, *r.reading.range_m + dot(r.origin - centre, dir)});
  }
  std::vector<MeasuredFeature> out;
  std::size_t n = items.size();
  if (n < 2) return out;
  std::sort(items.begin(), items.end(), [](const Item& a, const Item& b) {
    return a.bearing < b.bearing || (a.bearing == b.bearing && a.range < b.range);
  });
  auto tolerance = [&](double r) {
    return std::max(def.range_tolerance_m, def.range_tolerance_fraction * r);
  };
  // Neighbours link when both echo, are close in bearing and in range. A
  // lone dropout between two linking echoes does not split a region.
  auto linked = [&](std::size_t i, std::size_t j) {
    const Item &a = items[i], &b = items[j];
    if (a.range < 0 || b.range < 0) return false;
    if (ccw(a.bearing, b.bearing) > def.max_gap_rad) return false;
    return std::abs(a.range - b.range) <= tolerance(std::min(a.range, b.range));
  };
  // Drop lone dropouts that sit inside a region.
  {
    std::vector<Item> kept;
    for (std::size_t i = 0; i < n; ++i) {
      const Item& prev = items[(i + n - 1) % n];
      const Item& next = items[(i + 1) % n];
      const bool lone_dropout =
          items[i].range < 0 && prev.range >= 0 && next.range >= 0 &&
          std::abs(prev.range - next.range) <= tolerance(std::min(prev.range, next.range)) &&
          ccw(prev.bearing, next.bearing) <= def.max_gap_rad;
      if (!lone_dropout) kept.push_back(items[i]);
    }
    items.swap(kept);
  }
  n = items.size();
  if (n < 2) return out;
  // Start the circular walk after a break (there is one unless one region
  // surrounds the robot, which then is split at its widest gap).
  std::size_t start = n;
  for (std::size_t i = 0; i < n; ++i)
    if (!linked((i + n - 1) % n, i)) {
      start = i;
      break;
    }
  bool whole_circle = false;
  if (start == n) {
    whole_circle = true;
    double widest = -1;
    for (std::size_t i = 0; i < n; ++i) {
      const double g = ccw(items[(i + n - 1) % n].bearing, items[i].bearing);
      if (g > widest) {
        widest = g;
        start = i;
      }
    }
  }
  std::vector<std::size_t> group;
  auto close_group = [&]() {
    if (group.empty()) return;
    const Item& first = items[group.front()];
    const Item& last = items[group.back()];
    if (first.range >= 0 && static_cast<int>(group.size()) >= def.min_readings) {
      MeasuredFeature f;
      f.bearing_from_rad = wrap_angle(first.bearing);
      f.bearing_to_rad = wrap_angle(last.bearing);
      f.readings = static_cast<int>(group.size());
      std::vector<double> ranges;
      for (std::size_t k : group) ranges.push_back(items[k].range);
      std::nth_element(ranges.begin(), ranges.begin() + static_cast<long>(ranges.size() / 2),
                       ranges.end());
      f.range_m = ranges[ranges.size() / 2];
      f.bearing_rad = wrap_angle(first.bearing + 0.5 * ccw(first.bearing, last.bearing));
      if (f.width_rad() >= def.min_width_rad) out.push_back(f);
    }
    group.clear();
  };
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t i = (start + k) % n;
    if (!group.empty() && (!linked(group.back(), i) || (whole_circle && k == 0))) close_group();
    group.push_back(i);
  }
  close_group();
  return out;
}

}  // namespace sectornav::nav
