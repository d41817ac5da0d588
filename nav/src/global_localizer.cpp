#include "sectornav/nav/global_localizer.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <numbers>
#include <optional>
#include "sector_residuals.hpp"
#include "sectornav/nav/roadmap.hpp"

namespace sectornav::nav {

namespace detail {
// Each feature's view for the echoes' bearings (none for a corner).
struct WallViews {
  std::vector<std::optional<WallView>> of;
};
}  // namespace detail

namespace {

Vec2 dir(double a) {
  return {std::cos(a), std::sin(a)};
}

// Whether the straight way from `from`, |length_m| along `d` (against it
// when length_m < 0), lies in free space, tested every 5 cm: a robot that
// drove it moved freely.
bool free_way(const Map& map, Vec2 from, Vec2 d, double length_m) {
  for (double s = 0.0; s <= std::abs(length_m); s += 0.05)
    if (!map.in_free_space(from + d * (length_m < 0 ? -s : s))) return false;
  return true;
}

// The pose before `step` from the pose after it: the last turn undone,
// driven back, the first turn undone; none where the way back meets a wall
// (the robot moved freely).
std::optional<Pose2> before_step(const Map& map, const Pose2& at, const OdometryStep& step) {
  const double along = at.heading_rad - step.rot2_rad;
  const Vec2 d = dir(along);
  if (!free_way(map, at.position(), -d, step.trans_m)) return std::nullopt;
  return Pose2{at.x_m - d.x * step.trans_m, at.y_m - d.y * step.trans_m,
               wrap_angle(along - step.rot1_rad)};
}

// The prior a pose is fixed from where no belief came before it (a
// proposal, the first scan of a track): 0.1 m and 5 degrees.
Belief loose_prior(const Pose2& pose) {
  return Belief::at(pose, 0.1, 5 * std::numbers::pi / 180);
}

// A moved hypothesis gets a little room for the slip the motion model may
// not cover, before the next scan's fix.
void add_slip_room(Belief& b) {
  b.cov += Eigen::Vector3d(0.03 * 0.03, 0.03 * 0.03, 0.03 * 0.03).asDiagonal();
}

// The cells that hold a proposal already: open addressing with linear
// probing in one array. A scan proposes 10^4 to 10^6 poses, many in one
// cell; a node per cell (std::unordered_set) cost more to free than the
// proposals cost to make.
class CellSet {
 public:
  CellSet() { slots_.assign(std::size_t{1} << bits_, kEmpty); }
  /// Whether `key` was not there before.
  bool insert(long long key) {
    if (2 * (size_ + 1) > slots_.size()) grow();
    for (std::size_t i = slot(key);; i = (i + 1) & (slots_.size() - 1)) {
      if (slots_[i] == key) return false;
      if (slots_[i] == kEmpty) {
        slots_[i] = key;
        ++size_;
        return true;
      }
    }
  }

