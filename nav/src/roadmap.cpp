#include "sectornav/nav/roadmap.hpp"

#include "sectornav/core/union_find.hpp"

#include <ompl/base/MotionValidator.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateSampler.h>
#include <ompl/base/StateValidityChecker.h>
#include <ompl/base/ValidStateSampler.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/samplers/MaximizeClearanceValidStateSampler.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/datastructures/NearestNeighborsLinear.h>
#include <ompl/geometric/planners/prm/PRM.h>
#include <ompl/util/Console.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <numbers>
#include <numeric>
#include <queue>

#include "sectornav/core/rng.hpp"

namespace sectornav::nav {

namespace ob = ompl::base;
namespace og = ompl::geometric;

// ---------------------------------------------------------------- FreeSpace

FreeSpace::FreeSpace(const Map& map, double radius_m) : map_(map), radius_m_(radius_m) {}

double FreeSpace::wall_distance(Vec2 p) const {
  double best = std::numeric_limits<double>::infinity();
  for (const Ring& ring : map_.rings())
    for (std::size_t i = 0; i < ring.size(); ++i)
      best = std::min(best, distance_to_segment(p, ring[i], ring[(i + 1) % ring.size()]));
  return best;
}

Vec2 FreeSpace::nearest_wall_point(Vec2 p) const {
  double best = std::numeric_limits<double>::infinity();
  Vec2 q = p;
  for (const Ring& ring : map_.rings())
    for (std::size_t i = 0; i < ring.size(); ++i) {
      const Vec2 c = nearest_on_segment(p, ring[i], ring[(i + 1) % ring.size()]);
      const double d = norm(p - c);
      if (d < best) {
        best = d;
        q = c;
      }
    }
  return q;
}

double FreeSpace::clearance(Vec2 p) const {
  double c = wall_distance(p);
  if (!map_.in_free_space(p)) return -c;
  for (const BlockedSpot& s : blocked_) c = std::min(c, norm(p - s.center) - s.radius_m);
  return c;
}

double FreeSpace::blocked_clearance(Vec2 p) const {
  double c = std::numeric_limits<double>::infinity();
  for (const BlockedSpot& s : blocked_) c = std::min(c, norm(p - s.center) - s.radius_m);
  return c;
}

double FreeSpace::segment_wall_distance(Vec2 a, Vec2 b) const {
  double best = std::numeric_limits<double>::infinity();
  for (const Ring& ring : map_.rings())
    for (std::size_t i = 0; i < ring.size(); ++i)
      best = std::min(best, segment_distance(a, b, ring[i], ring[(i + 1) % ring.size()]));
  return best;
}

bool FreeSpace::segment_clear(Vec2 a, Vec2 b, double radius) const {
  // A wall whose box is more than `reach` from the segment's along x or y
  // is farther than `radius` from it (the margin covers the rounding of the
  // distance computed for it).
  const double reach = radius + 1e-9;
  const double x0 = std::min(a.x, b.x) - reach, x1 = std::max(a.x, b.x) + reach;
  const double y0 = std::min(a.y, b.y) - reach, y1 = std::max(a.y, b.y) + reach;
  for (const Ring& ring : map_.rings())
    for (std::size_t i = 0; i < ring.size(); ++i) {
      const Vec2 p = ring[i], q = ring[(i + 1) % ring.size()];
      if (std::max(p.x, q.x) < x0 || std::min(p.x, q.x) > x1 || std::max(p.y, q.y) < y0 ||
          std::min(p.y, q.y) > y1)
        continue;
      if (segment_distance(a, b, p, q) < radius) return false;
    }
  return true;
}

std::optional<Vec2> FreeSpace::nearest_valid(Vec2 p, double within_m) const {
  if (valid(p)) return p;
  constexpr double kStep_m = 0.005;
  constexpr int kDirections = 72;
  for (double r = kStep_m; r <= within_m + 1e-12; r += kStep_m)
    for (int k = 0; k < kDirections; ++k) {
      const double a = 2.0 * std::numbers::pi * k / kDirections;
      const Vec2 q = p + Vec2{std::cos(a), std::sin(a)} * r;
      if (valid(q)) return q;
    }
  return std::nullopt;
}

bool FreeSpace::segment_valid(Vec2 a, Vec2 b, double radius) const {
  if (radius < 0.0) radius = radius_m_;
  if (!map_.in_free_space(a) || !map_.in_free_space(b)) return false;
  for (const BlockedSpot& s : blocked_)
    if (distance_to_segment(s.center, a, b) < s.radius_m + radius) return false;
  // Both ends in free space and the segment at a positive distance from every
  // wall: the whole segment is in free space.
  return segment_clear(a, b, radius);
}

std::optional<Vec2> retract_to_medial_axis(const FreeSpace& space, Vec2 p, double tolerance_m) {
  const Vec2 q = space.nearest_wall_point(p);
  const bool free = space.map().in_free_space(p);
  Vec2 dir = free ? p - q : q - p;
  if (norm(dir) < 1e-12) return std::nullopt;  // On a wall: no direction.
  dir = normalized(dir);
  const Box2 box = space.map().bounds();
  const double reach = norm(box.max - box.min);
  // f(t) > 0 once a wall point other than q is nearer to q + t dir than q.
  const auto beyond = [&](double t) {
    const Vec2 x = q + dir * t;
    return t - space.wall_distance(x) > tolerance_m * 0.25;
  };
  // Grow the step until past the axis; start on the free side of q.
  double lo = 0.0, hi = std::max(1e-3, free ? norm(p - q) : 1e-3);
  while (!beyond(hi)) {
    lo = hi;
    hi *= 1.5;
    if (hi > reach) return std::nullopt;
  }
  while (hi - lo > tolerance_m) {
    const double mid = 0.5 * (lo + hi);
    (beyond(mid) ? hi : lo) = mid;
  }
  const Vec2 x = q + dir * lo;
  if (!box.contains(x) || !space.map().in_free_space(x)) return std::nullopt;
  return x;
}

Localizability localizability(const sectors::SectorMap& map, std::uint32_t sector,
                              double min_independence) {
  return localizability(map, map.features_of(sector), min_independence);
}

Localizability localizability(const sectors::SectorMap& map, const std::vector<std::uint32_t>& ids,
                              double min_independence) {
  if (ids.empty()) return Localizability::None;
  const auto& features = map.features();
  for (std::size_t i = 0; i < ids.size(); ++i)
    for (std::size_t j = i + 1; j < ids.size(); ++j) {
      const sectors::Feature& a = features[ids[i]];
      const sectors::Feature& b = features[ids[j]];
      const bool wall_a = a.kind == sectors::FeatureKind::Wall;
      const bool wall_b = b.kind == sectors::FeatureKind::Wall;
      if (!wall_a || !wall_b) return Localizability::Precise;
      if (std::abs(cross(a.normal, b.normal)) >= min_independence) return Localizability::Precise;
    }
  return Localizability::Relaxed;
}

double Path::length_m() const {
  double s = 0.0;
  for (std::size_t i = 1; i < points.size(); ++i) s += norm(points[i] - points[i - 1]);
  return s;
}

// ----------------------------------------------------------- OMPL adapters

namespace {

// A way that keeps only the robot's radius (a link to the roadmap, the
// straight way) costs this much its length against one that keeps the
// smoothing clearance.
constexpr double kTightCost = 1.5;

Vec2 position(const ob::State* s) {
  const auto* v = s->as<ob::RealVectorStateSpace::StateType>();
  return {v->values[0], v->values[1]};
}

void set_position(ob::State* s, Vec2 p) {
  auto* v = s->as<ob::RealVectorStateSpace::StateType>();
  v->values[0] = p.x;
  v->values[1] = p.y;
}

// Exact validity with exact clearance (OMPL's optimizing planners and the
// MaximizeClearance sampler read clearance()).
class ClearanceChecker final : public ob::StateValidityChecker {
 public:
  ClearanceChecker(const ob::SpaceInformationPtr& si, const FreeSpace& space)
      : ob::StateValidityChecker(si), space_(space) {
    specs_.clearanceComputationType = ob::StateValidityCheckerSpecs::EXACT;
  }
  bool isValid(const ob::State* s) const override { return space_.valid(position(s)); }
  double clearance(const ob::State* s) const override {
    return space_.clearance(position(s)) - space_.radius_m();
  }

