// The roadmap: exact validity and edges against brute force, the medial-axis
// retraction against the definition of the medial axis, determinism, sector
// weighting, and queries with blocked spots.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "scenario/scenario.hpp"
#include "sectornav/core/rng.hpp"
#include "sectornav/nav/roadmap.hpp"
#include "sectornav/sectors/sector_map.hpp"

namespace sectornav::nav {
namespace {

Scenario lab() {
  return load_scenario(std::string(SECTORNAV_SOURCE_DIR) + "/scenarios/paper_lab.yaml");
}
Scenario office() {
  return load_scenario(std::string(SECTORNAV_SOURCE_DIR) + "/scenarios/office_floor.yaml");
}

// A 4 x 3 m room with a 1 cm thick wall across most of it: the classic case
// where resolution-based edge checks tunnel.
Map thin_wall_room() {
  return Map({{0, 0}, {4, 0}, {4, 3}, {0, 3}},
             {{{1.995, 0.4}, {2.005, 0.4}, {2.005, 2.6}, {1.995, 2.6}}});
}

// Brute force: the distance from a segment to the walls by dense sampling of
// the segment, with the exact point-to-wall distance at every sample.
double sampled_segment_clearance(const FreeSpace& s, Vec2 a, Vec2 b, bool& left_free_space) {
  const int n = static_cast<int>(std::ceil(norm(b - a) / 2e-4)) + 1;
  double best = std::numeric_limits<double>::infinity();
  left_free_space = false;
  for (int i = 0; i <= n; ++i) {
    const Vec2 p = a + (b - a) * (static_cast<double>(i) / n);
    if (!s.map().in_free_space(p)) left_free_space = true;
    best = std::min(best, s.wall_distance(p));
  }
  return best;
}

TEST(FreeSpace, SegmentValidityMatchesBruteForceAcrossAThinWall) {
  const Map map = thin_wall_room();
  const FreeSpace space(map, 0.2);
  Rng rng(7);
  int valid = 0, invalid = 0, crossing = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const Vec2 a{0.1 + 3.8 * rng.uniform(), 0.1 + 2.8 * rng.uniform()};
    const Vec2 b{0.1 + 3.8 * rng.uniform(), 0.1 + 2.8 * rng.uniform()};
    bool left = false;
    const double c = sampled_segment_clearance(space, a, b, left);
    // The sampled clearance overestimates by at most half a step.
    if (!left && std::abs(c - 0.2) < 2e-4) continue;
    const bool expect = !left && c >= 0.2;
    EXPECT_EQ(space.segment_valid(a, b), expect)
        << a.x << "," << a.y << " -> " << b.x << "," << b.y;
    EXPECT_NEAR(space.segment_wall_distance(a, b), left ? 0.0 : c, 2e-4);
    (expect ? valid : invalid)++;
    if (left) ++crossing;
  }
  // The random segments exercise both outcomes, including wall crossings.
  EXPECT_GT(valid, 20);
  EXPECT_GT(crossing, 50);
}

// The culled test (walls whose box lies beyond the radius skipped) gives
// the measured test's answer for every segment: random segments of the
// office floor (short ones, where culling skips the most, and long ones),
// radii from 0 to 0.5 m, and radii equal to the measured distance itself,
// where the answer turns.
TEST(FreeSpace, ASegmentsClearanceTestSkipsFarWallsAndAnswersAsTheMeasureDoes) {
  const Scenario sc = office();
  const FreeSpace space(sc.map, 0.18);
  const Box2 box = sc.map.bounds();
  Rng rng(3);
  const auto uniform = [&](double lo, double hi) { return lo + (hi - lo) * rng.uniform(); };
  int clear = 0, blocked = 0;
  for (int i = 0; i < 20000; ++i) {
    const Vec2 a{uniform(box.min.x, box.max.x), uniform(box.min.y, box.max.y)};
    const double len = i % 2 ? uniform(0.0, 0.5) : uniform(0.0, 8.0);
    const double th = uniform(-std::numbers::pi, std::numbers::pi);
    const Vec2 b = a + Vec2{std::cos(th), std::sin(th)} * len;
    const double d = space.segment_wall_distance(a, b);
    for (const double r : {0.0, uniform(0.0, 0.5), d, std::nextafter(d, 1.0)}) {
      const bool want = d >= r;
      ASSERT_EQ(space.segment_clear(a, b, r), want) << i << ": r " << r << ", distance " << d;
      (want ? clear : blocked)++;
    }
  }
  // Both answers were asked for many times.
  EXPECT_GT(clear, 20000);
  EXPECT_GT(blocked, 10000);
}

TEST(FreeSpace, ASegmentThroughTheThinWallIsInvalidWhateverItsLength) {
  const Map map = thin_wall_room();
  const FreeSpace space(map, 0.05);
  // Both ends far from the wall; a sampled check with 5 cm resolution would
  // step over the 1 cm wall at most offsets.
  for (double y = 0.8; y < 2.3; y += 0.1)
    EXPECT_FALSE(space.segment_valid({1.0, y}, {3.0, y + 0.013}));
  // Passing 2 cm above the wall's end is too close for the 5 cm radius; 10 cm is fine.
  EXPECT_FALSE(space.segment_valid({1.0, 2.62}, {3.0, 2.62}));
  EXPECT_TRUE(space.segment_valid({1.0, 2.7}, {3.0, 2.7}));
  EXPECT_TRUE(space.segment_valid({0.5, 0.2}, {3.5, 0.2}));
}

TEST(FreeSpace, BlockedSpotsInvalidatePointsAndSegments) {
  const Map map = thin_wall_room();
  FreeSpace space(map, 0.2);
  EXPECT_TRUE(space.segment_valid({0.5, 0.2}, {3.5, 0.2}));
  space.add_blocked({{2.0, 0.1}, 0.05});
  EXPECT_FALSE(space.segment_valid({0.5, 0.2}, {3.5, 0.2}));
  // Nearer the spot (0.1 m beyond its rim) than the floor's edge or the wall.
  EXPECT_NEAR(space.clearance({2.0, 0.25}), 0.1, 1e-12);
}

// The valid point nearest a point too near a wall: in a 4 m x 3 m room with
// a disc of 0.2 m, from 0.15 m off the west wall the nearest is 0.05 m
// straight out (within the search's 5 mm rings); a valid point is itself;
// from a corner's 0.05 m x 0.05 m nothing lies within 0.1 m (the nearest,
// (0.2, 0.2), is 0.21 m away).
TEST(FreeSpace, TheNearestValidPointToOneTooNearAWallLiesStraightOut) {
  const Map map({{0, 0}, {4, 0}, {4, 3}, {0, 3}}, {});
  const FreeSpace space(map, 0.2);
  const std::optional<Vec2> q = space.nearest_valid({0.15, 1.5}, 0.0762);
  ASSERT_TRUE(q.has_value());
  EXPECT_TRUE(space.valid(*q));
  EXPECT_NEAR(q->x, 0.2, 0.005 + 1e-9);
  EXPECT_NEAR(q->y, 1.5, 1e-9);
  EXPECT_EQ(space.nearest_valid({1.0, 1.0}, 0.0762), std::optional<Vec2>(Vec2{1.0, 1.0}));
  EXPECT_FALSE(space.nearest_valid({0.05, 0.05}, 0.1).has_value());
}

// The medial axis: a point with two distinct nearest wall points.
void expect_on_medial_axis(const FreeSpace& s, Vec2 x, double tol) {
  const Vec2 q1 = s.nearest_wall_point(x);
  const double d1 = norm(x - q1);
  double d2 = std::numeric_limits<double>::infinity();
  for (const Ring& ring : s.map().rings())
    for (std::size_t i = 0; i < ring.size(); ++i) {
      const Vec2 a = ring[i], b = ring[(i + 1) % ring.size()];
      const Vec2 ab = b - a;
      const double t = std::clamp(dot(x - a, ab) / dot(ab, ab), 0.0, 1.0);
      const Vec2 c = a + ab * t;
      if (norm(c - q1) > 0.25 * d1) d2 = std::min(d2, norm(x - c));
    }
  EXPECT_NEAR(d2, d1, tol) << "at " << x.x << ", " << x.y;
}

TEST(MedialAxis, RetractedSamplesAreEquidistantFromTwoWalls) {
  for (const Scenario& sc : {lab(), office()}) {
    const FreeSpace space(sc.map, 0.0);
    const Box2 box = sc.map.bounds();
    Rng rng(11);
    int retracted = 0, from_inside_walls = 0;
    for (int i = 0; i < 500; ++i) {
      const Vec2 p{box.min.x + rng.uniform() * (box.max.x - box.min.x),
                   box.min.y + rng.uniform() * (box.max.y - box.min.y)};
      const auto x = retract_to_medial_axis(space, p, 1e-5);
      if (!x) continue;
      ++retracted;
      if (!sc.map.in_free_space(p)) ++from_inside_walls;
      ASSERT_TRUE(sc.map.in_free_space(*x));
      // Clearance never shrinks along the retraction of a free sample.
      if (sc.map.in_free_space(p)) {
        EXPECT_GE(space.wall_distance(*x), space.wall_distance(p) - 1e-9);
      }
      expect_on_medial_axis(space, *x, 1e-4);
    }
    EXPECT_GT(retracted, 300) << sc.name;
    EXPECT_GT(from_inside_walls, 10) << sc.name;  // samples in obstacles are retracted too
  }
}

TEST(MedialAxis, CorridorSamplesLandOnTheCentreLine) {
  // A 6 x 1 m corridor: away from its ends the medial axis is y = 0.5.
  const Map map({{0, 0}, {6, 0}, {6, 1}, {0, 1}}, {});
  const FreeSpace space(map, 0.0);
  for (double x = 1.0; x <= 5.0; x += 0.37)
    for (const double y : {0.05, 0.3, 0.71, 0.98, -0.2, 1.3}) {
      const auto r = retract_to_medial_axis(space, {x, y});
      ASSERT_TRUE(r);
      EXPECT_NEAR(r->y, 0.5, 1e-4);
      EXPECT_NEAR(r->x, x, 1e-9);
    }
}

class LabRoadmap : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    sc_ = new Scenario(lab());
    sm_ = new sectors::SectorMap(sectors::SectorMap::build(sc_->map, sc_->sonar));
  }
  static void TearDownTestSuite() {
    delete sm_;
    delete sc_;
  }
  static Scenario* sc_;
  static sectors::SectorMap* sm_;
};
Scenario* LabRoadmap::sc_ = nullptr;
sectors::SectorMap* LabRoadmap::sm_ = nullptr;