 private:
  static constexpr long long kEmpty = std::numeric_limits<long long>::min();
  std::size_t slot(long long key) const {
    return static_cast<std::size_t>((static_cast<std::uint64_t>(key) * 0x9E3779B97F4A7C15ULL) >>
                                    (64 - bits_));
  }
  void grow() {
    std::vector<long long> old(std::size_t{1} << ++bits_, kEmpty);
    old.swap(slots_);
    size_ = 0;
    for (const long long key : old)
      if (key != kEmpty) insert(key);
  }
  int bits_ = 12;
  std::size_t size_ = 0;
  std::vector<long long> slots_;
};

// The echo of each feature of `ids` at p, computed once per pose for every
// region of the scan: the range to its echo point (a wall's point nearest
// p, a corner itself) and the world bearing at which its region is centred
// (detail::predicted_centre; with `views`, a wall's by its WallView, the
// normal's without an arctangent where neither end cuts it).
struct Echo {
  double range_m, bearing_rad;
};
void echoes_at(const sectors::SectorMap& sm, const std::vector<std::uint32_t>& ids, Vec2 p,
               std::vector<Echo>& out, const detail::WallViews* views = nullptr) {
  out.clear();
  for (const std::uint32_t id : ids) {
    const sectors::Feature& f = sm.features()[id];
    const Vec2 q = echo_point(f, p);
    const double centre = views && views->of[id]
                              ? views->of[id]->centre(p)
                              : detail::predicted_centre(f, p, sm.sonar().max_incidence_rad);
    out.push_back({norm(q - p), centre});
  }
}

// The echo nearest to region m (heard along beta): its squared normalised
// distance (8 cm, 0.15 rad), capped at kUnexplained, and its index
// (echoes.size(): none below the cap).
constexpr double kUnexplained = 9.0;
// A predicted echo within this of a region's range (two standard deviations
// of the match) and among its bearings was heard in that region.
constexpr double kMergedRange_m = 0.16;
// A pose whose way back from an earlier scan meets a wall.
constexpr double kBlocked = 1e9;
std::pair<double, std::size_t> nearest_echo(const std::vector<Echo>& echoes,
                                            const MeasuredFeature& m, double beta) {
  double best = kUnexplained;
  std::size_t at = echoes.size();
  for (std::size_t k = 0; k < echoes.size(); ++k) {
    const double dr = (echoes[k].range_m - m.range_m) / 0.08;
    // The range alone already too far (dr^2 + db^2 >= dr^2 exactly, in
    // floating point too): the bearing's wrap, the costly part, is skipped.
    if (dr * dr >= best) continue;
    const double db = wrap_angle(echoes[k].bearing_rad - beta) / 0.15;
    const double d = dr * dr + db * db;
    if (d < best) {
      best = d;
      at = k;
    }
  }
  return {best, at};
}

// How far the scan is from what the map predicts at pose p: the features
// of the sector that holds p (those scannable there) against the regions of
// constant depth. Each region goes to the feature whose predicted echo
// (range and bearing) is nearest, costing its squared normalised distance
// (8 cm, 0.15 rad); a region that none explains costs 9 (an unknown
// obstacle, a ghost), a feature that no region explains 6 (a dropout) —
// unless its echo lies among a region's bearings at its range (heard in it)
// or beyond it (masked: a transducer reports the first echo).
double mismatch(const sectors::SectorMap& sm, const Pose2& p,
                const std::vector<MeasuredFeature>& measured, double odo,
                const detail::WallViews* views = nullptr) {
  const auto sector = sm.locate(p.position());
  if (!sector) return 1e6;
  // A scan that heard nothing: every feature scannable there is a dropout.
  if (measured.empty()) return 6.0 * static_cast<double>(sm.sectors()[*sector].features.size());
  thread_local std::vector<Echo> echoes;
  echoes_at(sm, sm.sectors()[*sector].features, p.position(), echoes, views);
  thread_local std::vector<char> heard;
  heard.assign(echoes.size(), 0);
  double cost = 0.0;
  for (const MeasuredFeature& m : measured) {
    const auto [best, at] = nearest_echo(echoes, m, p.heading_rad + (m.bearing_rad - odo));
    // A region of few readings (a ghost, a glancing echo) counts for less.
    cost += best * std::min(1.0, m.readings / 20.0);
    if (at < echoes.size()) heard[at] = 1;
  }
  // A feature whose echo falls within a region's bearings at its range was
  // heard in it: a corner at a wall's end, a short wall beside a long one,
  // merge into one region of constant depth under the wide beam. One
  // farther was masked by the region's nearer echo: the wide beam held both,
  // and each reading is the first echo (measured on AMROffice: a corner or
  // a wall behind a nearer short wall cost the true pose 6 each).
  for (std::size_t k = 0; k < echoes.size(); ++k) {
    if (heard[k]) continue;
    for (const MeasuredFeature& m : measured) {
      if (echoes[k].range_m - m.range_m < -kMergedRange_m) continue;
      // Counter-clockwise from the region's first bearing.
      double ahead = wrap_angle(echoes[k].bearing_rad - (p.heading_rad + m.bearing_from_rad - odo));
      if (ahead < 0.0) ahead += 2.0 * std::numbers::pi;
      if (ahead <= m.width_rad()) {
        heard[k] = 1;
        break;
      }
    }
  }
  for (const char h : heard) cost += h ? 0.0 : 6.0;
  return cost;
}

// The probe moves' clearance field: cells of 5 cm, distances up to 1 m (a
// probe move's clearance, clearance_m + clearance_per_m * s, is 0.38 m at
// its longest; where the robot stands nearer a wall, less).
constexpr double kClearanceCell_m = 0.05;
constexpr double kClearanceCap_m = 1.0;

}  // namespace

GlobalLocalizer::GlobalLocalizer(const sectors::SectorMap& sectors, const Map& map,
                                 LocalizerDef local, GlobalLocalizerDef def)
    : sectors_(sectors),
      map_(map),
      walls_(map, 0.02, def.score_cap_m, 0.5),
      clearance_(map, kClearanceCell_m, kClearanceCap_m, 0.5),
      local_(sectors,
             [&] {
               local.cut_region_share = def.cut_region_share;
               local.expected_regions = true;
               return local;
             }()),
      settle_(sectors,
              [&] {
                LocalizerDef d = local_.def();
                d.expected_edge_consensus = true;
                return d;
              }()),
      def_(def) {
  // Features that some sector sees together: the only pairs a scan can hold.
  const std::size_t n = sectors.features().size();
  std::vector<std::vector<char>> together(n, std::vector<char>(n, 0));
  for (const sectors::Sector& sec : sectors.sectors())
    for (const std::uint32_t a : sec.features)
      for (const std::uint32_t b : sec.features) together[a][b] = 1;
  walls_with_.resize(n);
  corners_with_.resize(n);
  echo_bearing_.resize(n);
  length_.resize(n);
  along_.resize(n);
  auto views = std::make_shared<detail::WallViews>();
  for (const sectors::Feature& f : sectors.features())
    views->of.push_back(f.kind == FeatureKind::Wall && f.length_m() > 0.0
                            ? std::optional{detail::WallView(f, sectors.sonar().max_incidence_rad)}
                            : std::nullopt);
  views_ = std::move(views);
  for (const sectors::Feature& f : sectors.features()) {
    echo_bearing_[f.id] = bearing(-f.normal);
    length_[f.id] = norm(f.b - f.a);
    if (length_[f.id] > 0.0) along_[f.id] = (f.b - f.a) * (1.0 / length_[f.id]);
  }
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = 0; b < n; ++b)
      if (a != b && together[a][b])
        (sectors.features()[b].kind == FeatureKind::Wall ? walls_with_ : corners_with_)[a]
            .push_back(static_cast<std::uint32_t>(b));
  // The walls by the bearing of their echo, for a window of bearings; a
  // wall's corners by how far along it they lie, for a window of positions.
  for (auto& ids : walls_with_)
    std::stable_sort(ids.begin(), ids.end(), [&](std::uint32_t x, std::uint32_t y) {
      return echo_bearing_[x] < echo_bearing_[y];
    });
  corner_along_.resize(n);
  corner_off_.resize(n);
  for (std::size_t a = 0; a < n; ++a) {
    const sectors::Feature& w = sectors.features()[a];
    if (w.kind != FeatureKind::Wall) continue;
    const auto along = [&](std::uint32_t c) {
      return dot(sectors.features()[c].a - w.a, along_[a]);
    };
    std::vector<std::uint32_t>& ids = corners_with_[a];
    std::stable_sort(ids.begin(), ids.end(),
                     [&](std::uint32_t x, std::uint32_t y) { return along(x) < along(y); });
    for (const std::uint32_t c : ids) {
      corner_along_[a].push_back(along(c));
      corner_off_[a].push_back(dot(sectors.features()[c].a - w.a, w.normal));
    }
  }
}