 private:
  const FreeSpace& space_;
};

// Exact edges: segment-to-polygon distance against the disc's radius.
class SegmentValidator final : public ob::MotionValidator {
 public:
  SegmentValidator(const ob::SpaceInformationPtr& si, const FreeSpace& space)
      : ob::MotionValidator(si), space_(space) {}
  bool checkMotion(const ob::State* a, const ob::State* b) const override {
    const bool ok = space_.segment_valid(position(a), position(b));
    (ok ? valid_ : invalid_)++;
    return ok;
  }
  bool checkMotion(const ob::State* a, const ob::State* b,
                   std::pair<ob::State*, double>& last_valid) const override {
    if (checkMotion(a, b)) return true;
    // The exact check gives no partial result; report the start as the last valid state.
    if (last_valid.first) si_->copyState(last_valid.first, a);
    last_valid.second = 0.0;
    return false;
  }

 private:
  const FreeSpace& space_;
};

// A uniform sampler over the bounds drawing from the scenario's generator
// (OMPL's own generators share one process-wide seed sequence).
class SeededUniformSampler final : public ob::StateSampler {
 public:
  SeededUniformSampler(const ob::StateSpace* space, Box2 box, Rng& rng)
      : ob::StateSampler(space), box_(box), rng_(rng) {}
  void sampleUniform(ob::State* s) override { set_position(s, draw()); }
  void sampleUniformNear(ob::State* s, const ob::State* near, double distance) override {
    const Vec2 c = position(near);
    set_position(
        s, {c.x + (2 * rng_.uniform() - 1) * distance, c.y + (2 * rng_.uniform() - 1) * distance});
  }
  void sampleGaussian(ob::State* s, const ob::State* mean, double sd) override {
    const Vec2 c = position(mean);
    set_position(s, {c.x + rng_.normal() * sd, c.y + rng_.normal() * sd});
  }
  Vec2 draw() {
    return {box_.min.x + rng_.uniform() * (box_.max.x - box_.min.x),
            box_.min.y + rng_.uniform() * (box_.max.y - box_.min.y)};
  }

