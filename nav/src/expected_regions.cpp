#include "expected_regions.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>

#include "sector_residuals.hpp"
#include "sectornav/nav/sector_localizer.hpp"

namespace sectornav::nav::detail {

using sectors::FeatureKind;

int ExpectedRegion::readings_of(std::uint32_t f) const {
  for (const auto& [id, n] : heard)
    if (id == f) return n;
  return 0;
}

namespace {

// The beam axes (a start and a counter-clockwise width) at which feature f
// may echo to a transducer within `reach` of `centre`: a wall's directions
// within the incidence limit of its normal and on it, a corner's direction,
// each widened by the beam's half-angle and by what `reach` can turn them.
std::pair<double, double> axis_window(const sectors::Feature& f, const SonarDef& sonar, Vec2 centre,
                                      double reach) {
  const double h = sonar.beam_half_angle_rad;
  const double slack = [&] {
    const double r = norm(echo_point(f, centre) - centre);
    return r > 2.0 * reach ? std::asin(reach / r) : std::numbers::pi;
  }();
  if (f.kind == FeatureKind::Corner) {
    const double b = bearing(f.a - centre);
    return {b - h - slack, 2.0 * (h + slack)};
  }
  const double back = bearing(-f.normal), mi = sonar.max_incidence_rad;
  auto [lo, hi] = end_angles(f, centre, back);
  lo = std::max(lo, -mi) - h - slack;
  hi = std::min(hi, mi) + h + slack;
  if (lo > hi) lo = hi = 0.5 * (lo + hi);
  return {back + lo, std::min(hi - lo, 2.0 * std::numbers::pi)};
}

}  // namespace

double expected_echo(const std::vector<sectors::Feature>& all,
                     const std::vector<std::uint32_t>& features, const SonarDef& sonar, Vec2 origin,
                     double axis_rad, std::int64_t& feature) {
  const double h = sonar.beam_half_angle_rad, mi = sonar.max_incidence_rad;
  double first = 1e300;
  feature = -1;
  for (const std::uint32_t id : features) {
    const sectors::Feature& f = all[id];
    if (f.kind != FeatureKind::Wall) continue;
    const double d = dot(origin - f.a, f.normal);
    if (d <= 0.0) continue;  // behind the wall's line
    const double back = bearing(-f.normal);
    auto [lo, hi] = end_angles(f, origin, back);
    const double rel = wrap_angle(axis_rad - back);
    lo = std::max({lo, -mi, rel - h});
    hi = std::min({hi, mi, rel + h});
    if (lo > hi) continue;
    double phi = std::clamp(0.0, lo, hi);  // the direction nearest the normal
    if (d / std::cos(phi) < sonar.min_range_m) {
      // Blanked: the nearest direction whose echo comes late enough.
      const double late = std::acos(std::min(1.0, d / sonar.min_range_m));
      if (hi >= late)
        phi = std::max(lo, late);
      else if (lo <= -late)
        phi = std::min(hi, -late);
      else
        continue;
    }
    const double r = d / std::cos(phi);
    if (r <= sonar.max_range_m && r < first) {
      first = r;
      feature = id;
    }
  }
  const double cos_half = std::cos(h);
  const Vec2 axis{std::cos(axis_rad), std::sin(axis_rad)};
  double corner = 1e300;
  for (const std::uint32_t id : features) {
    const sectors::Feature& f = all[id];
    if (f.kind != FeatureKind::Corner) continue;
    const Vec2 to = f.a - origin;
    const double r = norm(to);
    if (r < sonar.min_range_m || r > sonar.max_range_m || r >= corner) continue;
    if (r > first + sonar.echo_resolution_m || dot(to, axis) < cos_half * r) continue;
    // Seen from inside its wedge, as a retroreflector returns it.
    if (cross(f.wedge_from, -to) <= 0.0 || cross(-to, f.wedge_to) <= 0.0) continue;
    corner = r;
    feature = id;
  }
  if (corner < 1e300) return std::min(corner, first);
  return first < 1e300 ? first : -1.0;
}

std::vector<ExpectedRegion> expected_regions(const sectors::SectorMap& map,
                                             const std::vector<std::uint32_t>& features,
                                             const robot::Scan& scan, const Eigen::Vector3d& pose,
                                             const RcdDef& rcd) {
  // The readings' odometry geometry, moved rigidly so that the scan's start
  // is at `pose`.
  const double turn = pose.z() - scan.start.heading_rad;
  const double c = std::cos(turn), s = std::sin(turn);
  const Vec2 from = scan.start.position(), to{pose.x(), pose.y()};
  robot::Scan expected = scan;
  double reach = 0.0;
  for (const robot::ScanReading& r : scan.readings) reach = std::max(reach, norm(r.origin - from));
  std::vector<std::pair<double, double>> windows;
  windows.reserve(features.size());
  for (const std::uint32_t id : features)
    windows.push_back(axis_window(map.features()[id], map.sonar(), to, reach));
  std::vector<std::int64_t> heard(scan.readings.size(), -1);
  std::vector<std::uint32_t> candidates;
  for (std::size_t i = 0; i < expected.readings.size(); ++i) {
    robot::ScanReading& r = expected.readings[i];
    const Vec2 d = r.origin - from;
    const Vec2 origin = to + Vec2{c * d.x - s * d.y, s * d.x + c * d.y};
    const double axis = r.bearing_rad + turn;
    candidates.clear();
    for (std::size_t j = 0; j < features.size(); ++j) {
      if (ccw_angle(windows[j].first, axis) <= windows[j].second) candidates.push_back(features[j]);
    }
    const double range =
        expected_echo(map.features(), candidates, map.sonar(), origin, axis, heard[i]);
    r.reading.range_m = range >= 0.0 ? std::optional<double>(range) : std::nullopt;
  }
  std::vector<std::vector<std::size_t>> members;
  const std::vector<MeasuredFeature> regions = extract_features(expected, rcd, &members);
  std::vector<ExpectedRegion> out;
  out.reserve(regions.size());
  for (std::size_t g = 0; g < regions.size(); ++g) {
    std::map<std::uint32_t, int> votes;
    for (const std::size_t k : members[g])
      if (heard[k] >= 0) ++votes[static_cast<std::uint32_t>(heard[k])];
    ExpectedRegion e;
    e.region = regions[g];
    e.heard.assign(votes.begin(), votes.end());
    std::stable_sort(e.heard.begin(), e.heard.end(),
                     [](const auto& x, const auto& y) { return x.second > y.second; });
    out.push_back(std::move(e));
  }
  return out;
}

}  // namespace sectornav::nav::detail
