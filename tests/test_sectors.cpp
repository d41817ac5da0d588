// The sector overlay: the paper's figures as analytic cases, the sweep against
// the Fig. 4 reference, and the SectorMap queries against brute force.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <map>
#include <numbers>
#include <random>

#include "random_maps.hpp"
#include "scenario/scenario.hpp"
#include "sectornav/sectors/sector_map.hpp"

namespace sectornav::sectors {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
using Overlay = SectorMapDef::Overlay;

PolygonWithHoles rect(double x0, double y0, double x1, double y1) {
  return {{{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}, {}};
}

// label -> (count, total area)
std::map<std::vector<std::uint32_t>, std::pair<int, double>> by_label(
    const std::vector<Sector>& s) {
  std::map<std::vector<std::uint32_t>, std::pair<int, double>> m;
  for (const Sector& x : s) {
    m[x.features].first++;
    m[x.features].second += x.area_m2;
  }
  return m;
}

void expect_same_sectors(const std::vector<Sector>& a, const std::vector<Sector>& b) {
  const auto ma = by_label(a), mb = by_label(b);
  ASSERT_EQ(ma.size(), mb.size());
  for (const auto& [label, v] : ma) {
    ASSERT_TRUE(mb.count(label)) << "label missing from the reference";
    EXPECT_EQ(v.first, mb.at(label).first);
    EXPECT_NEAR(v.second, mb.at(label).second, 1e-9 * (1 + v.second));
  }
  // Sector by sector: the same multiset of (label, area).
  auto key = [](const std::vector<Sector>& s) {
    std::vector<std::pair<std::vector<std::uint32_t>, long long>> k;
    for (const Sector& x : s) k.emplace_back(x.features, std::llround(x.area_m2 * 1e9));
    std::sort(k.begin(), k.end());
    return k;
  };
  EXPECT_EQ(key(a), key(b));
}

const Map kRoom({{0, 0}, {10, 0}, {10, 10}, {0, 10}}, {});

TEST(Overlay, PaperFigure1TwoRegionsGiveThreeSectors) {
  for (const Overlay method : {Overlay::Sweep, Overlay::BooleanFig4}) {
    const auto s = overlay_regions(kRoom, {{rect(1, 1, 5, 4)}, {rect(3, 2, 8, 6)}}, method);
    const auto m = by_label(s);
    ASSERT_EQ(m.size(), 4u);
    EXPECT_EQ(m.at({0}), std::make_pair(1, 12.0 - 4.0));
    EXPECT_EQ(m.at({0, 1}), std::make_pair(1, 4.0));
    EXPECT_EQ(m.at({1}), std::make_pair(1, 20.0 - 4.0));
    EXPECT_EQ(m.at({}).first, 1);
    EXPECT_NEAR(m.at({}).second, 100.0 - 12 - 20 + 4, 1e-12);
  }
}

TEST(Overlay, PaperFigure3MultiComponentSectorsAndHoles) {
  for (const Overlay method : {Overlay::Sweep, Overlay::BooleanFig4}) {
    // A vertical strip across a horizontal bar: both split in two.
    const auto s = overlay_regions(kRoom, {{rect(1, 4, 9, 6)}, {rect(4, 1, 6, 9)}}, method);
    const auto m = by_label(s);
    EXPECT_EQ(m.at({0}), std::make_pair(2, 12.0));
    EXPECT_EQ(m.at({0, 1}), std::make_pair(1, 4.0));
    EXPECT_EQ(m.at({1}), std::make_pair(2, 12.0));
    // A region inside another: the outer sector has a hole.
    const auto t = overlay_regions(kRoom, {{rect(1, 1, 9, 9)}, {rect(4, 4, 6, 6)}}, method);
    for (const Sector& x : t)
      if (x.features == std::vector<std::uint32_t>{0}) {
        EXPECT_EQ(x.polygon.holes.size(), 1u);
        EXPECT_NEAR(x.area_m2, 64.0 - 4.0, 1e-12);
        EXPECT_NEAR(area(x.polygon), 60.0, 1e-12);
      }
    // A region with two components and a hole of its own.
    PolygonWithHoles ring = rect(1, 1, 5, 5);
    ring.holes.push_back({{2, 2}, {2, 3}, {3, 3}, {3, 2}});
    const auto u = overlay_regions(kRoom, {{ring, rect(6, 6, 9, 9)}}, method);
    EXPECT_EQ(by_label(u).at({0}), std::make_pair(2, 15.0 + 9.0));
    EXPECT_EQ(by_label(u).at({}).first, 2);  // the hole is a sector of its own
  }
}

TEST(Overlay, SweepEqualsTheFigure4ReferenceOnRandomMaps) {
  // The reference is quadratic: small maps keep this test to seconds.
  for (std::uint64_t seed = 11; seed <= 20; ++seed) {
    const Map map = testing::random_map(seed, 6 + static_cast<int>(seed % 3), 3, 6.0);
    const SonarDef sonar = SonarDef::limits(0.2, 1.5 + 0.3 * static_cast<double>(seed % 4),
                                            (10.0 + 3.0 * static_cast<double>(seed % 7)) * kDeg);
    const SectorMap sweep = SectorMap::build(map, sonar);
    const SectorMap ref = SectorMap::build(map, sonar, {Overlay::BooleanFig4});
    SCOPED_TRACE(seed);
    expect_same_sectors(sweep.sectors(), ref.sectors());
    double total = 0;
    for (const Sector& s : sweep.sectors()) total += s.area_m2;
    EXPECT_NEAR(total, map.free_area(), 1e-9 * map.free_area());  // sectors tile free space
  }
}

TEST(Overlay, SweepEqualsTheFigure4ReferenceOnThePaperLab) {
  const Scenario sc = load_scenario(SECTORNAV_SOURCE_DIR "/scenarios/paper_lab.yaml");
  const SectorMap sweep = SectorMap::build(sc.map, sc.sonar);
  const SectorMap ref = SectorMap::build(sc.map, sc.sonar, {Overlay::BooleanFig4});
  expect_same_sectors(sweep.sectors(), ref.sectors());
}

class LabQueries : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    scenario_ = new Scenario(load_scenario(SECTORNAV_SOURCE_DIR "/scenarios/paper_lab.yaml"));
    map_ = new SectorMap(SectorMap::build(scenario_->map, scenario_->sonar));
  }
  static void TearDownTestSuite() {
    delete map_;
    delete scenario_;
  }
  static double distance_to_sector_borders(Vec2 p) {
    double d = 1e300;
    for (const Sector& s : map_->sectors()) {
      if (!s.bounds.inflated(d).contains(p)) continue;
      d = std::min(d, distance_to_ring(s.polygon.outer, p));
      for (const Ring& h : s.polygon.holes) d = std::min(d, distance_to_ring(h, p));
    }
    return d;
  }
  static Scenario* scenario_;
  static SectorMap* map_;
};
Scenario* LabQueries::scenario_ = nullptr;
SectorMap* LabQueries::map_ = nullptr;