 private:
  Box2 box_;
  Rng& rng_;
};

// OMPL's MaximizeClearance sampler (the baseline) on the seeded uniform sampler.
class SeededMaxClearance final : public ob::MaximizeClearanceValidStateSampler {
 public:
  SeededMaxClearance(const ob::SpaceInformation* si, Box2 box, Rng& rng)
      : ob::MaximizeClearanceValidStateSampler(si) {
    sampler_ = std::make_shared<SeededUniformSampler>(si->getStateSpace().get(), box, rng);
  }
};

struct SamplerContext {
  const FreeSpace* space = nullptr;
  const sectors::SectorMap* sectors = nullptr;
  PlannerDef def;
  Box2 box;
  Rng* rng = nullptr;
  int max_visibility = 0;
  RoadmapStats* stats = nullptr;
};

int visibility_at(const sectors::SectorMap& m, Vec2 p) {
  const auto s = m.locate(p);
  return s ? static_cast<int>(m.sectors()[*s].visibility_number()) : 0;
}

// The valid-state sampler of the roadmap: draws by the configured method,
// then keeps the sample with the sector weighting's odds.
class RoadmapSampler final : public ob::ValidStateSampler {
 public:
  RoadmapSampler(const ob::SpaceInformation* si, SamplerContext ctx)
      : ob::ValidStateSampler(si),
        ctx_(ctx),
        uniform_(si->getStateSpace().get(), ctx.box, *ctx.rng),
        max_clearance_(si, ctx.box, *ctx.rng) {
    name_ = sampler_name(ctx.def.sampler);
  }

  bool sample(ob::State* s) override {
    ++ctx_.stats->samples_drawn;
    std::optional<Vec2> p = draw(s);
    if (!p || !ctx_.space->valid(*p) || !keep(*p)) {
      ++ctx_.stats->samples_rejected;
      return false;
    }
    set_position(s, *p);
    return true;
  }
  bool sampleNear(ob::State* s, const ob::State*, double) override { return sample(s); }

 private:
  std::optional<Vec2> draw(ob::State* s) {
    switch (ctx_.def.sampler) {
      case PlannerDef::Sampler::MedialAxis:
        return retract_to_medial_axis(*ctx_.space, uniform_.draw());
      case PlannerDef::Sampler::Uniform:
        return uniform_.draw();
      case PlannerDef::Sampler::MaxClearance:
        if (!max_clearance_.sample(s)) return std::nullopt;
        return position(s);
    }
    return std::nullopt;
  }

