#include "sectornav/nav/scan_features.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace sectornav::nav {

namespace {

double ccw(double from, double to) {
  return ccw_angle(from, to);
}  // in [0, 2 pi)

struct Item {
  double bearing;       // [0, 2 pi)
  double raw;           // the reading's range, from its transducer
  Vec2 offset;          // transducer position relative to the scan centre
  double range;         // from the centre along the beam axis
  std::size_t reading;  // index into the scan's readings
};

// A region being grown: its readings (indices into the sorted items).
using Group = std::vector<std::size_t>;

constexpr std::size_t kNone = static_cast<std::size_t>(-1);

// Regions of constant depth grown from a scan's readings sorted by bearing.
class RegionGrower {
 public:
  RegionGrower(const std::vector<Item>& items, const RcdDef& def) : items_(items), def_(def) {}

  // Tracks in bearing order: each reading continues the open group whose
  // last reading is within max_gap in bearing and nearest in range (within
  // the tolerance), else opens a group. Several groups may be open at the
  // same bearings, since the transducers of one stop look at the same
  // bearing from different places and may hear a near and a far feature.
  std::vector<Group> track() const {
    std::vector<Group> groups;
    // Each group's nearest and farthest range while tracking.
    std::vector<std::pair<double, double>> span;
    // Whether `range` added to group g keeps them within the tolerance of the nearest.
    auto spans_within = [&](std::size_t g, double range) {
      const double lo = std::min(span[g].first, range), hi = std::max(span[g].second, range);
      return hi - lo <= tolerance(lo);
    };
    std::vector<std::size_t> open, fits;
    for (std::size_t i = 0; i < items_.size(); ++i) {
      const double b = items_[i].bearing;
      open.erase(std::remove_if(open.begin(), open.end(),
                                [&](std::size_t g) {
                                  return b - items_[groups[g].back()].bearing > def_.max_gap_rad;
                                }),
                 open.end());
      fits.clear();
      for (const std::size_t g : open)
        if (!def_.constant_depth || spans_within(g, items_[i].range)) fits.push_back(g);
      std::size_t best = nearest_linking(groups, fits, items_[i].range, true);
      if (best == kNone) {
        best = groups.size();
        open.push_back(best);
        groups.emplace_back();
        span.emplace_back(items_[i].range, items_[i].range);
      }
      groups[best].push_back(i);
      span[best] = {std::min(span[best].first, items_[i].range),
                    std::max(span[best].second, items_[i].range)};
    }
    return groups;
  }

  // Across the seam at bearing 0: a group ending just before 2 pi continues
  // the nearest-in-range group that starts just after 0.
  void join_seam(std::vector<Group>& groups) const {
    std::vector<bool> merged(groups.size(), false);
    for (std::size_t z = 0; z < groups.size(); ++z) {
      const Item& end = items_[groups[z].back()];
      if (merged[z] || 2.0 * std::numbers::pi - end.bearing > def_.max_gap_rad) continue;
      std::vector<std::size_t> heads;
      for (std::size_t a = 0; a < groups.size(); ++a)
        if (a != z && !merged[a] &&
            items_[groups[a].front()].bearing + 2.0 * std::numbers::pi - end.bearing <=
                def_.max_gap_rad)
          heads.push_back(a);
      const std::size_t best = nearest_linking(groups, heads, end.range, false);
      if (best == kNone) continue;
      groups[z].insert(groups[z].end(), groups[best].begin(), groups[best].end());
      merged[best] = true;
    }
    for (std::size_t g = groups.size(); g-- > 0;)
      if (merged[g]) groups.erase(groups.begin() + static_cast<long>(g));
  }

  // The upper median (of an even count, the larger middle element).
  static double median(std::vector<double>& v) {
    std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
    return v[v.size() / 2];
  }

  MeasuredFeature summary(const Group& g) const {
    const Item& first = items_[g.front()];
    const Item& last = items_[g.back()];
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
    // Buffers kept between calls: a scan's groups are summarised many times.
    thread_local std::vector<double> ranges, central, along;
    ranges.clear();
    central.clear();
    along.clear();
    for (const std::size_t k : g) {
      const double ahead = dot(items_[k].offset, c);
      const double r = items_[k].raw + ahead;
      ranges.push_back(r);
      if (std::abs(wrap_angle(items_[k].bearing - f.bearing_rad)) <= quarter) central.push_back(r);
      along.push_back(ahead);
    }
    if (static_cast<int>(central.size()) >= def_.min_readings) ranges.swap(central);
    f.range_m = median(ranges);
    f.origin_along_m = median(along);
    return f;
  }