// Point location answers from a grid where a cell meets no edge of the
// overlay, and from the edges where one does: against the sectors' polygons
// everywhere, right up to the borders (0.1 mm to either side of every border
// edge, 0.3 mm about its vertices, and random points), not only where the
// test above looks.
TEST_F(LabQueries, LocateAgreesWithThePolygonsUpToTheBorders) {
  const auto brute = [](Vec2 p) {
    int id = -1;
    for (const Sector& s : map_->sectors())
      if (s.bounds.contains(p) && inside(s.polygon, p)) id = static_cast<int>(s.id);
    return id;
  };
  const auto check = [&](Vec2 p) {
    if (distance_to_sector_borders(p) < 1e-6) return 0;
    const auto got = map_->locate(p);
    EXPECT_EQ(got ? static_cast<int>(*got) : -1, brute(p)) << "(" << p.x << ", " << p.y << ")";
    return 1;
  };
  int checked = 0;
  for (const Sector& s : map_->sectors()) {
    std::vector<const Ring*> rings{&s.polygon.outer};
    for (const Ring& h : s.polygon.holes) rings.push_back(&h);
    for (const Ring* r : rings)
      for (std::size_t i = 0; i < r->size(); ++i) {
        const Vec2 a = (*r)[i], b = (*r)[(i + 1) % r->size()];
        const double len = norm(b - a);
        if (len < 1e-3) continue;
        const Vec2 n = Vec2{-(b - a).y, (b - a).x} * (1e-4 / len);
        for (const double t : {0.25, 0.5, 0.75}) {
          checked += check(a + (b - a) * t + n);
          checked += check(a + (b - a) * t - n);
        }
        // About the vertex, where two or more borders meet (the grid's
        // answer there is the wedge between them).
        for (int k = 0; k < 7; ++k) {
          const double turn = 0.3 + k * 2 * std::numbers::pi / 7;
          checked += check(a + Vec2{std::cos(turn), std::sin(turn)} * 3e-4);
        }
      }
  }
  std::mt19937_64 rng(11);
  const Box2 b = scenario_->map.bounds();
  std::uniform_real_distribution<double> ux(b.min.x, b.max.x), uy(b.min.y, b.max.y);
  for (int i = 0; i < 20000; ++i) checked += check({ux(rng), uy(rng)});
  EXPECT_GT(checked, 20000);
}