  bool keep(Vec2 p) {
    const double w = ctx_.def.sector_weight;
    if (w <= 0.0 || ctx_.max_visibility == 0) return true;
    const double odds = (1.0 + w * visibility_at(*ctx_.sectors, p)) /
                        (1.0 + w * static_cast<double>(ctx_.max_visibility));
    return ctx_.rng->uniform() < odds;
  }

  SamplerContext ctx_;
  SeededUniformSampler uniform_;
  SeededMaxClearance max_clearance_;
};

// OMPL's PRM with the sector-weighted connection strategy: a node tries its
// k + round(w v) nearest nodes.
class SectorPrm final : public og::PRM {
 public:
  SectorPrm(const ob::SpaceInformationPtr& si, const sectors::SectorMap& sectors,
            const PlannerDef& def)
      : og::PRM(si), sectors_(sectors), def_(def) {
    setNearestNeighbors<ompl::NearestNeighborsLinear>();
    // PRM::setup sets the distance only on a structure it creates itself.
    nn_->setDistanceFunction(
        [this](const Vertex a, const Vertex b) { return distanceFunction(a, b); });
    setConnectionStrategy([this](const Vertex v) -> const std::vector<Vertex>& {
      const Vec2 p = position(stateProperty_[v]);
      const int k = def_.neighbours +
                    static_cast<int>(std::lround(def_.sector_weight * visibility_at(sectors_, p)));
      nn_->nearestK(v, static_cast<std::size_t>(k), neighbours_);
      return neighbours_;
    });
  }
  Vec2 position_of(Vertex v) const { return position(stateProperty_[v]); }

 private:
  const sectors::SectorMap& sectors_;
  PlannerDef def_;
  std::vector<Vertex> neighbours_;
};

// The PRM's graph as plain nodes (located in the sectors) and sorted edges.
void export_prm(const SectorPrm& prm, const sectors::SectorMap& sectors, const FreeSpace& space,
                std::vector<RoadmapNode>& nodes,
                std::vector<std::pair<std::uint32_t, std::uint32_t>>& edges) {
  const og::PRM::Graph& g = prm.getRoadmap();
  nodes.assign(boost::num_vertices(g), RoadmapNode{});
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    RoadmapNode& node = nodes[i];
    node.position = prm.position_of(static_cast<og::PRM::Vertex>(i));
    node.clearance_m = space.clearance(node.position);
    if (const auto s = sectors.locate(node.position)) {
      node.sector = static_cast<int>(*s);
      node.visibility = static_cast<int>(sectors.sectors()[*s].visibility_number());
    }
  }
  edges.clear();
  for (auto [it, end] = boost::edges(g); it != end; ++it) {
    const auto a = static_cast<std::uint32_t>(boost::source(*it, g));
    const auto b = static_cast<std::uint32_t>(boost::target(*it, g));
    edges.emplace_back(std::min(a, b), std::max(a, b));
  }
  std::sort(edges.begin(), edges.end());
}

}  // namespace

