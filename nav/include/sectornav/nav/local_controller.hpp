#pragma once
/// \file
/// The local controller between roadmap waypoints: the Vector Field
/// Histogram+ of Ulrich and Borenstein (ICRA 1998), the sonar robot's own
/// obstacle avoidance, over the obstacle layer's cells and the map's walls.
///
/// Why VFH+ and not a dynamic window: it was made for exactly this sensor
/// and grid (Borenstein and Koren's certainty grids from sonar); it needs no
/// model of the drive's dynamics beyond the robot's radius, which the
/// firmware's velocity ramp would make uncertain; and one decision costs a
/// pass over the cells of a small window, microseconds, where a dynamic
/// window simulates a family of arcs against the grid at every command.
///
/// The stages, as in the paper:
///  1. *Primary polar histogram*: every obstacle point within `window_m` at
///     distance d adds c·(1 − (d/window)²) to every sector within its
///     enlargement angle asin((radius + safety + its own radius)/d) of its
///     bearing, so that a free sector is a direction the robot's disc can
///     move along.
///  2. *Binary histogram* with hysteresis: blocked above `high`, free below
///     `low`, as before in between (no flicker between two decisions).
///  3. *Masked histogram*: not needed for a differential drive that turns in
///     place (the follower turns on the spot beyond 40° of error), which is
///     what the mask of VFH+ accounts for on car-like robots.
///  4. *Selection*: the free valleys give candidates (a narrow valley its
///     centre; a wide one the directions `wide` sectors in from each border,
///     and the target's own sector when it lies inside), of least cost
///     μ1·Δ(target) + μ2·Δ(heading) + μ3·Δ(previous choice).
///
/// Deterministic: sectors in index order, ties to the lower index.
#include <optional>
#include <vector>

#include "sectornav/core/geometry.hpp"
#include "sectornav/core/map.hpp"
#include "sectornav/nav/obstacle_layer.hpp"

namespace sectornav::nav {

struct VfhDef {
  int sectors = 72;          ///< Angular resolution: 5° each.
  double window_m = 1.2;     ///< Obstacle points farther than this do not count.
  double safety_m = 0.03;    ///< Kept beyond the robot's radius.
  double high = 0.5;         ///< Binary threshold: blocked above...
  double low = 0.3;          ///< ...free below (hysteresis).
  int wide = 6;              ///< A valley wider than this many sectors is wide.
  double mu_target = 5.0;    ///< Cost of turning away from the target direction...
  double mu_heading = 2.0;   ///< ...from the robot's heading...
  double mu_previous = 2.0;  ///< ...from the previous choice.
};

/// An obstacle point: a position, its own radius (a grid cell's extent) and
/// a certainty in [0, 1].
struct VfhPoint {
  Vec2 p;
  double certainty = 1.0;
  double radius_m = 0.0;
};

/// What one decision says.
struct VfhChoice {
  double direction_rad = 0.0;  ///< World-frame direction to steer to.
  /// The smoothed polar density in that direction, in [0, 1]: the follower
  /// slows down by it (VFH+'s speed rule).
  double density = 0.0;
  bool target_free = false;  ///< The target direction itself was free.
};

/// What the local controller steers around from p at `t_s`: the layer's
/// confirmed cells within `window_m` (each with the radius of the disc that
/// covers it, as the planner blocks it), and the map's walls within
/// `wall_window_m` (farther ones the roadmap's path keeps clear of) sampled
/// every `wall_sample_m`.
std::vector<VfhPoint> local_obstacles(const ObstacleLayer& layer, const Map& map, Vec2 p,
                                      double t_s, double window_m, double wall_window_m = 0.6,
                                      double wall_sample_m = 0.04);

class VfhPlus {
 public:
  /// `radius_m`: the robot's circumscribed radius.
  explicit VfhPlus(double radius_m, VfhDef def = {});

  /// The direction to steer from `pose` towards `target_rad` (world frame)
  /// among `points`; nullopt when every direction is blocked. Remembers the
  /// binary histogram and the choice for the next call (hysteresis, μ3).
  std::optional<VfhChoice> choose(const Pose2& pose, double target_rad,
                                  const std::vector<VfhPoint>& points);
  /// Forgets the histogram and the previous choice (a new drive).
  void reset();

  /// The last primary histogram and binary histogram (tests, pictures).
  const std::vector<double>& primary() const { return primary_; }
  const std::vector<char>& blocked() const { return blocked_; }
  const VfhDef& def() const { return def_; }
  /// Sector index of a world-frame direction, and the direction of a sector's centre.
  int sector_of(double rad) const;
  double direction_of(int sector) const;

 private:
  double radius_m_;
  VfhDef def_;
  std::vector<double> primary_;
  std::vector<char> blocked_;
  std::optional<int> previous_;
};

}  // namespace sectornav::nav