TEST_F(LabRoadmap, NodesAndEdgesAreValidAndTheGraphConnected) {
  for (const auto sampler :
       {nav::PlannerDef::Sampler::MedialAxis, nav::PlannerDef::Sampler::Uniform,
        nav::PlannerDef::Sampler::MaxClearance}) {
    nav::PlannerDef def;
    def.sampler = sampler;
    def.nodes = 200;
    const Roadmap rm = Roadmap::build(sc_->map, *sm_, 0.18, def, 3);
    ASSERT_EQ(rm.nodes().size(), 200u) << nav::sampler_name(sampler);
    for (const RoadmapNode& n : rm.nodes()) EXPECT_TRUE(rm.free_space().valid(n.position));
    for (const auto& [a, b] : rm.edges())
      EXPECT_TRUE(rm.free_space().segment_valid(rm.nodes()[a].position, rm.nodes()[b].position));
    EXPECT_EQ(rm.stats().components, 1u) << nav::sampler_name(sampler);
    EXPECT_NEAR(rm.free_space().radius_m(), 0.18 + def.margin_m, 1e-12);
  }
}

TEST_F(LabRoadmap, SameSeedSameRoadmapOtherSeedOtherRoadmap) {
  nav::PlannerDef def;
  const Roadmap a = Roadmap::build(sc_->map, *sm_, 0.18, def, 5);
  const Roadmap b = Roadmap::build(sc_->map, *sm_, 0.18, def, 5);
  const Roadmap c = Roadmap::build(sc_->map, *sm_, 0.18, def, 6);
  ASSERT_EQ(a.nodes().size(), b.nodes().size());
  for (std::size_t i = 0; i < a.nodes().size(); ++i) {
    EXPECT_EQ(a.nodes()[i].position.x, b.nodes()[i].position.x);
    EXPECT_EQ(a.nodes()[i].position.y, b.nodes()[i].position.y);
  }
  EXPECT_EQ(a.edges(), b.edges());
  EXPECT_NE(a.nodes()[0].position.x, c.nodes()[0].position.x);
  // planner.seed overrides the run's seed.
  def.seed = 5;
  const Roadmap d = Roadmap::build(sc_->map, *sm_, 0.18, def, 99);
  EXPECT_EQ(d.nodes()[3].position.x, a.nodes()[3].position.x);
}