Roadmap Roadmap::build(const Map& map, const sectors::SectorMap& sectors, double radius_m,
                       const PlannerDef& def, std::uint64_t seed) {
  const auto t0 = std::chrono::steady_clock::now();
  Roadmap rm(map, radius_m + def.margin_m);
  rm.def_ = def;
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);

  const Box2 box = map.bounds();
  auto space = std::make_shared<ob::RealVectorStateSpace>(2);
  ob::RealVectorBounds bounds(2);
  bounds.setLow(0, box.min.x);
  bounds.setLow(1, box.min.y);
  bounds.setHigh(0, box.max.x);
  bounds.setHigh(1, box.max.y);
  space->setBounds(bounds);
  auto si = std::make_shared<ob::SpaceInformation>(space);
  si->setStateValidityChecker(std::make_shared<ClearanceChecker>(si, rm.space_));
  si->setMotionValidator(std::make_shared<SegmentValidator>(si, rm.space_));

  Rng rng(def.seed.value_or(seed));
  SamplerContext ctx;
  ctx.space = &rm.space_;
  ctx.sectors = &sectors;
  ctx.def = def;
  ctx.box = box;
  ctx.rng = &rng;
  ctx.max_visibility = static_cast<int>(sectors.max_visibility_number());
  ctx.stats = &rm.stats_;
  si->setValidStateSamplerAllocator(
      [ctx](const ob::SpaceInformation* s) -> ob::ValidStateSamplerPtr {
        return std::make_shared<RoadmapSampler>(s, ctx);
      });
  si->setup();

  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  pdef->setOptimizationObjective(std::make_shared<ob::PathLengthOptimizationObjective>(si));
  SectorPrm prm(si, sectors, def);
  prm.setProblemDefinition(pdef);
  prm.setup();
  // Count-based termination: the same seed gives the same roadmap on any
  // machine. While the graph (with its bridges) has several components, grow
  // it by a quarter more nodes, up to three times the nodes asked for.
  unsigned target = static_cast<unsigned>(def.nodes);
  std::size_t attempts_left = static_cast<std::size_t>(def.nodes) * 6000;
  while (true) {
    prm.growRoadmap(ob::PlannerTerminationCondition(
        [&] { return prm.milestoneCount() >= target || --attempts_left == 0; }));
    export_prm(prm, sectors, rm.space_, rm.nodes_, rm.edges_);
    rm.stats_.components = rm.bridge_components();
    if (rm.stats_.components <= 1 || attempts_left == 0 ||
        target >= 3 * static_cast<unsigned>(def.nodes))
      break;
    target += std::max(1u, static_cast<unsigned>(def.nodes) / 4);
  }
  rm.index_edges();
  rm.sectors_ = &sectors;
  rm.stats_.build_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return rm;
}

void Roadmap::index_edges() {
  adjacency_.assign(nodes_.size(), {});
  for (const auto& [a, b] : edges_) {
    const double len = norm(nodes_[a].position - nodes_[b].position);
    adjacency_[a].emplace_back(b, len);
    adjacency_[b].emplace_back(a, len);
  }
}

std::size_t Roadmap::bridge_components() {
  // PRM's k-nearest connections can leave a narrow passage (a doorway in a
  // thin wall) unbridged when each side's nearest nodes are all on its own
  // side. Join components deterministically: for every node, try the nearest
  // nodes of other components, nearest pairs first, until one edge joins them.
  const std::size_t n = nodes_.size();
  UnionFind sets(n);
  for (const auto& [a, b] : edges_) sets.unite(a, b);
  std::size_t bridges = 0;
  struct Pair {
    double d;
    std::uint32_t a, b;
  };
  std::vector<Pair> pairs;
  for (std::uint32_t a = 0; a < n; ++a)
    for (std::uint32_t b = a + 1; b < n; ++b)
      if (!sets.same(a, b)) pairs.push_back({norm(nodes_[a].position - nodes_[b].position), a, b});
  std::sort(pairs.begin(), pairs.end(), [](const Pair& x, const Pair& y) {
    return x.d < y.d || (x.d == y.d && (x.a < y.a || (x.a == y.a && x.b < y.b)));
  });
  for (const Pair& p : pairs) {
    if (sets.same(p.a, p.b)) continue;
    if (!space_.segment_valid(nodes_[p.a].position, nodes_[p.b].position)) continue;
    sets.unite(p.a, p.b);
    edges_.emplace_back(p.a, p.b);
    ++bridges;
  }
  stats_.bridges = bridges;
  std::size_t components = 0;
  for (std::uint32_t a = 0; a < n; ++a) components += sets.find(a) == a;
  return components;
}

std::vector<Vec2> Roadmap::centre_in_passages(const std::vector<Vec2>& path,
                                              double wanted_m) const {
  // Where a segment passes closer to a wall than wanted (a roadmap edge that
  // crosses a doorway at a slant), insert the medial-axis point retracted
  // from its tightest spot, if that opens it up: the path then crosses the
  // doorway in its middle, where the uncertainty ellipse fits best.
  std::vector<Vec2> out{path.front()};
  const std::function<void(Vec2, Vec2, int)> refine = [&](Vec2 a, Vec2 b, int depth) {
    const double len = norm(b - a);
    const int n = std::max(2, static_cast<int>(len / 0.02));
    double worst = std::numeric_limits<double>::infinity();
    Vec2 tight = a;
    for (int i = 1; i < n; ++i) {
      const Vec2 p = a + (b - a) * (static_cast<double>(i) / n);
      const double c = space_.clearance(p);
      if (c < worst) {
        worst = c;
        tight = p;
      }
    }
    if (depth > 0 && worst < wanted_m) {
      const auto m = retract_to_medial_axis(space_, tight);
      if (m && space_.clearance(*m) > worst + 0.02 && space_.segment_valid(a, *m) &&
          space_.segment_valid(*m, b)) {
        refine(a, *m, depth - 1);
        refine(*m, b, depth - 1);
        return;
      }
    }
    out.push_back(b);
  };
  for (std::size_t i = 1; i < path.size(); ++i) refine(path[i - 1], path[i], 3);
  return out;
}

