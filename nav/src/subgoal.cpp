#include "sectornav/nav/subgoal.hpp"

#include <algorithm>
#include <cmath>

namespace sectornav::nav {

const char* reason_name(SubgoalReason r) {
  switch (r) {
    case SubgoalReason::Goal:
      return "goal";
    case SubgoalReason::Precise:
      return "precise";
    case SubgoalReason::Relaxed:
      return "relaxed";
    case SubgoalReason::EllipseLimit:
      return "ellipse-limit";
    case SubgoalReason::Interval:
      return "interval";
  }
  return "goal";
}

std::vector<Vec2> path_prefix(const std::vector<Vec2>& path, double along_m) {
  std::vector<Vec2> out;
  if (path.empty()) return out;
  out.push_back(path.front());
  double s = 0.0;
  for (std::size_t i = 1; i < path.size(); ++i) {
    const double len = norm(path[i] - path[i - 1]);
    if (s + len >= along_m - 1e-12) {
      const double t = len > 0.0 ? std::clamp((along_m - s) / len, 0.0, 1.0) : 1.0;
      out.push_back(path[i - 1] + (path[i] - path[i - 1]) * t);
      return out;
    }
    s += len;
    out.push_back(path[i]);
  }
  return out;
}

std::vector<PathPrediction> predict_along(const Path& path, const Belief& start,
                                          const MotionModelDef& model,
                                          const LocalizerDef& localizer, const FreeSpace& space,
                                          const sectors::SectorMap& sectors,
                                          const SubgoalDef& def) {
  std::vector<PathPrediction> out;
  if (path.points.empty()) return out;
  Belief b = start;
  b.mean.x() = path.points.front().x;
  b.mean.y() = path.points.front().y;
  const auto record = [&](Vec2 p, double along) {
    PathPrediction pp;
    pp.point = p;
    pp.along_m = along;
    pp.belief = b;
    const Ellipse e = b.ellipse(localizer.k);
    // The ellipse must keep the robot off the map's walls. Spots blocked by
    // the sonar's evidence were seen from the believed pose and share its
    // error: the robot only has to keep its radius from them.
    const double walls = space.map().in_free_space(p) ? space.wall_distance(p) : -1.0;
    pp.fits = walls - space.radius_m() >= e.semi_major_m &&
              space.blocked_clearance(p) >= space.radius_m();
    if (const auto s = sectors.locate(p))
      pp.expected = localizability(sectors, *s, localizer.min_independence);
    out.push_back(pp);
  };
  record(path.points.front(), 0.0);
  double along = 0.0;
  for (std::size_t i = 1; i < path.points.size() && along < def.max_distance_m; ++i) {
    const Vec2 a = path.points[i - 1], c = path.points[i];
    const double len = norm(c - a);
    if (len <= 0.0) continue;
    // Turn in place towards the segment, then drive it in steps.
    const double rot = wrap_angle(bearing(c - a) - b.mean.z());
    propagate(b, OdometryStep{rot, 0.0, 0.0}, model);
    const int steps = std::max(1, static_cast<int>(std::ceil(len / def.step_m)));
    for (int k = 1; k <= steps; ++k) {
      const double ds = len / steps;
      propagate(b, OdometryStep{0.0, ds, 0.0}, model);
      // Keep the prediction on the path (the controller follows it).
      const Vec2 p = a + (c - a) * (static_cast<double>(k) / steps);
      b.mean.x() = p.x;
      b.mean.y() = p.y;
      along += ds;
      record(p, along);
      if (along >= def.max_distance_m) break;
    }
  }
  return out;
}

Subgoal choose_subgoal(const Path& path, const Belief& start, const MotionModelDef& model,
                       const LocalizerDef& localizer, const FreeSpace& space,
                       const sectors::SectorMap& sectors, const SubgoalDef& def) {
  const auto pred = predict_along(path, start, model, localizer, space, sectors, def);
  Subgoal g;
  if (pred.empty()) return g;
  // Condition (a) must hold all the way: stop at the first point where it fails.
  std::size_t reach = 0;
  for (std::size_t i = 1; i < pred.size() && pred[i].fits; ++i) reach = i;
  const double total = path.length_m();
  const PathPrediction* pick = nullptr;
  if (pred[reach].along_m >= total - 1e-9) {
    pick = &pred[reach];
    g.reason = SubgoalReason::Goal;
  } else {
    for (const Localizability want : {Localizability::Precise, Localizability::Relaxed}) {
      for (std::size_t i = reach + 1; i-- > 1;)
        if (pred[i].expected == want) {
          pick = &pred[i];
          break;
        }
      if (pick) {
        g.reason =
            want == Localizability::Precise ? SubgoalReason::Precise : SubgoalReason::Relaxed;
        break;
      }
    }
    if (!pick) {
      pick = &pred[reach];
      g.reason = SubgoalReason::EllipseLimit;
    }
  }
  g.point = pick->point;
  g.along_m = pick->along_m;
  g.predicted = pick->belief;
  g.expected = pick->expected;
  g.path = path_prefix(path.points, g.along_m);
  return g;
}

}  // namespace sectornav::nav