std::vector<PoseHypothesis> GlobalLocalizer::propose(const robot::Scan& scan,
                                                     const EarlierScan* earlier) const {
  const std::vector<MeasuredFeature> measured = extract_features(scan, local_.def().rcd);
  const double odo = scan.start.heading_rad;
  // The earlier scans' mismatch at a pose carried back move by move; none
  // where the way back meets a wall (the robot moved freely).
  std::vector<std::vector<MeasuredFeature>> measured_earlier;
  int earlier_scans = 0;
  for (const EarlierScan* e = earlier; e; e = e->before, ++earlier_scans)
    measured_earlier.push_back(extract_features(e->scan, local_.def().rcd));
  const auto earlier_cost = [&](const Pose2& now) -> std::optional<double> {
    double cost = 0.0;
    Pose2 at = now;
    std::size_t k = 0;
    for (const EarlierScan* e = earlier; e; e = e->before, ++k) {
      const std::optional<Pose2> then = before_step(map_, at, e->step);
      if (!then || !map_.in_free_space(then->position())) return std::nullopt;
      cost +=
          mismatch(sectors_, *then, measured_earlier[k], e->scan.start.heading_rad, views_.get());
      at = *then;
    }
    return cost;
  };
  std::vector<std::size_t> order(measured.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return measured[a].readings > measured[b].readings;
  });
  const auto& features = sectors_.features();
  // Proposals, one per 5 cm and 2 degrees.
  std::vector<Pose2> poses;
  std::vector<Vec2> cos_sin;  // of each proposal's heading
  CellSet seen;
  double last_heading = std::numeric_limits<double>::quiet_NaN();
  Vec2 last_cos_sin;
  const auto add = [&](Vec2 p, double heading) {
    // The cell first: the free-space test costs more than the look-up.
    const long long key = (static_cast<long long>(std::floor(p.x / 0.05)) * 1000003LL +
                           static_cast<long long>(std::floor(p.y / 0.05))) *
                              181LL +
                          static_cast<long long>(std::floor(heading / 0.035));
    if (seen.insert(key) && map_.in_free_space(p)) {
      // Most proposals in a row share their heading: its cosine and sine once.
      if (heading != last_heading) {
        last_heading = heading;
        last_cos_sin = {std::cos(heading), std::sin(heading)};
      }
      poses.push_back({p.x, p.y, heading});
      cos_sin.push_back(last_cos_sin);
    }
  };
  const double max_incidence = sectors_.sonar().max_incidence_rad;
  // A wall echoes wherever the incidence limit reaches it, also from a pose
  // whose foot lies beyond an end, by up to its distance times the limit's
  // tangent: the proposals' foot on a wall may lie that far (and 0.1 m)
  // past its ends.
  const double tan_incidence = std::tan(max_incidence);
  const auto reach = [&](double range_m) { return 0.1 + range_m * tan_incidence; };
  const std::size_t anchors =
      std::min<std::size_t>(order.size(), static_cast<std::size_t>(def_.anchors));
  for (std::size_t ai = 0; ai < anchors; ++ai) {
    const MeasuredFeature& m1 = measured[order[ai]];
    for (const sectors::Feature& w : features) {
      if (!views_->of[w.id]) continue;  // a corner (or a wall of no length)
      // The region taken for w's echo is centred, seen from p, in the middle
      // of the directions in which w echoes (detail::predicted_centre): on
      // its normal where the incidence limit bounds them on both sides, off
      // it towards the wall's middle where an end cuts them short (most
      // walls of a scanned building are short). The heading follows.
      const detail::WallView& view = *views_->of[w.id];
      const double relative = m1.bearing_rad - odo;
      const double normal_heading = wrap_angle(echo_bearing_[w.id] - relative);
      const auto heading_at = [&](Vec2 p) {
        const double c = view.centre(p);
        return c == echo_bearing_[w.id] ? normal_heading : wrap_angle(c - relative);
      };
      // Along the wall every 10 cm: where no second region fixes the
      // position (a corridor's parallel walls, one wall in range).
      for (double s = 0.05; s < view.length_m(); s += 0.1) {
        const Vec2 p = w.a + view.along() * s + w.normal * m1.range_m;
        add(p, heading_at(p));
      }
      for (std::size_t j = 0; j < measured.size(); ++j) {
        if (j == order[ai]) continue;
        const MeasuredFeature& m2 = measured[j];
        const double b2 = normal_heading + (m2.bearing_rad - odo);
        const Vec2 toward2 = dir(b2);
        // The walls heard along their normal within bearing_tol_rad of b2:
        // a window of the walls sorted by echo bearing (two where it wraps).
        const std::vector<std::uint32_t>& walls = walls_with_[w.id];
        const auto from_bearing = [&](double b) {
          return std::lower_bound(walls.begin(), walls.end(), b, [&](std::uint32_t id, double v) {
            return echo_bearing_[id] < v;
          });
        };
        const double lo = b2 - def_.bearing_tol_rad, hi = b2 + def_.bearing_tol_rad;
        const auto pair_wall = [&](std::uint32_t fid) {
          if (std::abs(wrap_angle(b2 - echo_bearing_[fid])) > def_.bearing_tol_rad) return;
          const sectors::Feature& f = features[fid];
          // n_w . (p - w.a) = r1, n_f . (p - f.a) = r2.
          const double det = cross(w.normal, f.normal);
          if (std::abs(det) < 0.35) return;
          const double c1 = m1.range_m + dot(w.normal, w.a), c2 = m2.range_m + dot(f.normal, f.a);
          const Vec2 p{(c1 * f.normal.y - c2 * w.normal.y) / det,
                       (w.normal.x * c2 - f.normal.x * c1) / det};
          if (!detail::foot_on_wall(f.a, along_[fid], length_[fid], p, reach(m2.range_m)) ||
              !view.foot_on(p, reach(m1.range_m)))
            return;
          add(p, heading_at(p));
        };
        const auto pair_window = [&](double a, double b) {
          for (auto it = from_bearing(a); it != walls.end() && echo_bearing_[*it] <= b; ++it)
            pair_wall(*it);
        };
        // echo_bearing_ lies in [-pi, pi]: the window, or its two parts.
        const double pi = std::numbers::pi;
        const double wlo = wrap_angle(lo), whi = wrap_angle(hi);
        if (wlo <= whi) {
          pair_window(wlo, whi);
        } else {
          pair_window(wlo, pi);
          pair_window(-pi, whi);
        }
        // The corners whose p (below) may have its foot on w: p lies
        // r2 * (toward2 . along) before the corner along w.
        const std::vector<double>& at = corner_along_[w.id];
        const double back_along = m2.range_m * dot(toward2, view.along());
        const double margin = reach(m1.range_m) + m2.range_m * max_incidence;
        const auto first = std::lower_bound(at.begin(), at.end(), back_along - margin);
        const auto last = std::upper_bound(first, at.end(), view.length_m() + margin + back_along);
        // p must lie as far from w as w's echo: the corner's bearing noise
        // moves p sideways, by pair_range_tol_per_m per metre of its range.
        // First from the corner's distance in front of w's line, before its
        // feature is looked at (w's heading may turn p by up to the
        // incidence limit, below), then from w's echo at p itself.
        const double tol = def_.pair_range_tol_m + m2.range_m * def_.pair_range_tol_per_m;
        const double off_before = m1.range_m + m2.range_m * dot(toward2, w.normal);
        const double off_tol = tol + m2.range_m * max_incidence;
        const std::vector<double>& off = corner_off_[w.id];
        for (auto it = first; it != last; ++it) {
          const std::size_t k = static_cast<std::size_t>(it - at.begin());
          if (std::abs(off[k] - off_before) > off_tol) continue;
          const std::uint32_t fid = corners_with_[w.id][k];
          const sectors::Feature& f = features[fid];
          Vec2 p = f.a - toward2 * m2.range_m;
          // Where w's region is centred off its normal, the corner's
          // bearing puts p elsewhere: once more from the heading there.
          // Where any of w's echoing directions meets it, that turns p
          // about the corner by the incidence limit at most, which moves
          // it along w by r2 times that at most: a p farther off w's ends
          // could come onto w only by a heading from w's nearer end,
          // which a pose with its foot on w does not hear alone.
          if (!view.foot_on(p, margin)) continue;
          const double heading = heading_at(p);
          if (heading != normal_heading)
            p = f.a - dir(heading + (m2.bearing_rad - odo)) * m2.range_m;
          // The corner within its wedge as seen from p.
          if (dot(p - f.a, f.normal) <= 0.0 || !view.foot_on(p, reach(m1.range_m))) continue;
          if (std::abs(norm(echo_point(w, p) - p) - m1.range_m) > tol) continue;
          add(p, heading);
        }
      }
    }
  }
  // Pre-score: each region's echo point should lie on the map's walls (the
  // distance field's look-up, capped).
  // The regions' offsets in the robot's frame once; each pose turns them.
  std::vector<Vec2> offsets;
  for (const MeasuredFeature& m : measured) offsets.push_back(dir(m.bearing_rad - odo) * m.range_m);
  // After a scan that proposed nothing, its mismatch weighs every pose:
  // one wall heard proposes poses along every wall, which the pre-score
  // cannot tell apart, and the earlier scan can (a pose it contradicts is
  // left out; one it cannot be from goes).
  const bool weigh_all = earlier && earlier->weigh_all;
  std::vector<double> before(weigh_all ? poses.size() : 0);
  for (std::size_t i = 0; i < before.size(); ++i)
    before[i] = earlier_cost(poses[i]).value_or(kBlocked);
  std::vector<std::pair<double, std::size_t>> scored;
  scored.reserve(poses.size());
  for (std::size_t i = 0; i < poses.size(); ++i) {
    if (weigh_all && before[i] >= kBlocked) continue;
    const double c = cos_sin[i].x, s = cos_sin[i].y;
    const Vec2 p = poses[i].position();
    double cost = weigh_all ? before[i] : 0.0;
    for (const Vec2 o : offsets)
      cost += walls_.distance({p.x + c * o.x - s * o.y, p.y + s * o.x + c * o.y});
    scored.push_back({cost, i});
  }
  // Screen: the best by the scan-to-sector mismatch, which knows what is
  // scannable where (the echo points of a pose turned by 90 degrees in a
  // rectangular room lie on walls too, but at angles no sonar hears).
  // A larger building holds more look-alike poses, as good by each measure
  // as the true one: both stages take a share of the proposals, within
  // bounds.
  const double proposals = static_cast<double>(scored.size());
  const auto share = [&](int at_least, double of, int at_most) {
    const double want =
        std::clamp(of * proposals, static_cast<double>(at_least), static_cast<double>(at_most));
    return std::min(scored.size(), static_cast<std::size_t>(want));
  };
  const std::size_t screened = share(def_.screen, def_.screen_share, def_.screen_max);
  std::partial_sort(scored.begin(), scored.begin() + static_cast<long>(screened), scored.end());
  scored.resize(screened);
  for (auto& [cost, i] : scored)
    cost = mismatch(sectors_, poses[i], measured, odo, views_.get()) +
           (weigh_all ? before[i] : earlier_cost(poses[i]).value_or(kBlocked));
  const std::size_t n = share(def_.refine, def_.refine_share, def_.refine_max);
  std::partial_sort(scored.begin(), scored.begin() + static_cast<long>(n), scored.end());
  // Refined: the best proposals but those within merge_m and merge_rad of
  // one refined before (on a 5 cm and 2 degree grid, the best few are
  // often one pose, which refines to one hypothesis).
  std::vector<PoseHypothesis> out;
  std::vector<Pose2> refined;
  for (std::size_t i = 0; i < n && scored[i].first < kBlocked; ++i) {
    const Pose2& start = poses[scored[i].second];
    if (std::any_of(refined.begin(), refined.end(),
                    [&](const Pose2& r) { return same_place(start, r); }))
      continue;
    refined.push_back(start);
    PoseHypothesis h;
    h.belief = loose_prior(start);
    const Localization l = local_.localize(h.belief, measured, odo);
    if (l.kind == LocalizationKind::Failed) continue;
    h.belief = l.belief;
    h.kind = l.kind;
    const std::optional<double> before = earlier_cost(h.belief.pose());
    if (!before) continue;
    h.cost = mismatch(sectors_, h.belief.pose(), measured, odo, views_.get()) + *before;
    h.scans = 1 + earlier_scans;
    out.push_back(h);
  }
  out = refine_and_merge(std::move(out));
  // A decided pose is fixed once more with the expected regions, which give
  // the heading (as a confirming scan's best do); the ranking stays.
  if (def_.polish > 0 && decided(out)) {
    const Localization l = local_.localize(out.front().belief, measured, odo, &scan);
    if (l.kind == LocalizationKind::Precise) out.front().belief = l.belief;
  }
  return out;
}

