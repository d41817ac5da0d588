// Visibility regions of single features: analytic areas, components and
// holes, and agreement with the definition at random points.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "random_maps.hpp"
#include "sectornav/sectors/sector_map.hpp"

namespace sectornav::sectors {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

const VisibilityRegion& region_of(const SectorMap& sm, Vec2 a, Vec2 b) {
  for (const Feature& f : sm.features())
    if (f.a == a && f.b == b) return sm.visibility()[f.id];
  throw std::runtime_error("no such feature");
}

// The area swept by a wall of length L with range [rmin, rmax] and incidence
// limit theta, with no occlusion, by numerical integration over the height v:
// at height v the region is [-reach, L - lo] u [lo, L + reach].
double analytic_wall_area(double L, double rmin, double rmax, double theta) {
  const int n = 400000;
  double sum = 0.0;
  for (int i = 0; i < n; ++i) {
    const double v = rmax * (i + 0.5) / n;
    const double reach = std::min(std::sqrt(rmax * rmax - v * v), v * std::tan(theta));
    const double lo = v < rmin ? std::sqrt(rmin * rmin - v * v) : 0.0;
    if (lo > reach) continue;
    sum += 2 * (L - lo + reach) - std::max(0.0, L - 2 * lo);
  }
  return sum * rmax / n;
}

TEST(Visibility, FreeStandingWallMatchesTheSweptArea) {
  const double L = 2.0;
  const Map map({{0, 0}, {30, 0}, {30, 30}, {0, 30}},
                {{{14, 15}, {14 + L, 15}, {14 + L, 15.02}, {14, 15.02}}});
  for (const double theta : {10.0, 15.0, 30.0}) {
    const SonarDef sonar = SonarDef::limits(0.3, 3.0, theta * kDeg);
    const SectorMap sm = SectorMap::build(map, sonar);
    const VisibilityRegion& top = region_of(sm, {14, 15.02}, {14 + L, 15.02});
    const double exact = analytic_wall_area(L, 0.3, 3.0, theta * kDeg);
    EXPECT_NEAR(top.area_m2, exact, 2e-3 * exact) << "theta " << theta;
    EXPECT_EQ(top.components.size(), 1u);
  }
}

TEST(Visibility, CornerIsAQuarterAnnulus) {
  const Map map({{0, 0}, {30, 0}, {30, 30}, {0, 30}}, {});
  const SonarDef sonar = SonarDef::limits(0.3, 3.0, 15 * kDeg);
  const SectorMap sm = SectorMap::build(map, sonar);
  const Feature* corner = nullptr;
  for (const Feature& f : sm.features())
    if (f.kind == FeatureKind::Corner && f.a == Vec2{0, 0}) corner = &f;
  ASSERT_NE(corner, nullptr);
  const double exact = std::numbers::pi / 4 * (9.0 - 0.09);
  EXPECT_NEAR(sm.visibility()[corner->id].area_m2, exact, 2e-3 * exact);
}

TEST(Visibility, TallBlockerSplitsAWallRegionInTwo) {
  // A pillar in front of the bottom wall, taller than max range.
  const Map map({{0, 0}, {12, 0}, {12, 12}, {0, 12}},
                {{{5.5, 0.1}, {6.5, 0.1}, {6.5, 4}, {5.5, 4}}});
  const SectorMap sm = SectorMap::build(map, SonarDef::limits(0.2, 3.0, 15 * kDeg));
  EXPECT_EQ(region_of(sm, {0, 0}, {12, 0}).components.size(), 2u);
}

TEST(Visibility, SmallBlockerLeavesAHole) {
  const Map map({{0, 0}, {12, 0}, {12, 12}, {0, 12}},
                {{{5.9, 1.0}, {6.1, 1.0}, {6.1, 1.2}, {5.9, 1.2}}});
  const SectorMap sm = SectorMap::build(map, SonarDef::limits(0.2, 3.0, 15 * kDeg));
  const VisibilityRegion& bottom = region_of(sm, {0, 0}, {12, 0});
  ASSERT_EQ(bottom.components.size(), 1u);
  ASSERT_EQ(bottom.components[0].holes.size(), 1u);
  // The hole holds the blocker and its shadow: more than the blocker's own area.
  EXPECT_GT(std::abs(signed_area(bottom.components[0].holes[0])), 0.04 * 1.5);
}

double distance_to_region(const VisibilityRegion& v, Vec2 p) {
  double d = 1e300;
  for (const PolygonWithHoles& c : v.components) {
    d = std::min(d, distance_to_ring(c.outer, p));
    for (const Ring& h : c.holes) d = std::min(d, distance_to_ring(h, p));
  }
  return d;
}

bool in_region(const VisibilityRegion& v, Vec2 p) {
  for (const PolygonWithHoles& c : v.components)
    if (inside(c, p)) return true;
  return false;
}

// Every point farther than 0.5% of max range from a region boundary agrees
// with the definition (DESIGN.md).
void check_against_oracle(const Map& map, const SonarDef& sonar, std::uint64_t seed, int points) {
  const SectorMap sm = SectorMap::build(map, sonar);
  const Occluders occ(map);
  const ScannabilityOracle oracle(occ, sonar);
  std::mt19937_64 rng(seed);
  const Box2 b = map.bounds();
  std::uniform_real_distribution<double> ux(b.min.x, b.max.x), uy(b.min.y, b.max.y);
  int checked = 0, wrong = 0;
  for (int i = 0; i < points; ++i) {
    const Vec2 p{ux(rng), uy(rng)};
    if (!map.in_free_space(p)) continue;
    for (const Feature& f : sm.features()) {
      const VisibilityRegion& v = sm.visibility()[f.id];
      if (distance_to_region(v, p) <= 0.005 * sonar.max_range_m) continue;
      ++checked;
      if (in_region(v, p) != oracle.scannable(f, p)) {
        ++wrong;
        ADD_FAILURE() << "feature " << f.id << " at (" << p.x << ", " << p.y << "): region says "
                      << in_region(v, p) << ", definition says " << oracle.scannable(f, p);
      }
    }
  }
  EXPECT_EQ(wrong, 0);
  EXPECT_GT(checked, points);  // the check saw many (point, feature) pairs
}

TEST(Visibility, AgreesWithTheDefinitionOnRandomMaps) {
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    SCOPED_TRACE(seed);
    const Map map = testing::random_map(seed, 9, 5, 10.0);
    check_against_oracle(map,
                         SonarDef::limits(0.2, 2.5 + 0.5 * static_cast<double>(seed % 3),
                                          (10.0 + 4.0 * seed) * kDeg),
                         seed, 300);
  }
}

}  // namespace
}  // namespace sectornav::sectors
