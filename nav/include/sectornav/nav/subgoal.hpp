#pragma once
/// \file
/// Localizable subgoals (the paper's section IV-A): along a planned path,
/// predict the belief with the odometry motion model (turn to each segment,
/// then drive it in 0.1 m steps) and pick the farthest point such that
///
///  (a) the predicted k-sigma ellipse stays in free space with margin up to
///      it — every centre inside the ellipse keeps the robot's radius (plus
///      the planner's margin) from the walls and blocked spots — and
///  (b) it lies in a sector where a scan is expected to localize: precise
///      (two features constraining position in independent directions)
///      preferred, relaxed (one feature) otherwise.
///
/// If no point qualifies, the subgoal is the farthest point where the
/// ellipse still fits, so that the robot stops early and localizes there.
#include <vector>

#include "sectornav/nav/belief.hpp"
#include "sectornav/nav/roadmap.hpp"
#include "sectornav/nav/sector_localizer.hpp"
#include "sectornav/sectors/sector_map.hpp"

namespace sectornav::nav {

/// How a subgoal was chosen.
enum class SubgoalReason {
  Goal,          ///< The path's end: it fits and is within reach.
  Precise,       ///< The farthest point where precise localization is expected.
  Relaxed,       ///< The farthest point where relaxed localization is expected.
  EllipseLimit,  ///< No localizable point fits: as far as the ellipse fits.
  Interval,      ///< Fixed-interval strategy: a fixed path length ahead.
};
const char* reason_name(SubgoalReason r);

/// The size of the uncertainty region (k) and the independence of two
/// constraints come from the localizer's definition (LocalizerDef).
struct SubgoalDef {
  double step_m = 0.1;          ///< Prediction step along the path.
  double max_distance_m = 4.0;  ///< Path length to the subgoal, at most.
};

/// The chosen subgoal.
struct Subgoal {
  Vec2 point;
  SubgoalReason reason = SubgoalReason::Goal;
  double along_m = 0.0;                            ///< Path length from the start to the subgoal.
  Belief predicted;                                ///< Predicted belief on arrival.
  Localizability expected = Localizability::None;  ///< Of the subgoal's sector.
  std::vector<Vec2> path;                          ///< The path up to the subgoal.
};

/// One predicted point along a path.
struct PathPrediction {
  Vec2 point;
  double along_m = 0.0;
  Belief belief;
  bool fits = false;  ///< Condition (a) holds here.
  Localizability expected = Localizability::None;
};

/// The predicted beliefs along `path` from `start` (its mean heading is the
/// robot's heading; the path's first point its position), every step_m and
/// at every waypoint, up to max_distance_m.
std::vector<PathPrediction> predict_along(const Path& path, const Belief& start,
                                          const MotionModelDef& model,
                                          const LocalizerDef& localizer, const FreeSpace& space,
                                          const sectors::SectorMap& sectors, const SubgoalDef& def);

/// The localizable subgoal of `path` (see the file comment).
Subgoal choose_subgoal(const Path& path, const Belief& start, const MotionModelDef& model,
                       const LocalizerDef& localizer, const FreeSpace& space,
                       const sectors::SectorMap& sectors, const SubgoalDef& def);

/// The part of `path` from its start to path length `along_m`.
std::vector<Vec2> path_prefix(const std::vector<Vec2>& path, double along_m);

}  // namespace sectornav::nav