bool Roadmap::edge_open(std::uint32_t a, std::uint32_t b) const {
  const Vec2 pa = nodes_[a].position, pb = nodes_[b].position;
  for (const BlockedSpot& s : space_.blocked())
    if (distance_to_segment(s.center, pa, pb) < s.radius_m + space_.radius_m()) return false;
  return true;
}

std::optional<Path> Roadmap::plan(Vec2 from, Vec2 to, double smoothing_clearance_m) const {
  const double r = space_.radius_m();
  // A straight way that keeps the smoothing clearance is the way. One that
  // keeps only the radius (from a doorway to a goal beyond it, grazing the
  // jamb) is taken only where the roadmap's way is half again as long or
  // there is none: with a few centimetres to spare no uncertainty ellipse
  // fits past the jamb, and the subgoals shrink to nothing there.
  const bool straight = space_.segment_valid(from, to);
  if (straight && space_.segment_valid(from, to, r + smoothing_clearance_m))
    return Path{{from, to}};
  const std::optional<Path> via = via_roadmap(from, to, smoothing_clearance_m);
  if (straight && (!via || via->length_m() > kTightCost * norm(to - from))) return Path{{from, to}};
  return via;
}

std::optional<Path> Roadmap::via_roadmap(Vec2 from, Vec2 to, double smoothing_clearance_m) const {
  const double r = space_.radius_m();
  const std::size_t n = nodes_.size();
  // Entry and exit: the nearest nodes reachable by a valid segment.
  // An escape from inside a blocked spot's reach must not get nearer to it.
  const auto moves_away_from_blocked = [&](Vec2 p, Vec2 q) {
    for (const BlockedSpot& s : space_.blocked()) {
      const double need = std::min(norm(p - s.center), s.radius_m + r);
      if (distance_to_segment(s.center, p, q) < need - 1e-9) return false;
    }
    return true;
  };
  // Links to the nearest nodes; with `extra` the segment must keep the
  // smoothing clearance (so that the path does not graze a door jamb on its
  // way to the roadmap), with `escape` it only has to stay out of the walls.
  const auto links = [&](Vec2 p, double extra, bool escape) {
    std::vector<std::uint32_t> order(n);
    std::iota(order.begin(), order.end(), 0u);
    std::stable_sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
      return norm(nodes_[a].position - p) < norm(nodes_[b].position - p);
    });
    std::vector<std::pair<std::uint32_t, double>> out;
    const std::size_t want = 3 * static_cast<std::size_t>(def_.neighbours);
    for (const std::uint32_t i : order) {
      const Vec2 q = nodes_[i].position;
      const bool ok = escape ? space_.map().in_free_space(p) &&
                                   space_.segment_wall_distance(p, q) > 0.0 && space_.valid(q) &&
                                   moves_away_from_blocked(p, q)
                             : space_.segment_valid(p, q, r + extra);
      if (ok) out.emplace_back(i, norm(q - p));
      if (out.size() >= want) break;
    }
    return out;
  };
  // Links that keep the smoothing clearance, and links that keep only the
  // radius at half again their length: A* takes a tight link only when it
  // saves a detour.
  const auto best_links = [&](Vec2 p, bool may_escape) {
    auto l = links(p, smoothing_clearance_m, false);
    for (auto [i, d] : links(p, 0.0, false)) l.emplace_back(i, kTightCost * d);
    if (l.empty() && may_escape) l = links(p, 0.0, true);
    return l;
  };
  const auto entry = best_links(from, true);
  const auto exit = best_links(to, false);
  if (entry.empty() || exit.empty()) return std::nullopt;

  // A* over the nodes; index n is the goal.
  std::vector<double> cost(n + 1, std::numeric_limits<double>::infinity());
  std::vector<std::int64_t> prev(n + 1, -1);
  std::vector<double> to_goal(n, std::numeric_limits<double>::infinity());
  for (const auto& [i, d] : exit) to_goal[i] = std::min(to_goal[i], d);
  using Item = std::pair<double, std::uint32_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  const auto h = [&](std::uint32_t i) { return i == n ? 0.0 : norm(nodes_[i].position - to); };
  for (const auto& [i, d] : entry)
    if (d < cost[i]) {
      cost[i] = d;
      open.emplace(d + h(i), i);
    }
  while (!open.empty()) {
    const auto [f, u] = open.top();
    open.pop();
    if (u == n) break;
    if (f > cost[u] + h(u) + 1e-12) continue;
    const auto relax = [&](std::uint32_t v, double w) {
      if (cost[u] + w < cost[v]) {
        cost[v] = cost[u] + w;
        prev[v] = u;
        open.emplace(cost[v] + h(v), v);
      }
    };
    if (std::isfinite(to_goal[u])) relax(static_cast<std::uint32_t>(n), to_goal[u]);
    for (const auto& [v, w] : adjacency_[u])
      if (space_.blocked().empty() || edge_open(u, v)) relax(v, w);
  }
  if (!std::isfinite(cost[n])) return std::nullopt;
  std::vector<Vec2> raw{to};
  for (std::int64_t v = prev[n]; v >= 0; v = prev[static_cast<std::size_t>(v)])
    raw.push_back(nodes_[static_cast<std::size_t>(v)].position);
  raw.push_back(from);
  std::reverse(raw.begin(), raw.end());

  raw = centre_in_passages(raw, r + smoothing_clearance_m);

  // Greedy shortcuts that keep the extra clearance (the medial axis keeps the
  // robot away from walls; a shortcut must not give that up entirely).
  Path path{{raw.front()}};
  for (std::size_t i = 0; i + 1 < raw.size();) {
    std::size_t j = raw.size() - 1;
    while (j > i + 1 && !space_.segment_valid(raw[i], raw[j], r + smoothing_clearance_m)) --j;
    path.points.push_back(raw[j]);
    i = j;
  }
  return path;
}