void GlobalLocalizer::settle(std::vector<PoseHypothesis>& hypotheses,
                             const robot::Scan& scan) const {
  if (hypotheses.empty()) return;
  PoseHypothesis& best = hypotheses.front();
  const std::vector<MeasuredFeature> measured = extract_features(scan, settle_.def().rcd);
  const Localization l = settle_.localize(best.belief, measured, scan.start.heading_rad, &scan);
  if (l.kind != LocalizationKind::Precise) return;
  const Pose2 a = l.belief.pose(), b = best.belief.pose();
  if (norm(a.position() - b.position()) > def_.settle_m ||
      std::abs(wrap_angle(a.heading_rad - b.heading_rad)) > def_.settle_rad)
    return;
  best.belief = l.belief;
}

namespace {
// refilter() leaves a precise best whose heading's and position's variances
// are within these.
constexpr double kRefilterHeadingVar_rad2 = (3.0 * kDeg) * (3.0 * kDeg);
constexpr double kRefilterPositionVar_m2 = 0.04 * 0.04;
}  // namespace

void GlobalLocalizer::refilter(PoseHypothesis& best, const std::vector<robot::Scan>& scans,
                               const std::vector<OdometryStep>& steps,
                               const MotionModelDef& motion) const {
  if (scans.size() < 2 || steps.size() + 1 != scans.size()) return;
  // A precise best whose heading is tight already has what the track adds.
  if (best.kind == LocalizationKind::Precise && best.belief.cov(2, 2) <= kRefilterHeadingVar_rad2 &&
      best.belief.cov(0, 0) + best.belief.cov(1, 1) <= kRefilterPositionVar_m2)
    return;
  // Where the first scan was taken, carried back move by move.
  Pose2 first = best.belief.pose();
  for (std::size_t k = steps.size(); k-- > 0;) {
    const std::optional<Pose2> then = before_step(map_, first, steps[k]);
    if (!then) return;
    first = *then;
  }
  Belief b = loose_prior(first);
  LocalizationKind last = LocalizationKind::Failed;
  for (std::size_t k = 0; k < scans.size(); ++k) {
    if (k > 0) {
      propagate(b, steps[k - 1], motion);
      add_slip_room(b);
    }
    const std::vector<MeasuredFeature> measured = extract_features(scans[k], local_.def().rcd);
    const Localization l = local_.localize(b, measured, scans[k].start.heading_rad, &scans[k]);
    last = l.kind;
    if (l.kind == LocalizationKind::Failed) continue;
    Belief fixed = l.belief;
    if (l.kind == LocalizationKind::Precise && k > 0) fuse_agreeing(b, fixed);
    b = fixed;
  }
  if (last == LocalizationKind::Failed || !same_place(b.pose(), best.belief.pose())) return;
  best.belief = b;
  if (last == LocalizationKind::Precise) best.kind = last;
}

