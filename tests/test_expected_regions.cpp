// The expected regions (nav/src/expected_regions.hpp): an expected echo
// against a brute-force fan of rays, the regions of a scan at the true pose
// against the measured ones, and what they do for the localizer's heading on
// the office floor against the bare features' bearings.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "../nav/src/expected_regions.hpp"
#include "../nav/src/sector_residuals.hpp"
#include "scenario/scenario.hpp"
#include "sectornav/core/rng.hpp"
#include "sectornav/nav/sector_localizer.hpp"
#include "sectornav/sim/sim_robot.hpp"

namespace sectornav::nav {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

Scenario load(const char* name) {
  return load_scenario(std::string(SECTORNAV_SOURCE_DIR) + "/scenarios/" + name);
}

// The first echo by brute force: 6001 rays across the beam, each against
// every wall (a hit in front of it within the incidence limit echoes), the
// nearest kept; then the nearest corner in the beam, seen from its wedge, no
// farther than the echo resolution beyond it.
double fan_echo(const std::vector<sectors::Feature>& all, const SonarDef& sonar, Vec2 o,
                double axis, std::int64_t& heard) {
  double first = 1e300;
  heard = -1;
  const int n = 6001;
  for (int i = 0; i < n; ++i) {
    const double a = axis + sonar.beam_half_angle_rad * (-1.0 + 2.0 * i / (n - 1));
    const Vec2 d{std::cos(a), std::sin(a)};
    for (const sectors::Feature& f : all) {
      if (f.kind != sectors::FeatureKind::Wall) continue;
      const double towards = -dot(d, f.normal);  // cosine of the incidence angle
      if (towards <= 0.0 || dot(o - f.a, f.normal) <= 0.0) continue;
      const double t = dot(f.a - o, f.normal) / dot(d, f.normal);
      const Vec2 hit = o + d * t;
      const double s = dot(hit - f.a, f.b - f.a) / dot(f.b - f.a, f.b - f.a);
      if (s < 0.0 || s > 1.0 || towards < std::cos(sonar.max_incidence_rad)) continue;
      if (t >= sonar.min_range_m && t <= sonar.max_range_m && t < first) {
        first = t;
        heard = f.id;
      }
    }
  }
  double corner = 1e300;
  for (const sectors::Feature& f : all) {
    if (f.kind != sectors::FeatureKind::Corner) continue;
    const Vec2 to = f.a - o;
    const double r = norm(to);
    if (r < sonar.min_range_m || r > sonar.max_range_m || r > first + sonar.echo_resolution_m)
      continue;
    if (std::abs(wrap_angle(bearing(to) - axis)) > sonar.beam_half_angle_rad) continue;
    if (cross(f.wedge_from, -to) <= 0.0 || cross(-to, f.wedge_to) <= 0.0) continue;
    if (r < corner) {
      corner = r;
      heard = f.id;
    }
  }
  if (corner < 1e300) return std::min(corner, first);
  return first < 1e300 ? first : -1.0;
}

// At random transducer positions and beam axes on the lab, the expected
// echo is the brute-force fan's within a millimetre (the fan's rays are
// 0.005 degrees apart), and the same feature is heard; the cases met include
// walls heard on their normal, off it at the beam's or the wall's edge, and
// corners.
TEST(ExpectedRegions, AnEchoIsThatOfAFanOfRays) {
  const Scenario sc = load("paper_lab.yaml");
  const sectors::SectorMap sm = sectors::SectorMap::build(sc.map, sc.sonar);
  std::vector<std::uint32_t> ids;
  for (const sectors::Feature& f : sm.features()) ids.push_back(f.id);
  const Box2 b = sc.map.bounds();
  Rng rng(3);
  int walls = 0, corners = 0, silent = 0;
  for (int k = 0; k < 300;) {
    const Vec2 o{b.min.x + rng.uniform() * (b.max.x - b.min.x),
                 b.min.y + rng.uniform() * (b.max.y - b.min.y)};
    if (!sc.map.in_free_space(o)) continue;
    ++k;
    const double axis = 2.0 * std::numbers::pi * rng.uniform();
    std::int64_t got = -2, want = -2;
    const double r = detail::expected_echo(sm.features(), ids, sm.sonar(), o, axis, got);
    const double brute = fan_echo(sm.features(), sm.sonar(), o, axis, want);
    if (brute < 0.0) {
      EXPECT_LT(r, 0.0) << "at " << o.x << ", " << o.y << ", axis " << axis;
      ++silent;
      continue;
    }
    EXPECT_NEAR(r, brute, 1e-3) << "at " << o.x << ", " << o.y << ", axis " << axis;
    EXPECT_EQ(got, want) << "at " << o.x << ", " << o.y << ", axis " << axis;
    (sm.features()[static_cast<std::size_t>(want)].kind == sectors::FeatureKind::Corner ? corners
                                                                                        : walls)++;
  }
  EXPECT_GT(walls, 50);
  EXPECT_GT(corners, 10);
  EXPECT_GT(silent, 10);
}

struct HeadingErrors {
  std::vector<double> with, without;
  int cut = 0;  // regions whose centre the bare feature's bearing misses by over 4 degrees
  int cut_explained = 0;  // ... which their twin's centre holds within 2 degrees
};

// Scans at random true poses on the office floor (noise as simulated), each
// localized from a tight prior (2 cm, 0.5 degrees) with and without the
// expected regions; at the true pose, each matched region's centre against
// its bare feature's predicted centre and against its twin's.
HeadingErrors office_trials(int n, std::uint64_t seed) {
  Scenario sc = load("office_floor.yaml");
  sc.sim.seed = seed;
  const sectors::SectorMap sm = sectors::SectorMap::build(sc.map, sc.sonar);
  sim::SimRobot robot(sim_robot_def(sc));
  Rng rng(seed);
  LocalizerDef with, without;
  with.expected_regions = true;
  without.expected_regions = false;
  const SectorLocalizer loc_with(sm, with), loc_without(sm, without);
  const Box2 b = sc.map.bounds();
  HeadingErrors out;
  for (int k = 0; k < n;) {
    const Pose2 truth{b.min.x + rng.uniform() * (b.max.x - b.min.x),
                      b.min.y + rng.uniform() * (b.max.y - b.min.y), 6.283 * rng.uniform()};
    if (!sc.map.in_free_space(truth.position()) || sc.map.clearance(truth.position()) < 0.22 ||
        robot.world().collides(truth))
      continue;
    const auto s = sm.locate(truth.position());
    if (!s || sm.sectors()[*s].visibility_number() < 2) continue;
    ++k;
    robot.place(truth);
    const robot::Scan scan = robot::scan(robot);
    const Pose2 believed{truth.x_m + 0.02 * rng.normal(), truth.y_m + 0.02 * rng.normal(),
                         wrap_angle(truth.heading_rad + 0.5 * kDeg * rng.normal())};
    const Belief prior = Belief::at(believed, 0.02, 0.5 * kDeg);
    const Localization a = loc_with.localize(prior, scan), c = loc_without.localize(prior, scan);
    out.with.push_back(std::abs(wrap_angle(a.belief.mean.z() - truth.heading_rad)));
    out.without.push_back(std::abs(wrap_angle(c.belief.mean.z() - truth.heading_rad)));
    // The scan's odometry frame against the world's at the true pose.
    const double turn = truth.heading_rad - scan.start.heading_rad;
    const Eigen::Vector3d at(truth.x_m, truth.y_m, truth.heading_rad);
    const std::vector<detail::ExpectedRegion> expected =
        detail::expected_regions(sm, sm.features_of(*s), scan, at, with.rcd);
    for (const Match& m : c.matches) {
      const double measured = m.measured.bearing_rad + turn;
      const double bare = detail::predicted_centre(sm.features()[m.feature], truth.position(),
                                                   sm.sonar().max_incidence_rad);
      if (std::abs(wrap_angle(measured - bare)) <= 4.0 * kDeg) continue;
      ++out.cut;
      for (const detail::ExpectedRegion& e : expected)
        if (e.readings_of(m.feature) > 0 &&
            std::abs(wrap_angle(e.region.bearing_rad + turn - measured)) <= 2.0 * kDeg) {
          ++out.cut_explained;
          break;
        }
    }
  }
  return out;
}

double share_over(const std::vector<double>& errors, double limit) {
  return static_cast<double>(
             std::count_if(errors.begin(), errors.end(), [&](double e) { return e > limit; })) /
         static_cast<double>(errors.size());
}

// Measured on the office floor (recorded at this seed: heading errors over
// 2 degrees in 4 of 150 trials with the expected regions, 14 without; of the
// 143 matched regions whose centre the bare feature's bearing missed by over
// 4 degrees, the twin held 81 within 2): the regions a nearer echo cut or a
// neighbour ran into are expected so, and the heading holds.
TEST(ExpectedRegions, HoldTheHeadingOnTheOfficeFloor) {
  const HeadingErrors e = office_trials(150, 21);
  const double with = share_over(e.with, 2.0 * kDeg), without = share_over(e.without, 2.0 * kDeg);
  std::printf("heading over 2 deg: %.1f%% with, %.1f%% without; %d cut regions, %d explained\n",
              100.0 * with, 100.0 * without, e.cut, e.cut_explained);
  EXPECT_GT(without, 0.03);  // the bare bearings do miss
  EXPECT_LE(with, 0.5 * without);
  EXPECT_GT(e.cut, 20);
  EXPECT_GE(2 * e.cut_explained, e.cut);
}

}  // namespace
}  // namespace sectornav::nav
