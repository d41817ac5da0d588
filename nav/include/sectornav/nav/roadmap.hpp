#pragma once
/// \file
/// The probabilistic roadmap of the navigator (the paper's section IV-A):
/// OMPL's PRM over the position of the robot's centre, the robot a disc of
/// its circumscribed radius plus a margin, with
///
/// - exact validity: a position is valid when it lies in free space at
///   least the disc's radius from every wall (FreeSpace::clearance, the
///   exact point-to-polygon distance, is also the checker's clearance());
/// - exact edges: a segment is valid when its distance to every wall is at
///   least the radius (segment-to-segment distances), instead of OMPL's
///   resolution-based checks, which tunnel through thin walls;
/// - medial-axis sampling (MAPRM; Wilmarth, Amato and Stiller 1999): every
///   sample, free or not, is retracted onto the medial axis of free space —
///   moved away from its nearest wall point until another wall point becomes
///   as near, found by bisection;
/// - sector weighting: a sample in a sector of visibility number v is kept
///   with odds (1 + w v) / (1 + w vmax) and tries round(w v) extra
///   connections, so the roadmap is denser where the robot can localize.
///
/// The roadmap is built once per scenario with a count-based termination
/// (deterministic: the samples come from the scenario's seeded generator and
/// OMPL's nearest neighbours are the exhaustive, tie-stable kind) and reused
/// by every query. Queries search the exported graph with A*, skipping the
/// edges that spots marked blocked (unknown obstacles met on the way) make
/// invalid, so replanning never rebuilds the roadmap.
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "sectornav/core/geometry.hpp"
#include "sectornav/core/map.hpp"
#include "sectornav/sectors/sector_map.hpp"

namespace sectornav::nav {

/// The roadmap planner: the scenario's `planner` section. SI units.
struct PlannerDef {
  enum class Sampler { MedialAxis, Uniform, MaxClearance };
  int nodes = 300;                        ///< Roadmap nodes (more while disconnected, up to 3x).
  int neighbours = 10;                    ///< k nearest nodes a new node tries to connect to.
  Sampler sampler = Sampler::MedialAxis;  ///< How nodes are sampled.
  /// w >= 0: a sample in a sector of visibility number v is kept with
  /// odds (1 + w v) / (1 + w vmax) and tries round(w v) more connections.
  double sector_weight = 0.5;
  double margin_m = 0.03;             ///< Clearance beyond the circumscribed radius.
  std::optional<std::uint64_t> seed;  ///< Seed of the samples; empty: the run's seed.
};
const char* sampler_name(PlannerDef::Sampler s);

/// A disc the robot found blocked (world frame, metres).
struct BlockedSpot {
  Vec2 center;
  double radius_m = 0.0;
  double t_s = 0.0;  ///< When it was marked (the robot's clock), for records.
  /// When it was forgotten again (records only; infinity: never).
  double forgotten_s = std::numeric_limits<double>::infinity();
  /// Marked again where a forgotten spot was: the obstacle is real.
  bool confirmed = false;
};

/// Where a disc robot of a given radius may be: the known map's free space
/// minus the spots found blocked. Every test is exact (no discretisation).
class FreeSpace {
 public:
  /// `map` must outlive this object.
  FreeSpace(const Map& map, double radius_m);

  /// Distance from p to the nearest wall of the map, metres (0 on a wall;
  /// measured also from outside free space).
  double wall_distance(Vec2 p) const;
  /// The wall point nearest to p.
  Vec2 nearest_wall_point(Vec2 p) const;
  /// Distance from p to the nearest wall or blocked spot, negative outside
  /// free space or inside a blocked spot.
  double clearance(Vec2 p) const;
  /// Distance from p to the nearest blocked spot's edge (infinity: none).
  double blocked_clearance(Vec2 p) const;
  /// p in free space with clearance >= radius.
  bool valid(Vec2 p) const { return clearance(p) >= radius_m_; }
  /// The valid point nearest p within `within_m` (p itself where it is
  /// valid), searched on rings 5 mm apart, 5 degrees round; none when no
  /// such point is near. A goal nearer a wall than the disc may stand is
  /// reached from there.
  std::optional<Vec2> nearest_valid(Vec2 p, double within_m) const;
  /// Both ends valid and every point of [a, b] at least `radius` from every
  /// wall and blocked spot (`radius` < 0: the robot's).
  bool segment_valid(Vec2 a, Vec2 b, double radius = -1.0) const;
  /// The smallest distance from the segment [a, b] to a wall.
  double segment_wall_distance(Vec2 a, Vec2 b) const;
  /// segment_wall_distance(a, b) >= radius, the same answer bit for bit,
  /// without measuring the walls whose bounding box lies farther than
  /// `radius` from the segment's (on a scanned building's hundreds of walls,
  /// most of them).
  bool segment_clear(Vec2 a, Vec2 b, double radius) const;

  void add_blocked(const BlockedSpot& s) { blocked_.push_back(s); }
  /// Replaces every blocked spot (the obstacle layer's confirmed cells).
  void set_blocked(std::vector<BlockedSpot> spots) { blocked_ = std::move(spots); }
  /// Drops the i-th spot of blocked().
  void forget_blocked(std::size_t i) { blocked_.erase(blocked_.begin() + static_cast<long>(i)); }
  const std::vector<BlockedSpot>& blocked() const { return blocked_; }
  double radius_m() const { return radius_m_; }
  const Map& map() const { return map_; }

