#pragma once
/// \file
/// The acoustic sonar model. A firing casts a fan of rays across the beam. A
/// ray that meets a surface at an incidence of at most `max_incidence` echoes
/// straight back; a steeper one reflects specularly and travels on, so that it
/// may come back after further bounces (a ghost, longer than the true range)
/// or be lost. A concave corner inside the beam returns an echo like a
/// retroreflector when the transducer lies in its wedge and sees it. Echoes
/// nearer than `min_range` fall in the blanking interval; none come from
/// beyond `max_range` of travel. The reading is the nearest echo, with noise.
///
/// Geometry is double precision and independent of the physics engine.

#include <optional>
#include <vector>

#include "sectornav/core/map.hpp"
#include "sectornav/core/rng.hpp"
#include "sectornav/robot/robot.hpp"
#include "sectornav/sim/echo_truth.hpp"
#include "sectornav/sim/world_def.hpp"

namespace sectornav::sim {

/// One reflecting segment, seen from the free side.
struct Reflector {
  Vec2 a, b;
  Vec2 normal;  ///< Unit normal into free space.
  EchoSource source = EchoSource::Wall;
  int feature_id = -1;  ///< Wall id for map walls, -1 for unknown obstacles.
};

/// A round unknown obstacle.
struct RoundReflector {
  Vec2 center;
  double radius_m = 0.0;
};

/// A concave corner of free space (a retroreflector).
struct CornerReflector {
  Vec2 vertex;
  Vec2 wedge_from, wedge_to;  ///< The free wedge runs counter-clockwise from `wedge_from`.
  EchoSource source = EchoSource::Corner;
  int feature_id = -1;           ///< Corner id for map corners, -1 for unknown obstacles.
  int edge_a = -1, edge_b = -1;  ///< Indices of the two reflectors that meet here.
};

/// Where a ray first meets a surface.
struct RayHit {
  double distance_m = 0.0;
  Vec2 point;
  Vec2 normal;         ///< Unit surface normal facing the ray's origin side.
  int reflector = -1;  ///< Index into SonarScene::reflectors(), or -1 for a round one.
  EchoSource source = EchoSource::Wall;
  int feature_id = -1;
};

/// The world's reflecting surfaces: the map's walls and corners (with their
/// feature ids), the unknown obstacles, with a uniform grid for ray casts, and
/// the movers (their edges and circles; no corner echoes), placed as they move.
class SonarScene {
 public:
  SonarScene(const Map& map, const WorldDef& world);

  /// The first surface hit by the ray from `origin` along unit `direction`
  /// within `max_distance_m`, ignoring reflector `skip`.
  std::optional<RayHit> cast(Vec2 origin, Vec2 direction, double max_distance_m,
                             int skip = -1) const;
  /// True when nothing lies strictly between `from` and `to`, ignoring the
  /// reflectors `skip_a` and `skip_b`.
  bool clear(Vec2 from, Vec2 to, int skip_a = -1, int skip_b = -1) const;

  /// The static reflectors (map walls and unknown obstacles); the movers'
  /// edges follow them in RayHit::reflector numbering.
  const std::vector<Reflector>& reflectors() const { return reflectors_; }
  /// Moves mover `i` (in WorldDef::movers order) to have its centre at `center`.
  void place_mover(std::size_t i, Vec2 center);
  const std::vector<RoundReflector>& rounds() const { return rounds_; }
  const std::vector<CornerReflector>& corners() const { return corners_; }

 private:
  void build_grid();
  template <class Visit>
  void walk(Vec2 origin, Vec2 direction, double max_distance_m, Visit&& visit) const;

  std::vector<Reflector> reflectors_;
  std::vector<RoundReflector> rounds_;
  // Movers, tested without the grid: a circle is one of `rounds_`, a polygon
  // a run of `moving_` (its edges about the centre in `moving_local_`).
  struct MoverOutline {
    int round = -1;
    std::size_t first = 0, count = 0;
  };
  std::vector<MoverOutline> movers_;
  std::vector<Reflector> moving_, moving_local_;
  std::vector<CornerReflector> corners_;
  // Uniform grid over the scene: cell -> reflectors overlapping it.
  Vec2 grid_origin_;
  double cell_m_ = 1.0;
  int nx_ = 1, ny_ = 1;
  std::vector<int> cell_start_;  // CSR offsets, size nx*ny + 1
  std::vector<int> cell_items_;
  mutable std::vector<unsigned> stamp_;  // per reflector: last query that tested it
  mutable unsigned query_ = 0;
};

/// The outcome of one firing.
struct Echo {
  std::optional<double> range_m;  ///< Empty: no echo.
  EchoTruth truth;                ///< What produced the reading.
};

/// Work counters of the sonar, for benchmarks.
struct SonarCounters {
  long firings = 0;
  long rays = 0;
  long casts = 0;
};

/// The acoustic model of one sonar type.
class AcousticSonar {
 public:
  explicit AcousticSonar(const SonarDef& def) : def_(def) {}

  /// The reading of a transducer at `origin` whose beam axis has bearing
  /// `axis_rad`. Noise and dropouts are drawn from `rng` unless `noiseless`.
  Echo fire(const SonarScene& scene, Vec2 origin, double axis_rad, Rng& rng,
            bool noiseless = false) const;
  /// The noiseless nearest echo (no dropout, no range noise).
  Echo ideal(const SonarScene& scene, Vec2 origin, double axis_rad) const;

  const SonarDef& def() const { return def_; }
  const SonarCounters& counters() const { return counters_; }

 private:
  SonarDef def_;
  mutable SonarCounters counters_;
};

}  // namespace sectornav::sim