bool GlobalLocalizer::same_place(const Pose2& a, const Pose2& b) const {
  return norm(a.position() - b.position()) < def_.merge_m &&
         std::abs(wrap_angle(a.heading_rad - b.heading_rad)) < def_.merge_rad;
}

bool GlobalLocalizer::short_of_clearance(Vec2 p, double need) const {
  // The distance to the walls moves by at most as much as the point does:
  // p's differs from its cell centre's, which the field holds (below the
  // cap exactly, to a float's rounding), by at most half a cell's diagonal.
  if (clearance_.covers(p)) {
    const double slack = 0.5 * std::numbers::sqrt2 * clearance_.resolution_m() + 1e-6;
    const double g = clearance_.distance(p);
    if (g - slack >= need) return false;
    if (g < clearance_.max_distance_m() && g + slack < need) return true;
  }
  return map_.clearance(p) < need;
}

double GlobalLocalizer::free_to_sample(Vec2 from, Vec2 d, double max_m) const {
  // Where the robot stands nearer a wall than the clearance, a move that
  // leaves the wall steeply enough is clear up to where the clearance is met.
  const double here = map_.clearance(from);
  double s = 0.0;
  for (; s <= max_m + 1e-9; s += 0.1)
    if (!map_.in_free_space(from + d * s) ||
        short_of_clearance(from + d * s, std::min(def_.clearance_m + def_.clearance_per_m * s,
                                                  here + def_.leave_per_m * s)))
      break;
  return s;
}

ProbeMove GlobalLocalizer::clear_part(const Pose2& pose, const ProbeMove& move) const {
  const double s =
      free_to_sample(pose.position(), dir(pose.heading_rad + move.turn_rad), move.forward_m);
  ProbeMove part = move;  // an exploring drive stays one, and ahead-only stays so
  if (s <= move.forward_m + 1e-9) part.forward_m = std::max(0.0, s - 0.1);
  return part;
}

std::vector<PoseHypothesis> GlobalLocalizer::refine_and_merge(std::vector<PoseHypothesis> h) const {
  std::sort(h.begin(), h.end(),
            [](const PoseHypothesis& a, const PoseHypothesis& b) { return a.cost < b.cost; });
  std::vector<PoseHypothesis> out;
  for (const PoseHypothesis& x : h) {
    if (std::none_of(out.begin(), out.end(), [&](const PoseHypothesis& y) {
          return same_place(x.belief.pose(), y.belief.pose());
        }))
      out.push_back(x);
    if (static_cast<int>(out.size()) >= def_.keep) break;
  }
  return out;
}