std::optional<Path> Roadmap::grid_plan(Vec2 from, Vec2 to, double res) const {
  const Box2 box = space_.map().bounds();
  const int nx = static_cast<int>(std::ceil((box.max.x - box.min.x) / res));
  const int ny = static_cast<int>(std::ceil((box.max.y - box.min.y) / res));
  if (nx <= 0 || ny <= 0) return std::nullopt;
  const auto cell_of = [&](Vec2 p) {
    const int ix = std::clamp(static_cast<int>(std::floor((p.x - box.min.x) / res)), 0, nx - 1);
    const int iy = std::clamp(static_cast<int>(std::floor((p.y - box.min.y) / res)), 0, ny - 1);
    return iy * nx + ix;
  };
  const auto center = [&](int c) {
    return Vec2{box.min.x + (c % nx + 0.5) * res, box.min.y + (c / nx + 0.5) * res};
  };
  const double r = space_.radius_m();
  std::vector<float> clear(static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny),
                           std::numeric_limits<float>::quiet_NaN());
  const auto clearance = [&](int c) {
    float& v = clear[static_cast<std::size_t>(c)];
    if (std::isnan(v)) v = static_cast<float>(space_.clearance(center(c)));
    return static_cast<double>(v);
  };
  const int start = cell_of(from), goal = cell_of(to);
  if (!space_.valid(to)) return std::nullopt;
  std::vector<double> cost(clear.size(), std::numeric_limits<double>::infinity());
  std::vector<int> prev(clear.size(), -1);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  cost[static_cast<std::size_t>(start)] = 0.0;
  open.emplace(norm(center(start) - to), start);
  const int dx[8] = {1, -1, 0, 0, 1, 1, -1, -1}, dy[8] = {0, 0, 1, -1, 1, -1, 1, -1};
  bool found = false;
  while (!open.empty()) {
    const auto [f, u] = open.top();
    open.pop();
    if (u == goal) {
      found = true;
      break;
    }
    const double cu = cost[static_cast<std::size_t>(u)];
    if (f > cu + norm(center(u) - to) + 1e-9) continue;
    const double clear_u = u == start ? space_.clearance(from) : clearance(u);
    for (int k = 0; k < 8; ++k) {
      const int x = u % nx + dx[k], y = u / nx + dy[k];
      if (x < 0 || y < 0 || x >= nx || y >= ny) continue;
      const int v = y * nx + x;
      const double cv = clearance(v);
      // Valid cells; from an invalid one (the start after a stop near an
      // obstacle) only a climb in clearance, never into a wall.
      if (!(cv >= r || (clear_u < r && cv > clear_u && cv > 0.0))) continue;
      const double w = (k < 4 ? 1.0 : std::sqrt(2.0)) * res;
      if (cu + w < cost[static_cast<std::size_t>(v)]) {
        cost[static_cast<std::size_t>(v)] = cu + w;
        prev[static_cast<std::size_t>(v)] = u;
        open.emplace(cu + w + norm(center(v) - to), v);
      }
    }
  }
  if (!found) return std::nullopt;
  std::vector<Vec2> raw{to};
  for (int c = prev[static_cast<std::size_t>(goal)]; c >= 0 && c != start;
       c = prev[static_cast<std::size_t>(c)])
    raw.push_back(center(c));
  raw.push_back(from);
  std::reverse(raw.begin(), raw.end());
  // Shortcuts where a straight segment is valid; the first steps of an
  // escape are kept as they are.
  Path path{{raw.front()}};
  for (std::size_t i = 0; i + 1 < raw.size();) {
    std::size_t j = raw.size() - 1;
    while (j > i + 1 && !space_.segment_valid(raw[i], raw[j])) --j;
    path.points.push_back(raw[j]);
    i = j;
  }
  return path;
}