 private:
  const Map& map_;
  double radius_m_;
  std::vector<BlockedSpot> blocked_;
};

/// Retracts p onto the medial axis of the map's free space (MAPRM): from the
/// wall point q nearest to p, along the direction that leads from q into free
/// space through p (or from p through q when p is inside a wall), until a
/// second wall point is as near as q, bisected to `tolerance_m`. Empty when
/// the ray leaves the map's bounds first.
std::optional<Vec2> retract_to_medial_axis(const FreeSpace& space, Vec2 p,
                                           double tolerance_m = 1e-4);

/// How well a scan is expected to localize from a sector.
enum class Localizability { None, Relaxed, Precise };
/// Precise when two of the sector's features constrain position in
/// independent directions (two walls whose normals differ by more than
/// asin(min_independence), a wall and a corner, two corners), relaxed with
/// one feature, none without.
Localizability localizability(const sectors::SectorMap& map, std::uint32_t sector,
                              double min_independence = 0.35);
/// The same for the features `ids` of `map` (a part of a sector's).
Localizability localizability(const sectors::SectorMap& map, const std::vector<std::uint32_t>& ids,
                              double min_independence = 0.35);

/// One roadmap node.
struct RoadmapNode {
  Vec2 position;
  double clearance_m = 0.0;
  int sector = -1;  ///< Sector id, -1 if not located.
  int visibility = 0;
};

/// A planned path: waypoints from the query's start to its goal.
struct Path {
  std::vector<Vec2> points;
  double length_m() const;
};

/// Figures of a roadmap build.
struct RoadmapStats {
  double build_s = 0.0;  ///< Wall time of the build.
  std::size_t samples_drawn = 0;
  std::size_t samples_rejected = 0;  ///< By validity or by the sector weighting.
  std::size_t components = 0;        ///< Connected components of the graph.
  std::size_t bridges = 0;           ///< Edges added to join PRM's components.
};

class Roadmap {
 public:
  /// Builds the roadmap of `map` for a disc of `radius_m` (the robot's
  /// circumscribed radius; def.margin_m is added). `sectors` weights the
  /// samples; both must outlive the roadmap. `seed` seeds the samples when
  /// def.seed is empty.
  static Roadmap build(const Map& map, const sectors::SectorMap& sectors, double radius_m,
                       const PlannerDef& def, std::uint64_t seed);

  /// A path from `from` to `to` through the roadmap, centred in narrow
  /// passages (a segment tighter than radius + `smoothing_clearance_m` gets
  /// the medial-axis point of its tightest spot as a waypoint), then
  /// shortened where a straight segment keeps that clearance; empty when
  /// there is none. A `from` too near a wall
  /// (after a bump) is joined to the roadmap by a segment that only has to
  /// stay out of the walls. The straight segment from `from` to `to` is the
  /// path when it keeps that clearance, or when it keeps the radius and the
  /// roadmap's way is half again as long (or there is none).
  std::optional<Path> plan(Vec2 from, Vec2 to, double smoothing_clearance_m = 0.2) const;

  /// plan(), and where the roadmap has no way around the blocked spots (or
  /// only one at least a metre longer), a search of the free space itself: A* over a grid of
  /// `resolution_m` whose cells are valid by the exact clearance (a start too near a wall or spot
  /// may only climb the clearance until valid), shortened where straight
  /// segments are valid. Empty only when that grid finds no way: resolution
  /// complete. A way found so becomes part of the roadmap (its waypoints
  /// nodes, joined to each other and to their nearest nodes by segments
  /// valid in the map), so that later queries know it.
  std::optional<Path> plan_or_grow(Vec2 from, Vec2 to, double resolution_m = 0.05);
  /// The grid search of plan_or_grow alone (no roadmap, nothing added).
  std::optional<Path> grid_plan(Vec2 from, Vec2 to, double resolution_m = 0.05) const;
  /// Nodes added by plan_or_grow since the build.
  std::size_t grown_nodes() const { return grown_; }

  /// Marks a spot blocked for every later query.
  void add_blocked(const BlockedSpot& s) { space_.add_blocked(s); }
  /// Replaces every blocked spot.
  void set_blocked(std::vector<BlockedSpot> spots) { space_.set_blocked(std::move(spots)); }
  /// Forgets the i-th spot of free_space().blocked().
  void forget_blocked(std::size_t i) { space_.forget_blocked(i); }
  const FreeSpace& free_space() const { return space_; }
  const std::vector<RoadmapNode>& nodes() const { return nodes_; }
  /// Edges as node index pairs.
  const std::vector<std::pair<std::uint32_t, std::uint32_t>>& edges() const { return edges_; }
  const RoadmapStats& stats() const { return stats_; }
  const PlannerDef& def() const { return def_; }

 private:
  /// plan() through the roadmap's nodes, without the straight segment.
  std::optional<Path> via_roadmap(Vec2 from, Vec2 to, double smoothing_clearance_m) const;
  Roadmap(const Map& map, double radius_m) : space_(map, radius_m) {}
  bool edge_open(std::uint32_t a, std::uint32_t b) const;
  std::vector<Vec2> centre_in_passages(const std::vector<Vec2>& path, double wanted_m) const;
  /// Joins the components of the graph with valid edges; returns how many remain.
  std::size_t bridge_components();
  /// Builds the adjacency lists of the edges (in their order).
  void index_edges();

  /// Adds `path`'s interior waypoints as nodes joined along the path and to
  /// their nearest nodes.
  void grow_along(const std::vector<Vec2>& path);

  FreeSpace space_;
  const sectors::SectorMap* sectors_ = nullptr;
  std::size_t grown_ = 0;
  PlannerDef def_;
  std::vector<RoadmapNode> nodes_;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> edges_;
  std::vector<std::vector<std::pair<std::uint32_t, double>>> adjacency_;
  RoadmapStats stats_;
};

}  // namespace sectornav::nav
