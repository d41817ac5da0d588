// Localizable subgoals on constructed cases: a corridor where only one
// stretch is localizable, an ellipse that outgrows a doorway, a goal in reach.
#include <gtest/gtest.h>

#include <cmath>

#include "sectornav/nav/roadmap.hpp"
#include "sectornav/nav/subgoal.hpp"
#include "sectornav/sectors/sector_map.hpp"

namespace sectornav::nav {
namespace {

constexpr double kDeg = M_PI / 180.0;

// A 14 x 1.2 m corridor with a 0.3 m deep niche (alcove) in its upper wall at
// x = 7.0 ... 7.6. Sonar range 1.5 m: along the corridor only the parallel
// side walls are scannable (relaxed), except near the ends and within reach
// of the niche's concave corners (precise).
struct Corridor {
  Map map{{{0, 0}, {14, 0}, {14, 1.2}, {7.6, 1.2}, {7.6, 1.6}, {7.0, 1.6}, {7.0, 1.2}, {0, 1.2}},
          {}};
  sectors::SectorMap sm = sectors::SectorMap::build(map, SonarDef::limits(0.1, 1.5, 15 * kDeg));
  FreeSpace space{map, 0.21};

  Localizability at(double x) const {
    const auto s = sm.locate({x, 0.6});
    return s ? localizability(sm, *s) : Localizability::None;
  }
};

// The precise stretches of the centre line, found by walking it.
std::vector<std::pair<double, double>> precise_stretches(const Corridor& c) {
  std::vector<std::pair<double, double>> out;
  bool in = false;
  for (double x = 0.3; x <= 13.7; x += 0.01) {
    const bool p = c.at(x) == Localizability::Precise;
    if (p && !in) out.emplace_back(x, x);
    if (p) out.back().second = x;
    in = p;
  }
  return out;
}

TEST(Subgoal, TheCorridorHasOneLocalizableStretchBetweenItsEnds) {
  const Corridor c;
  const auto s = precise_stretches(c);
  ASSERT_EQ(s.size(), 3u);  // the west end, the niche, the east end
  EXPECT_LT(s[0].second, 2.0);
  EXPECT_GT(s[1].first, 5.5);
  EXPECT_LT(s[1].second, 9.0);
  EXPECT_GT(s[2].first, 12.0);
}

TEST(Subgoal, PicksTheFarthestPreciseStretchWithinReach) {
  const Corridor c;
  const auto stretches = precise_stretches(c);
  const Path path{{{1.0, 0.6}, {13.0, 0.6}}};
  const Belief start = Belief::at({1.0, 0.6, 0.0}, 0.01, 0.5 * kDeg);
  MotionModelDef model;
  SubgoalDef def;
  def.max_distance_m = 8.0;
  const Subgoal g = choose_subgoal(path, start, model, LocalizerDef{}, c.space, c.sm, def);
  EXPECT_EQ(g.reason, SubgoalReason::Precise);
  // In the niche's stretch, at its far end (within one prediction step).
  EXPECT_GE(g.point.x, stretches[1].first - 1e-9);
  EXPECT_LE(g.point.x, stretches[1].second + 1e-9);
  EXPECT_GT(g.point.x, stretches[1].second - def.step_m - 0.011);
  EXPECT_NEAR(g.along_m, g.point.x - 1.0, 1e-9);
  EXPECT_EQ(g.expected, Localizability::Precise);
  EXPECT_NEAR(g.path.back().x, g.point.x, 1e-12);
  // The predicted ellipse grows along the path but still fits at the subgoal.
  EXPECT_GT(g.predicted.ellipse(3).semi_major_m, start.ellipse(3).semi_major_m);
  EXPECT_LE(g.predicted.ellipse(3).semi_major_m, c.space.clearance(g.point) - c.space.radius_m());
}

TEST(Subgoal, FallsBackToRelaxedWhenNoPreciseStretchIsInReach) {
  const Corridor c;
  // From x = 2.5 with 2.5 m of reach: the niche stretch begins beyond 5.5 m.
  const Path path{{{2.5, 0.6}, {13.0, 0.6}}};
  SubgoalDef def;
  def.max_distance_m = 2.5;
  const Subgoal g = choose_subgoal(path, Belief::at({2.5, 0.6, 0.0}, 0.01, 0.01), MotionModelDef{},
                                   LocalizerDef{}, c.space, c.sm, def);
  EXPECT_EQ(g.reason, SubgoalReason::Relaxed);
  EXPECT_NEAR(g.point.x, 5.0, 1e-9);
}

TEST(Subgoal, StopsWhereTheEllipseStopsFitting) {
  const Corridor c;
  // A belief so uncertain in heading that the ellipse outgrows the corridor
  // (0.39 m of slack on either side) within a few metres, before the niche.
  const Path path{{{2.5, 0.6}, {13.0, 0.6}}};
  SubgoalDef def;
  def.max_distance_m = 10.0;
  MotionModelDef model;
  const Belief start = Belief::at({2.5, 0.6, 0.0}, 0.01, 4 * kDeg);
  const Subgoal g = choose_subgoal(path, start, model, LocalizerDef{}, c.space, c.sm, def);
  const auto pred = predict_along(path, start, model, LocalizerDef{}, c.space, c.sm, def);
  std::size_t first_misfit = 0;
  while (first_misfit < pred.size() && pred[first_misfit].fits) ++first_misfit;
  ASSERT_LT(first_misfit, pred.size());
  ASSERT_GT(first_misfit, 1u);
  EXPECT_LT(pred[first_misfit].point.x, 5.5);  // before the niche's stretch
  // Nothing precise before that: the farthest relaxed point that fits.
  EXPECT_EQ(g.reason, SubgoalReason::Relaxed);
  EXPECT_NEAR(g.point.x, pred[first_misfit - 1].point.x, 1e-9);
}

TEST(Subgoal, ReportsEllipseLimitWhereNothingIsScannable) {
  // A 10 x 1.4 m hall with a 0.3 m sonar: its centre line sees nothing.
  const Map map({{0, 0}, {10, 0}, {10, 1.4}, {0, 1.4}}, {});
  const auto sm = sectors::SectorMap::build(map, SonarDef::limits(0.1, 0.3, 15 * kDeg));
  const FreeSpace space(map, 0.21);
  const Path path{{{2.0, 0.7}, {8.0, 0.7}}};
  SubgoalDef def;
  def.max_distance_m = 10.0;
  const Belief start = Belief::at({2.0, 0.7, 0.0}, 0.01, 3 * kDeg);
  const Subgoal g = choose_subgoal(path, start, MotionModelDef{}, LocalizerDef{}, space, sm, def);
  EXPECT_EQ(g.reason, SubgoalReason::EllipseLimit);
  EXPECT_GT(g.along_m, 0.5);
  EXPECT_LT(g.along_m, 6.0 - 1e-9);
  EXPECT_LE(g.predicted.ellipse(3).semi_major_m, space.clearance(g.point) - space.radius_m());
}

TEST(Subgoal, TheGoalWhenItFitsAndIsInReach) {
  const Corridor c;
  const Path path{{{1.0, 0.6}, {3.0, 0.6}}};
  const Subgoal g = choose_subgoal(path, Belief::at({1.0, 0.6, 0.0}, 0.01, 0.01), MotionModelDef{},
                                   LocalizerDef{}, c.space, c.sm, SubgoalDef{});
  EXPECT_EQ(g.reason, SubgoalReason::Goal);
  EXPECT_NEAR(g.point.x, 3.0, 1e-12);
}

TEST(Subgoal, PathPrefixCutsAtTheRequestedLength) {
  const std::vector<Vec2> p{{0, 0}, {1, 0}, {1, 2}};
  const auto a = path_prefix(p, 2.0);
  ASSERT_EQ(a.size(), 3u);
  EXPECT_NEAR(a.back().y, 1.0, 1e-12);
  EXPECT_EQ(path_prefix(p, 10.0).back(), (Vec2{1, 2}));
}

}  // namespace
}  // namespace sectornav::nav