TEST_F(LabRoadmap, MedialAxisNodesKeepMoreClearanceThanUniformOnes) {
  nav::PlannerDef def;
  def.sector_weight = 0.0;
  const auto mean_clearance = [&](nav::PlannerDef::Sampler s) {
    def.sampler = s;
    const Roadmap rm = Roadmap::build(sc_->map, *sm_, 0.18, def, 1);
    double sum = 0.0;
    for (const auto& n : rm.nodes()) sum += n.clearance_m;
    return sum / static_cast<double>(rm.nodes().size());
  };
  EXPECT_GT(mean_clearance(nav::PlannerDef::Sampler::MedialAxis),
            1.2 * mean_clearance(nav::PlannerDef::Sampler::Uniform));
}

TEST_F(LabRoadmap, SectorWeightingPutsMoreNodesWhereVisibilityIsHigh) {
  const auto mean_visibility = [&](double w) {
    nav::PlannerDef def;
    def.sector_weight = w;
    def.sampler = nav::PlannerDef::Sampler::Uniform;
    def.nodes = 600;
    const Roadmap rm = Roadmap::build(sc_->map, *sm_, 0.18, def, 2);
    double sum = 0.0;
    for (const auto& n : rm.nodes()) sum += n.visibility;
    return std::pair{sum / static_cast<double>(rm.nodes().size()),
                     static_cast<double>(rm.edges().size())};
  };
  const auto [v0, e0] = mean_visibility(0.0);
  const auto [v2, e2] = mean_visibility(2.0);
  // Area-weighted mean visibility of the lab's free space, for reference.
  double area_vis = 0.0, area = 0.0;
  for (const auto& s : sm_->sectors()) {
    area_vis += s.area_m2 * static_cast<double>(s.visibility_number());
    area += s.area_m2;
  }
  EXPECT_NEAR(v0, area_vis / area, 0.4);  // unweighted uniform samples follow the area
  EXPECT_GT(v2, v0 + 0.5);
  EXPECT_GT(e2, 1.3 * e0);  // and try more connections there
}