std::vector<PoseHypothesis> GlobalLocalizer::confirm(const std::vector<PoseHypothesis>& hypotheses,
                                                     const OdometryStep& step,
                                                     const MotionModelDef& motion,
                                                     const robot::Scan& scan,
                                                     const robot::Scan* before,
                                                     const EarlierScan* older) const {
  const std::vector<MeasuredFeature> measured = extract_features(scan, local_.def().rcd);
  // Each hypothesis moved by the step, before this scan's fix.
  std::vector<PoseHypothesis> moved;
  for (PoseHypothesis h : hypotheses) {
    // The robot moved freely: a hypothesis whose path meets a wall goes.
    const Pose2 from = h.belief.pose();
    if (!free_way(map_, from.position(), dir(from.heading_rad + step.rot1_rad), step.trans_m))
      continue;
    propagate(h.belief, step, motion);
    add_slip_room(h.belief);
    if (!map_.in_free_space(h.belief.pose().position())) continue;
    moved.push_back(h);
  }
  // The fix of a moved hypothesis by this scan; with `whole`, by the
  // localizer's model of the whole scan (its expected regions).
  const auto fix = [&](PoseHypothesis h,
                       const robot::Scan* whole) -> std::optional<PoseHypothesis> {
    if (measured.empty()) {
      // A scan that heard nothing fixes nothing (its localization fails),
      // but contradicts no pose in open space (the middle of a hall): each
      // keeps its moved belief and kind, and pays for the echoes it predicts
      // (mismatch's dropouts). On AMROffice the truth had gone with the rest
      // after a silent third scan, and the trial ended with no hypothesis.
      h.cost += mismatch(sectors_, h.belief.pose(), measured, scan.start.heading_rad, views_.get());
      ++h.scans;
      return h;
    }
    const Localization l = local_.localize(h.belief, measured, scan.start.heading_rad, whole);
    if (l.kind == LocalizationKind::Failed) return std::nullopt;
    // A precise fix and the moved estimate of the scans before are two
    // independent measurements of the pose: their product, where they agree.
    Belief fused = l.belief;
    if (l.kind == LocalizationKind::Precise) fuse_agreeing(h.belief, fused);
    h.belief = fused;
    h.kind = l.kind;
    h.cost += mismatch(sectors_, h.belief.pose(), measured, scan.start.heading_rad, views_.get());
    ++h.scans;
    return h;
  };
  std::vector<std::pair<PoseHypothesis, std::size_t>> fixed;  // and which moved one
  for (std::size_t i = 0; i < moved.size(); ++i)
    if (auto h = fix(moved[i], nullptr)) fixed.emplace_back(*h, i);
  // The best few again with the expected regions, which cost too much for
  // every hypothesis: they give the heading (docs/localization.md).
  std::stable_sort(fixed.begin(), fixed.end(),
                   [](const auto& a, const auto& b) { return a.first.cost < b.first.cost; });
  std::vector<PoseHypothesis> out;
  for (std::size_t k = 0; k < fixed.size(); ++k) {
    if (static_cast<int>(k) < def_.polish)
      if (auto h = fix(moved[fixed[k].second], &scan)) {
        out.push_back(*h);
        continue;
      }
    out.push_back(fixed[k].first);
  }
  // This scan's own proposals, weighed by the earlier ones: the truth that
  // the first one's proposals missed (their comparison with the survivors
  // is fair where each survivor has counted every earlier scan too).
  int earlier_scans = before ? 1 : 0;
  for (const EarlierScan* e = older; e; e = e->before) ++earlier_scans;
  const bool counted_all =
      std::all_of(hypotheses.begin(), hypotheses.end(),
                  [&](const PoseHypothesis& h) { return h.scans == earlier_scans; });
  std::vector<PoseHypothesis> kept = refine_and_merge(std::move(out));
  // Only where the best survivor explains this scan no better than
  // with one region left unexplained: the truth may be missing.
  const auto weak = [&] {
    return kept.empty() || mismatch(sectors_, kept.front().belief.pose(), measured,
                                    scan.start.heading_rad, views_.get()) > def_.weak_fit;
  };
  if (before && def_.propose_again && counted_all && !decided(kept) && weak()) {
    const EarlierScan earlier{*before, step, false, older};
    const std::vector<PoseHypothesis> fresh = propose(scan, &earlier);
    kept.insert(kept.end(), fresh.begin(), fresh.end());
    kept = refine_and_merge(std::move(kept));
  }
  return kept;
}

namespace {

// Whether the scan heard something within `reach_m` of the robot's position
// after it, within 25 degrees of the odometry direction `direction_rad`.
bool heard_ahead(const robot::Scan& scan, double direction_rad, double reach_m) {
  for (const robot::ScanReading& r : scan.readings) {
    if (!r.reading.range_m) continue;
    const Vec2 echo = r.origin + dir(r.bearing_rad) * *r.reading.range_m;
    const Vec2 v = echo - scan.end.position();
    if (norm(v) < reach_m &&
        std::abs(wrap_angle(bearing(v) - direction_rad)) < 25.0 * std::numbers::pi / 180)
      return true;
  }
  return false;
}

// The echoes a scan at p would hear, in the robot's frame: range and
// bearing relative to the heading of each feature scannable there (none
// outside every sector).
std::vector<Echo> predicted_echoes(const sectors::SectorMap& sm, const Pose2& p,
                                   const detail::WallViews* views) {
  std::vector<Echo> out;
  const auto sector = sm.locate(p.position());
  if (!sector) return out;
  echoes_at(sm, sm.sectors()[*sector].features, p.position(), out, views);
  for (Echo& e : out) e.bearing_rad = wrap_angle(e.bearing_rad - p.heading_rad);
  return out;
}

// How differently two poses would hear a scan: each predicted echo of one
// against the nearest of the other (squared normalised distance, 8 cm and
// 0.15 rad, capped at 9 as the mismatch caps a region), summed, the mean of
// both ways: what the scan's cost would tell them apart by. A sum, not a
// mean per echo: one echo heard by one and not the other (a doorway above
// the robot in one room, a wall in its look-alike) tells them apart however
// many walls both hear alike.
double echo_distance(const std::vector<Echo>& a, const std::vector<Echo>& b) {
  const auto one_way = [](const std::vector<Echo>& from, const std::vector<Echo>& to) {
    double sum = 0.0;
    for (const Echo& e : from) {
      double best = kUnexplained;
      for (const Echo& e2 : to) {
        const double dr = (e.range_m - e2.range_m) / 0.08;
        if (dr * dr >= best) continue;  // as nearest_echo
        const double db = wrap_angle(e.bearing_rad - e2.bearing_rad) / 0.15;
        best = std::min(best, dr * dr + db * db);
      }
      sum += best;
    }
    return sum;
  };
  return 0.5 * (one_way(a, b) + one_way(b, a));
}

}  // namespace