void Roadmap::grow_along(const std::vector<Vec2>& path) {
  const double r = space_.radius_m();
  const auto map_valid = [&](Vec2 a, Vec2 b) {
    return space_.wall_distance(a) >= r && space_.wall_distance(b) >= r &&
           space_.map().in_free_space(a) && space_.map().in_free_space(b) &&
           space_.segment_clear(a, b, r);
  };
  std::int64_t last = -1;
  for (std::size_t i = 1; i + 1 < path.size(); ++i) {
    const Vec2 p = path[i];
    if (!space_.map().in_free_space(p) || space_.wall_distance(p) < r) {
      last = -1;
      continue;
    }
    RoadmapNode node;
    node.position = p;
    node.clearance_m = space_.wall_distance(p);
    if (sectors_)
      if (const auto s = sectors_->locate(p)) {
        node.sector = static_cast<int>(*s);
        node.visibility = static_cast<int>(sectors_->sectors()[*s].visibility_number());
      }
    const auto id = static_cast<std::uint32_t>(nodes_.size());
    // Joined to the nearest existing nodes that a valid segment reaches.
    std::vector<std::uint32_t> order(nodes_.size());
    std::iota(order.begin(), order.end(), 0u);
    std::stable_sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
      return norm(nodes_[a].position - p) < norm(nodes_[b].position - p);
    });
    nodes_.push_back(node);
    ++grown_;
    if (last >= 0) edges_.emplace_back(static_cast<std::uint32_t>(last), id);
    int joined = 0;
    for (const std::uint32_t j : order) {
      if (joined >= def_.neighbours) break;
      if (static_cast<std::int64_t>(j) == last) continue;
      if (map_valid(nodes_[j].position, p)) {
        edges_.emplace_back(j, id);
        ++joined;
      }
    }
    last = id;
  }
  index_edges();
}

std::optional<Path> Roadmap::plan_or_grow(Vec2 from, Vec2 to, double resolution_m) {
  // A roadmap way longer than the free space's own by this much is a detour
  // that the blocked spots forced on a sparse graph (back to a far node and
  // across): the grid's way is taken, and grown into the roadmap.
  constexpr double kDetour_m = 1.0;
  auto path = plan(from, to);
  if (path && space_.blocked().empty()) return path;
  auto grid = grid_plan(from, to, resolution_m);
  if (!grid || (path && grid->length_m() > path->length_m() - kDetour_m)) return path;
  grow_along(grid->points);
  return grid;
}

}  // namespace sectornav::nav