TEST_F(LabQueries, LocateAgreesWithBruteForceAndTheDefinition) {
  const Occluders occ(scenario_->map);
  const ScannabilityOracle oracle(occ, scenario_->sonar);
  std::mt19937_64 rng(7);
  const Box2 b = scenario_->map.bounds();
  std::uniform_real_distribution<double> ux(b.min.x, b.max.x), uy(b.min.y, b.max.y);
  int located = 0;
  for (int i = 0; i < 3000; ++i) {
    const Vec2 p{ux(rng), uy(rng)};
    const auto got = map_->locate(p);
    if (!scenario_->map.in_free_space(p)) {
      if (scenario_->map.clearance(p) > 1e-9) {
        EXPECT_FALSE(got.has_value());
      }
      continue;
    }
    if (distance_to_sector_borders(p) < 0.005 * scenario_->sonar.max_range_m) continue;
    int brute = -1;
    for (const Sector& s : map_->sectors())
      if (inside(s.polygon, p)) brute = static_cast<int>(s.id);
    ASSERT_TRUE(got.has_value());
    EXPECT_EQ(static_cast<int>(*got), brute);
    // The sector's label is exactly the set of features scannable from p.
    std::vector<std::uint32_t> truth;
    for (const Feature& f : map_->features())
      if (oracle.scannable(f, p)) truth.push_back(f.id);
    EXPECT_EQ(map_->features_of(*got), truth);
    ++located;
  }
  EXPECT_GT(located, 1000);
}

TEST_F(LabQueries, SectorsInAnEllipseCoverEverySampledPoint) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const Box2 b = scenario_->map.bounds();
  for (int trial = 0; trial < 30; ++trial) {
    Ellipse e{{b.min.x + u(rng) * (b.max.x - b.min.x), b.min.y + u(rng) * (b.max.y - b.min.y)},
              0.1 + 0.6 * u(rng),
              0.05 + 0.1 * u(rng),
              u(rng) * std::numbers::pi};
    const auto got = map_->sectors_in(e);
    for (int i = 0; i < 2000; ++i) {
      const double r = std::sqrt(u(rng)), a = 2 * std::numbers::pi * u(rng);
      const Vec2 p =
          e.center + rotated({e.semi_major_m * r * std::cos(a), e.semi_minor_m * r * std::sin(a)},
                             e.angle_rad);
      const auto s = map_->locate(p);
      if (s) {
        EXPECT_TRUE(std::count(got.begin(), got.end(), *s)) << "sector " << *s << " missed";
      }
    }
    // Ascending, each once (as a scan of every sector finds them; the
    // localizer's hypotheses list their sectors in this order).
    EXPECT_TRUE(std::adjacent_find(got.begin(), got.end(), std::greater_equal<>()) == got.end());
    // Nothing far away is reported.
    for (const std::uint32_t id : got)
      EXPECT_TRUE(map_->sectors()[id].bounds.overlaps(bounding_box(e.outer_polygon())));
  }
}