  // Two tracks of the same feature: near a wall, transducers on either side
  // of the robot read it a few centimetres apart, and the tracks can run side
  // by side. Groups that overlap over half the narrower one's bearings with
  // ranges that link are one region.
  void join_side_by_side(std::vector<Group>& groups,
                         std::vector<MeasuredFeature>& summaries) const {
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
                             return ccw(ref, items_[x].bearing) < ccw(ref, items_[y].bearing);
                           });
          summaries[i] = summary(groups[i]);
          groups.erase(groups.begin() + static_cast<long>(j));
          summaries.erase(summaries.begin() + static_cast<long>(j));
          again = true;
        }
    }
  }

 private:
  double tolerance(double r) const {
    return std::max(def_.range_tolerance_m, def_.range_tolerance_fraction * r);
  }
  bool links(double range_a, double range_b) const {
    return std::abs(range_a - range_b) <= tolerance(std::min(range_a, range_b));
  }
  // Of the candidate groups, the one whose reading `end` (its last or its
  // first) is nearest in range to `range` and links to it; kNone if none.
  std::size_t nearest_linking(const std::vector<Group>& groups,
                              const std::vector<std::size_t>& candidates, double range,
                              bool last) const {
    std::size_t best = kNone;
    double best_diff = 0.0;
    for (const std::size_t g : candidates) {
      const double r = items_[last ? groups[g].back() : groups[g].front()].range;
      const double diff = std::abs(range - r);
      if (links(range, r) && (best == kNone || diff < best_diff)) {
        best = g;
        best_diff = diff;
      }
    }
    return best;
  }

  const std::vector<Item>& items_;
  const RcdDef& def_;
};

}  // namespace

double MeasuredFeature::width_rad() const {
  return ccw(bearing_from_rad, bearing_to_rad);
}

std::vector<MeasuredFeature> extract_features(const robot::Scan& scan, const RcdDef& def) {
  return extract_features(scan, def, nullptr);
}

std::vector<MeasuredFeature> extract_features(const robot::Scan& scan, const RcdDef& def,
                                              std::vector<std::vector<std::size_t>>* members) {
  const Vec2 centre = scan.start.position();
  std::vector<Item> items;
  for (std::size_t i = 0; i < scan.readings.size(); ++i) {
    const robot::ScanReading& r = scan.readings[i];
    if (!r.reading.range_m) continue;  // dropouts: the bearing gap rule splits regions
    const Vec2 dir{std::cos(r.bearing_rad), std::sin(r.bearing_rad)};
    const Vec2 offset = r.origin - centre;
    items.push_back({ccw(0.0, r.bearing_rad), *r.reading.range_m, offset,
                     *r.reading.range_m + dot(offset, dir), i});
  }
  std::vector<MeasuredFeature> out;
  if (members) members->clear();
  if (items.empty()) return out;
  std::stable_sort(items.begin(), items.end(), [](const Item& a, const Item& b) {
    return a.bearing < b.bearing || (a.bearing == b.bearing && a.range < b.range);
  });
  const RegionGrower grower(items, def);
  std::vector<Group> groups = grower.track();
  grower.join_seam(groups);
  std::vector<MeasuredFeature> summaries;
  for (const Group& g : groups) summaries.push_back(grower.summary(g));
  grower.join_side_by_side(groups, summaries);
  std::vector<std::pair<MeasuredFeature, std::vector<std::size_t>>> kept;
  for (std::size_t g = 0; g < groups.size(); ++g)
    if (static_cast<int>(groups[g].size()) >= def.min_readings &&
        summaries[g].width_rad() >= def.min_width_rad) {
      std::vector<std::size_t> readings;
      if (members)
        for (const std::size_t k : groups[g]) readings.push_back(items[k].reading);
      kept.emplace_back(summaries[g], std::move(readings));
    }
  std::stable_sort(kept.begin(), kept.end(), [](const auto& a, const auto& b) {
    return a.first.bearing_from_rad < b.first.bearing_from_rad;
  });
  for (auto& [region, readings] : kept) {
    out.push_back(region);
    if (members) members->push_back(std::move(readings));
  }
  return out;
}

}  // namespace sectornav::nav
