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
  double raw;      // the reading's range, from its transducer
  Vec2 offset;     // transducer position relative to the scan centre
  double range;    // from the centre along the beam axis
};

// A region being grown: its readings (indices into the sorted items).
using Group = std::vector<std::size_t>;

}  // namespace

double MeasuredFeature::width_rad() const {
  return ccw(bearing_from_rad, bearing_to_rad);
}

std::vector<MeasuredFeature> extract_features(const robot::Scan& scan, const RcdDef& def) {
  const Vec2 centre = scan.start.position();
  std::vector<Item> items;
  for (const robot::ScanReading& r : scan.readings) {
    if (!r.reading.range_m) continue;  // dropouts: the bearing gap rule splits regions
    const Vec2 dir{std::cos(r.bearing_rad), std::sin(r.bearing_rad)};
    const Vec2 offset = r.origin - centre;
    items.push_back({ccw(0.0, r.bearing_rad), *r.reading.range_m, offset,
                     *r.reading.range_m + dot(offset, dir)});
  }
  std::vector<MeasuredFeature> out;
  const std::size_t n = items.size();
  if (n == 0) return out;
  std::stable_sort(items.begin(), items.end(), [](const Item& a, const Item& b) {
    return a.bearing < b.bearing || (a.bearing == b.bearing && a.range < b.range);
  });
  auto tolerance = [&](double r) {
    return std::max(def.range_tolerance_m, def.range_tolerance_fraction * r);
  };
  auto links = [&](double range_a, double range_b) {
    return std::abs(range_a - range_b) <= tolerance(std::min(range_a, range_b));
  };
  constexpr std::size_t kNone = static_cast<std::size_t>(-1);
  // Of the candidate groups, the one whose reading `end` (its last or its
  // first) is nearest in range to `range` and links to it; kNone if none.
  auto nearest_linking = [&](const std::vector<Group>& groups,
                             const std::vector<std::size_t>& candidates, double range, bool last) {
    std::size_t best = kNone;
    double best_diff = 0.0;
    for (const std::size_t g : candidates) {
      const double r = items[last ? groups[g].back() : groups[g].front()].range;
      const double diff = std::abs(range - r);
      if (links(range, r) && (best == kNone || diff < best_diff)) {
        best = g;
        best_diff = diff;
      }
    }
    return best;
  };
  // Each group's nearest and farthest range while tracking, and whether
  // `range` added to group g keeps them within the tolerance of the nearest.
  std::vector<std::pair<double, double>> span;
  auto spans_within = [&](std::size_t g, double range) {
    const double lo = std::min(span[g].first, range), hi = std::max(span[g].second, range);
    return hi - lo <= tolerance(lo);
  };
  // Tracks in bearing order: each reading continues the open group whose
  // last reading is within max_gap in bearing and nearest in range (within
  // the tolerance), else opens a group. Several groups may be open at the
  // same bearings, since the transducers of one stop look at the same
  // bearing from different places and may hear a near and a far feature.
  std::vector<Group> groups;
  std::vector<std::size_t> open;
  for (std::size_t i = 0; i < n; ++i) {
    const double b = items[i].bearing;
    open.erase(std::remove_if(open.begin(), open.end(),
                              [&](std::size_t g) {
                                return b - items[groups[g].back()].bearing > def.max_gap_rad;
                              }),
               open.end());
    std::vector<std::size_t> fits;
    for (const std::size_t g : open)
      if (!def.constant_depth || spans_within(g, items[i].range)) fits.push_back(g);
    std::size_t best = nearest_linking(groups, fits, items[i].range, true);
    if (best == kNone) {
      best = groups.size();
      open.push_back(best);
      groups.emplace_back();
      span.emplace_back(items[i].range, items[i].range);
    }
    groups[best].push_back(i);
    span[best] = {std::min(span[best].first, items[i].range),
                  std::max(span[best].second, items[i].range)};
  }
  // Across the seam at bearing 0: a group ending just before 2 pi continues
  // the nearest-in-range group that starts just after 0.
  std::vector<bool> merged(groups.size(), false);
  for (std::size_t z = 0; z < groups.size(); ++z) {
    const Item& end = items[groups[z].back()];
    if (merged[z] || 2.0 * std::numbers::pi - end.bearing > def.max_gap_rad) continue;
    std::vector<std::size_t> heads;
    for (std::size_t a = 0; a < groups.size(); ++a)
      if (a != z && !merged[a] &&
          items[groups[a].front()].bearing + 2.0 * std::numbers::pi - end.bearing <=
              def.max_gap_rad)
        heads.push_back(a);
    const std::size_t best = nearest_linking(groups, heads, end.range, false);
    if (best == kNone) continue;
    groups[z].insert(groups[z].end(), groups[best].begin(), groups[best].end());
    merged[best] = true;
  }
  for (std::size_t g = groups.size(); g-- > 0;)
    if (merged[g]) groups.erase(groups.begin() + static_cast<long>(g));
  auto summary = [&](const Group& g) {
    const Item& first = items[g.front()];
    const Item& last = items[g.back()];
    MeasuredFeature f;
    f.bearing_from_rad = wrap_angle(first.bearing);
    f.bearing_to_rad = wrap_angle(last.bearing);
    f.readings = static_cast<int>(g.size());
    f.bearing_rad = wrap_angle(first.bearing + 0.5 * ccw(first.bearing, last.bearing));
    // The echo of a wall comes back along its normal and that of a corner
    // along the direction to it; both are the region's centre, so each
    // transducer's offset counts along that direction, not its beam axis.
    // The range is the median of the central half of the region: a wall's
    // echo is flat only while the beam holds its normal and rises on both
    // flanks, so that the flanks' readings, all above the wall's distance,
    // would lift a median over the whole region by about half the noise.
    const Vec2 c{std::cos(f.bearing_rad), std::sin(f.bearing_rad)};
    const double quarter = 0.25 * f.width_rad();
    std::vector<double> ranges, central;
    for (const std::size_t k : g) {
      const double r = items[k].raw + dot(items[k].offset, c);
      ranges.push_back(r);
      if (std::abs(wrap_angle(items[k].bearing - f.bearing_rad)) <= quarter) central.push_back(r);
    }
    if (static_cast<int>(central.size()) >= def.min_readings) ranges.swap(central);
    std::nth_element(ranges.begin(), ranges.begin() + static_cast<long>(ranges.size() / 2),
                     ranges.end());
    f.range_m = ranges[ranges.size() / 2];
    return f;
  };
  // Two tracks of the same feature: near a wall, transducers on either side
  // of the robot read it a few centimetres apart, and the tracks can run side
  // by side. Groups that overlap over half the narrower one's bearings with
  // ranges that link are one region.
  std::vector<MeasuredFeature> summaries;
  for (const Group& g : groups) summaries.push_back(summary(g));
  for (bool again = true; again;) {
    again = false;
    for (std::size_t i = 0; i < groups.size() && !again; ++i)
      for (std::size_t j = i + 1; j < groups.size() && !again; ++j) {
        const MeasuredFeature &a = summaries[i], &b = summaries[j];
        const double wa = a.width_rad(), wb = b.width_rad();
        const double a0 = 0.0, a1 = wa;
        const double b0 = wrap_angle(b.bearing_from_rad - a.bearing_from_rad), b1 = b0 + wb;
        const double overlap = std::min(a1, b1) - std::max(a0, b0);
        if (overlap < 0.5 * std::min(wa, wb) || !links(a.range_m, b.range_m)) continue;
        // Readings in bearing order from the earlier start of the two.
        const double ref = b0 < 0.0 ? b.bearing_from_rad : a.bearing_from_rad;
        Group& merged_items = groups[i];
        merged_items.insert(merged_items.end(), groups[j].begin(), groups[j].end());
        std::stable_sort(merged_items.begin(), merged_items.end(),
                         [&](std::size_t x, std::size_t y) {
                           return ccw(ref, items[x].bearing) < ccw(ref, items[y].bearing);
                         });
        summaries[i] = summary(groups[i]);
        groups.erase(groups.begin() + static_cast<long>(j));
        summaries.erase(summaries.begin() + static_cast<long>(j));
        again = true;
      }
  }
  for (std::size_t g = 0; g < groups.size(); ++g)
    if (static_cast<int>(groups[g].size()) >= def.min_readings &&
        summaries[g].width_rad() >= def.min_width_rad)
      out.push_back(summaries[g]);
  std::sort(out.begin(), out.end(), [](const MeasuredFeature& a, const MeasuredFeature& b) {
    return a.bearing_from_rad < b.bearing_from_rad;
  });
  return out;
}

}  // namespace sectornav::nav