TEST_F(LabRoadmap, PlansAValidPathAndRoutesAroundBlockedSpots) {
  Roadmap rm = Roadmap::build(sc_->map, *sm_, 0.18, nav::PlannerDef{}, 1);
  const Vec2 from = sc_->robot.start.position(), to = sc_->robot.goal;
  const auto p = rm.plan(from, to);
  ASSERT_TRUE(p);
  EXPECT_EQ(p->points.front(), from);
  EXPECT_EQ(p->points.back(), to);
  for (std::size_t i = 1; i < p->points.size(); ++i)
    EXPECT_TRUE(rm.free_space().segment_valid(p->points[i - 1], p->points[i]));
  EXPECT_GE(p->length_m(), norm(to - from));
  // Block the path's middle: the new path avoids the spot and is longer.
  const Vec2 mid = p->points[p->points.size() / 2];
  rm.add_blocked({mid, 0.3});
  const auto q = rm.plan(from, to);
  ASSERT_TRUE(q);
  bool old_still_valid = true;
  for (std::size_t i = 1; i < p->points.size(); ++i)
    old_still_valid =
        old_still_valid && rm.free_space().segment_valid(p->points[i - 1], p->points[i]);
  EXPECT_FALSE(old_still_valid);
  for (std::size_t i = 1; i < q->points.size(); ++i) {
    EXPECT_TRUE(rm.free_space().segment_valid(q->points[i - 1], q->points[i]));
    EXPECT_GE(distance_to_segment(mid, q->points[i - 1], q->points[i]),
              0.3 + rm.free_space().radius_m() - 1e-9);
  }
}