std::vector<ProbeMove> GlobalLocalizer::probes(const std::vector<PoseHypothesis>& hypotheses,
                                               const robot::Scan* scan) const {
  // How likely each hypothesis is against the best: the cost is minus twice
  // a log-likelihood, so exp(-(cost - best) / 2).
  const double best_cost = hypotheses.empty() ? 0.0 : hypotheses.front().cost;
  std::vector<double> weight;
  double all_weight = 0.0;
  for (const PoseHypothesis& h : hypotheses) {
    weight.push_back(std::exp(-0.5 * std::max(0.0, h.cost - best_cost)));
    all_weight += weight.back();
  }
  struct Candidate {
    ProbeMove move;
    double value;
  };
  std::vector<Candidate> c;
  constexpr double kForwards[] = {0.6, 1.0, 1.5};
  // Every 22.5 degrees (the multiples of 45 first, for the order of equal
  // values): a doorway that tells two look-alike rooms apart is often
  // between two of 45.
  constexpr double kTurns_deg[] = {0.0,  90.0,  -90.0, 180.0, 45.0,  -45.0,  135.0, -135.0,
                                   22.5, -22.5, 67.5,  -67.5, 112.5, -112.5, 157.5, -157.5};
  std::vector<double> free_to(hypotheses.size());
  std::vector<Vec2> heading_to(hypotheses.size());  // each one's direction after the turn
  for (const double turn_deg : kTurns_deg) {
    const double turn = turn_deg * std::numbers::pi / 180;
    // Along each hypothesis's path, the first sample (every 0.1 m) that is
    // not free with clearance: the three lengths share their samples.
    for (std::size_t i = 0; i < hypotheses.size(); ++i) {
      const Pose2 p = hypotheses[i].belief.pose();
      const Vec2 d = heading_to[i] = dir(p.heading_rad + turn);
      free_to[i] = free_to_sample(p.position(), d, kForwards[2]);
    }
    for (const double forward : kForwards) {
      if (scan && heard_ahead(*scan, scan->start.heading_rad + turn, forward + 0.35)) continue;
      std::vector<std::vector<Echo>> heard;
      bool best_free = true;
      std::size_t free_count = 0;
      double blocked_weight = 0.0;  // of the hypotheses the move takes into a wall
      for (std::size_t i = 0; i < hypotheses.size(); ++i) {
        const Pose2 p = hypotheses[i].belief.pose();
        const bool free = free_to[i] > forward + 1e-9;
        if (i == 0) best_free = free;
        free_count += free;
        if (!free) blocked_weight += weight[i];
        // A hypothesis the move would take into a wall is told apart from
        // every other (the robot moved freely, so it goes): it hears nothing.
        if (free) {
          const Vec2 end = p.position() + heading_to[i] * forward;
          heard.push_back(
              predicted_echoes(sectors_, {end.x, end.y, p.heading_rad + turn}, views_.get()));
        } else {
          heard.emplace_back();
        }
      }
      if (free_count == 0) continue;
      // How far apart the move sets the hypotheses: over the pairs, how
      // surely the next scan tells each pair apart, 1 - exp(-D / telling_cost)
      // with D the cost by which what they would hear after it differs (1
      // for a hypothesis the move takes into a wall), each pair by the
      // product of their likelihoods. The move that sets the likely ones
      // apart wins, not the one that tells the hopeless ones from the rest.
      double apart = 0.0, all_pairs = 0.0;
      for (std::size_t i = 0; i < heard.size(); ++i)
        for (std::size_t j = i + 1; j < heard.size(); ++j) {
          const double w = weight[i] * weight[j];
          all_pairs += w;
          const bool into_wall = heard[i].empty() != heard[j].empty();
          apart +=
              w * (into_wall
                       ? 1.0
                       : 1.0 - std::exp(-echo_distance(heard[i], heard[j]) / def_.telling_cost));
        }
      const double told_apart = all_pairs > 0.0 ? apart / all_pairs : 0.0;
      // Safe first: the hypotheses it would take into a wall hold at most
      // blocked_share of the likelihood (whichever of the others is true, the
      // robot touches nothing; a look-alike that unlikely must not hold back
      // the move that tells the likely ones apart); then free for the most
      // likely, then telling apart and ending where the best localizes
      // precisely, then free for the others; the shorter where equal.
      const bool safe = blocked_weight <= def_.blocked_share * all_weight;
      // Where the best would scan next: a sector that localizes precisely
      // lets the search decide there.
      double precise_end = 0.0;
      if (best_free && def_.precise_end_value != 0.0) {
        const auto sector =
            sectors_.locate(hypotheses.front().belief.pose().position() + heading_to[0] * forward);
        if (sector && localizability(sectors_, *sector) == Localizability::Precise)
          precise_end = def_.precise_end_value;
      }
      c.push_back({{turn, forward},
                   10000.0 * safe + 1000.0 * best_free + 100.0 * told_apart + precise_end +
                       static_cast<double>(free_count) - (forward > 0.7 ? 0.5 : 0.0)});
    }
  }
  std::stable_sort(c.begin(), c.end(),
                   [](const Candidate& a, const Candidate& b) { return a.value > b.value; });
  std::vector<ProbeMove> out;
  for (const Candidate& x : c) out.push_back(x.move);
  return out;
}