TEST_F(LabQueries, ExpectedFeatureBoundsHoldAtSampledPoints) {
  std::mt19937_64 rng(5);
  int checked = 0;
  for (const Sector& s : map_->sectors()) {
    if (s.area_m2 < 1e-3) continue;
    std::uniform_real_distribution<double> ux(s.bounds.min.x, s.bounds.max.x),
        uy(s.bounds.min.y, s.bounds.max.y);
    for (const std::uint32_t fid : s.features) {
      const ExpectedFeature ex = map_->expected(s.id, fid);
      const Feature& f = map_->features()[fid];
      for (int i = 0; i < 40; ++i) {
        const Vec2 p{ux(rng), uy(rng)};
        if (!inside(s.polygon, p)) continue;
        // Arcs are polylines: sector points may lie up to the chord error
        // (0.1% of max range) beyond the true range limits.
        const double tol = 1e-3 * scenario_->sonar.max_range_m;
        const double rmin = scenario_->sonar.min_range_m;
        if (f.kind == FeatureKind::Corner) {
          const double d = norm(f.a - p);
          EXPECT_TRUE(d >= ex.range_m.lo - tol && d <= ex.range_m.hi + tol)
              << s.id << "/" << fid << " d=" << d << " [" << ex.range_m.lo << ", " << ex.range_m.hi
              << "]";
          EXPECT_TRUE(ex.bearing_rad.contains(bearing(f.a - p))) << s.id << "/" << fid;
        } else {
          // The nearest echo a wall can give from p is at its perpendicular
          // distance, or at min range when that is nearer.
          const double nearest = std::max(rmin, dot(p - f.a, f.normal));
          EXPECT_TRUE(ex.range_m.contains(nearest))
              << s.id << "/" << fid << " d=" << nearest << " [" << ex.range_m.lo << ", "
              << ex.range_m.hi << "]";
          EXPECT_TRUE(ex.bearing_rad.contains(bearing(-f.normal)));
        }
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 2000);
}

TEST(AngleIntervals, WrapAround) {
  const AngleInterval i{170 * kDeg, 20 * kDeg};
  EXPECT_TRUE(i.contains(-175 * kDeg));
  EXPECT_TRUE(i.contains(175 * kDeg));
  EXPECT_FALSE(i.contains(0));
  EXPECT_TRUE((AngleInterval{0, 2 * std::numbers::pi}).contains(1.0));
}

}  // namespace
}  // namespace sectornav::sectors

namespace sectornav::sectors {
namespace {

// Bit-level fingerprint of a sector list: feature sets, areas and every vertex.
std::uint64_t fingerprint(const std::vector<Sector>& sectors) {
  std::uint64_t h = 1469598103934665603ull;  // FNV-1a
  auto mix = [&h](std::uint64_t v) {
    for (int i = 0; i < 8; ++i) {
      h ^= (v >> (8 * i)) & 0xff;
      h *= 1099511628211ull;
    }
  };
  auto bits = [](double d) {
    std::uint64_t u;
    std::memcpy(&u, &d, sizeof u);
    return u;
  };
  for (const Sector& s : sectors) {
    for (std::uint32_t f : s.features) mix(f);
    mix(bits(s.area_m2));
    for (Vec2 p : s.polygon.outer) {
      mix(bits(p.x));
      mix(bits(p.y));
    }
  }
  return h;
}

TEST(Determinism, TheSameMapGivesTheSameSectorsBitForBit) {
  const Scenario sc = load_scenario(SECTORNAV_SOURCE_DIR "/scenarios/paper_lab.yaml");
  const SectorMap first = SectorMap::build(sc.map, sc.sonar);
  const SectorMap other = SectorMap::build(testing::random_map(3, 7, 3, 6.0), sc.sonar);
  const SectorMap again = SectorMap::build(sc.map, sc.sonar);
  EXPECT_NE(fingerprint(first.sectors()), fingerprint(other.sectors()));
  EXPECT_EQ(fingerprint(first.sectors()), fingerprint(again.sectors()));
  // A regression pin, not a proof: the lab's recorded shape, 403 sectors with
  // this histogram. A change here is a change of results and must be
  // explained where it is made. That the sectors are right is tested
  // independently: Overlay.SweepEqualsTheFigure4ReferenceOnThePaperLab (the
  // paper's own overlay procedure on this map), the brute-force point checks
  // of test_visibility.cpp, and SimAgainstSectors.Lab (what the simulated
  // sonar hears lies in the sector's features).
  EXPECT_EQ(first.sectors().size(), 403u);
  EXPECT_EQ(first.visibility_histogram(),
            (std::vector<std::size_t>{11, 37, 54, 79, 83, 75, 43, 19, 2}));
}

}  // namespace
}  // namespace sectornav::sectors