TEST(Roadmap, AWayOutOfADoorwayKeepsItsClearancePastTheJamb) {
  // From the middle of the office's goal-room doorway (0.9 m wide, in a
  // 0.1 m wall at y = 3.45..3.55) to the goal at a slant beyond it: the
  // straight segment is valid but passes the east jamb with a few
  // centimetres, where no uncertainty ellipse fits.
  const Scenario sc = office();
  const auto sm = sectors::SectorMap::build(sc.map, sc.sonar);
  const Roadmap rm = Roadmap::build(sc.map, sm, 0.18, nav::PlannerDef{}, 1);
  const FreeSpace& free = rm.free_space();
  const Vec2 from{6.45, 3.5}, to = sc.robot.goal;
  const double r = free.radius_m();
  ASSERT_TRUE(free.segment_valid(from, to));
  ASSERT_LT(free.segment_wall_distance(from, to), r + 0.1);
  const auto p = rm.plan(from, to);
  ASSERT_TRUE(p);
  EXPECT_EQ(p->points.front(), from);
  EXPECT_EQ(p->points.back(), to);
  // Out of the doorway the path keeps at least the clearance the robot has
  // in its middle (0.45 m less the radius).
  const double start_clearance = free.clearance(from) - r;
  for (std::size_t i = 1; i < p->points.size(); ++i) {
    EXPECT_TRUE(free.segment_valid(p->points[i - 1], p->points[i]));
    EXPECT_GE(free.segment_wall_distance(p->points[i - 1], p->points[i]) - r,
              std::min(start_clearance, 0.2) - 0.02)
        << "segment " << i;
  }
  // In the open the straight segment is the path.
  const auto open = rm.plan({7.5, 4.5}, to);
  ASSERT_TRUE(open);
  EXPECT_EQ(open->points.size(), 2u);
}

TEST(Roadmap, NoPathThroughADoorwayNarrowerThanTheRobot) {
  // Two rooms joined by a 0.3 m doorway: a 0.36 m robot cannot pass.
  const Map map({{0, 0},
                 {3, 0},
                 {3, 1.35},
                 {3.1, 1.35},
                 {3.1, 0},
                 {6, 0},
                 {6, 3},
                 {3.1, 3},
                 {3.1, 1.65},
                 {3, 1.65},
                 {3, 3},
                 {0, 3}},
                {});
  const auto sm = sectors::SectorMap::build(map, SonarDef::limits(0.1, 2.0, 0.26));
  Roadmap rm = Roadmap::build(map, sm, 0.18, nav::PlannerDef{}, 1);
  EXPECT_FALSE(rm.plan({1, 1.5}, {5, 1.5}));
  EXPECT_TRUE(rm.plan({1, 1.5}, {1.5, 2.5}));
  // A smaller robot passes.
  Roadmap small = Roadmap::build(map, sm, 0.1, nav::PlannerDef{}, 1);
  EXPECT_TRUE(small.plan({1, 1.5}, {5, 1.5}));
}

TEST(Localizability, ParallelWallsAreRelaxedCornersArePrecise) {
  // A 12 x 1.2 m corridor, sonar range 1.5 m: in the middle only the two
  // parallel side walls are scannable; near the ends the end walls are too.
  const Map map({{0, 0}, {12, 0}, {12, 1.2}, {0, 1.2}}, {});
  const auto sm = sectors::SectorMap::build(map, SonarDef::limits(0.1, 1.5, 15.0 * M_PI / 180));
  const auto at = [&](double x) { return localizability(sm, *sm.locate({x, 0.6})); };
  EXPECT_EQ(at(6.0), Localizability::Relaxed);
  EXPECT_EQ(at(0.8), Localizability::Precise);
  EXPECT_EQ(at(11.2), Localizability::Precise);
}

}  // namespace
}  // namespace sectornav::nav