std::vector<ProbeMove> GlobalLocalizer::explore(const robot::Scan& scan, bool along_wall) const {
  // Away from the nearest echo, then across it, a metre or less.
  const std::vector<MeasuredFeature> measured = extract_features(scan, local_.def().rcd);
  double away = 0.0;
  double nearest = 1e300;
  for (const MeasuredFeature& m : measured)
    if (m.range_m < nearest) {
      nearest = m.range_m;
      away = wrap_angle(m.bearing_rad - scan.start.heading_rad + std::numbers::pi);
    }
  // Nothing heard in a whole turn: no wall's normal meets it within the
  // range, so the way is clear but for a wall's end. First an exploring
  // drive, on until an echo is heard near (a hall's middle can be farther
  // from its walls than a fixed move goes); where none can start, as far
  // as the range allows.
  const bool silent =
      scan.complete && std::none_of(scan.readings.begin(), scan.readings.end(),
                                    [](const robot::ScanReading& r) { return r.reading.range_m; });
  const double far = std::max(1.0, sectors_.sonar().max_range_m - def_.explore_margin_m);
  std::vector<ProbeMove> out;
  const std::vector<double> lengths =
      silent ? std::vector<double>{far, 1.0} : std::vector<double>{1.0, 0.6};
  const std::array<double, 3> turns{0.0, 0.5 * std::numbers::pi, -0.5 * std::numbers::pi};
  // Only an echo ahead ends it: a box the map lacks beside the way, heard
  // from the middle of a hall, is passed (on AMROffice a scan beside such a
  // box heard it alone, and its faces fit a look-alike of the map).
  if (silent && def_.explore_stop_m > 0.0)
    for (const double turn : turns)
      out.push_back({wrap_angle(away + turn), std::max(far, def_.explore_reach_m),
                     def_.explore_stop_m, true});
  // Something heard: along it (a wall's corners are at its ends), on until
  // an echo ahead.
  if (along_wall && !silent && !measured.empty() && def_.explore_stop_m > 0.0)
    for (const double turn : {0.5 * std::numbers::pi, -0.5 * std::numbers::pi})
      out.push_back({wrap_angle(away + turn), def_.explore_reach_m, def_.explore_stop_m, true});
  for (const double turn : turns)
    for (const double forward : lengths) out.push_back({wrap_angle(away + turn), forward});
  return out;
}

GlobalSearch::GlobalSearch(const GlobalLocalizer& global, const MotionModelDef& motion,
                           robot::Scan first, bool on_the_way)
    : global_(global), motion_(motion), on_the_way_(on_the_way) {
  hypotheses_ = global_.propose(first);
  first_proposals_ = hypotheses_.size();
  scans_.push_back(std::move(first));
}

bool GlobalSearch::decided() const {
  return !hypotheses_.empty() && GlobalLocalizer::decided(hypotheses_);
}

bool GlobalSearch::lost() const {
  return on_the_way_ ? hypotheses_.empty() : GlobalLocalizer::lost(hypotheses_);
}

std::vector<ProbeMove> GlobalSearch::moves() const {
  return lost() ? global_.explore(scans_.back(), !on_the_way_)
                : global_.probes(hypotheses_, &scans_.back());
}

void GlobalSearch::moved(const OdometryStep& step, robot::Scan scan) {
  const bool was_lost = lost();
  scans_.push_back(std::move(scan));
  steps_.push_back(step);
  const robot::Scan& before = scans_[scans_.size() - 2];
  if (was_lost) {
    const EarlierScan earlier{before, step};
    hypotheses_ = global_.propose(scans_.back(), &earlier);
    return;
  }
  // Up to the scan GlobalLocalizerDef::propose_again_until, the scans
  // before `before` as well, the latest first, each with its step to the
  // next: this scan's own proposals are weighed by all of them.
  const std::size_t n = scans_.size();
  if (static_cast<int>(n) > global_.def().propose_again_until) {
    hypotheses_ = global_.confirm(hypotheses_, step, motion_, scans_.back());
    return;
  }
  std::vector<EarlierScan> older;
  older.reserve(n - 2);
  for (std::size_t i = n - 2; i-- > 0;) older.push_back({scans_[i], steps_[i], false});
  for (std::size_t k = 1; k < older.size(); ++k) older[k - 1].before = &older[k];
  hypotheses_ = global_.confirm(hypotheses_, step, motion_, scans_.back(), &before,
                                older.empty() ? nullptr : &older.front());
}

void GlobalSearch::settle() {
  if (!hypotheses_.empty()) global_.refilter(hypotheses_.front(), scans_, steps_, motion_);
  global_.settle(hypotheses_, scans_.back());
}

std::size_t most_likely_near(const std::vector<PoseHypothesis>& hypotheses, Vec2 prior,
                             double sigma_m) {
  std::size_t pick = 0;
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < hypotheses.size(); ++i) {
    const double d = norm(hypotheses[i].belief.pose().position() - prior) / sigma_m;
    if (hypotheses[i].cost + d * d < best) {
      best = hypotheses[i].cost + d * d;
      pick = i;
    }
  }
  return pick;
}

bool GlobalLocalizer::lost(const std::vector<PoseHypothesis>& h) {
  return std::none_of(h.begin(), h.end(),
                      [](const PoseHypothesis& x) { return x.kind == LocalizationKind::Precise; });
}

bool GlobalLocalizer::decided(const std::vector<PoseHypothesis>& h, double margin) {
  if (h.size() == 1) return h.front().kind == LocalizationKind::Precise;
  return h.size() > 1 && h.front().scans >= 2 && h.front().kind == LocalizationKind::Precise &&
         h[1].cost - h.front().cost > margin;
}

double scan_mismatch(const sectors::SectorMap& sectors, const Pose2& pose,
                     const std::vector<MeasuredFeature>& measured, double odometry_heading_rad) {
  return mismatch(sectors, pose, measured, odometry_heading_rad);
}

double explained_share(const sectors::SectorMap& sectors, const Pose2& pose,
                       const std::vector<MeasuredFeature>& measured, double odometry_heading_rad) {
  const auto sector = sectors.locate(pose.position());
  if (!sector) return 0.0;
  std::vector<Echo> echoes, ahead;
  echoes_at(sectors, sectors.sectors()[*sector].features, pose.position(), echoes);
  double all = 0.0, explained = 0.0;
  for (const MeasuredFeature& m : measured) {
    const double beta = pose.heading_rad + (m.bearing_rad - odometry_heading_rad);
    all += m.readings;
    bool heard = nearest_echo(echoes, m, beta).second < echoes.size();
    if (!heard && m.origin_along_m > 0.0) {
      // The transducers stand ahead of the centre and the range counts from
      // them: a wall up to max_range + origin_along_m from the centre is
      // heard, and is scannable in the sector where they stand, not the
      // centre's.
      const auto there = sectors.locate(pose.position() + dir(beta) * m.origin_along_m);
      if (there && *there != *sector) {
        echoes_at(sectors, sectors.sectors()[*there].features, pose.position(), ahead);
        heard = nearest_echo(ahead, m, beta).second < ahead.size();
      }
    }
    if (heard) explained += m.readings;
  }
  return all > 0.0 ? explained / all : 1.0;
}

}  // namespace sectornav::nav
