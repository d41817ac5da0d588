#include "sectornav/sim/acoustic_sonar.hpp"

#include "sectornav/core/ray_cast.hpp"

#include <algorithm>
#include <cmath>

#include "sectornav/core/features.hpp"

namespace sectornav::sim {

namespace {

constexpr double kEps = 1e-9;

// Walls and concave corners of a ring with free space on its left; the same
// traversal as extract_features, for the unknown obstacles.
void add_ring(const Ring& ring, EchoSource wall_source, EchoSource corner_source,
              std::vector<Reflector>& walls, std::vector<CornerReflector>& corners) {
  const int n = static_cast<int>(ring.size());
  const int first = static_cast<int>(walls.size());
  for (int i = 0; i < n; ++i) {
    const Vec2 a = ring[i], b = ring[(i + 1) % n];
    walls.push_back({a, b, normalized(perp_left(b - a)), wall_source, -1});
  }
  for (int i = 0; i < n; ++i) {
    const Vec2 u = ring[(i + n - 1) % n], a = ring[i], b = ring[(i + 1) % n];
    if (cross(a - u, b - a) > 0.0) {
      CornerReflector c;
      c.vertex = a;
      c.wedge_from = normalized(b - a);
      c.wedge_to = normalized(u - a);
      c.source = corner_source;
      c.edge_a = first + i;
      c.edge_b = first + (i + n - 1) % n;
      corners.push_back(c);
    }
  }
}

bool in_wedge(const CornerReflector& c, Vec2 d) {
  return cross(c.wedge_from, d) > 0.0 && cross(d, c.wedge_to) > 0.0;
}

}  // namespace

SonarScene::SonarScene(const Map& map, const WorldDef& world) {
  // Map walls and corners carry their feature ids; they come first so that a
  // reflector's index is its wall id.
  const std::vector<Feature> features = extract_features(map);
  std::vector<int> ring_offset(map.rings().size() + 1, 0);
  for (std::size_t r = 0; r < map.rings().size(); ++r)
    ring_offset[r + 1] = ring_offset[r] + static_cast<int>(map.rings()[r].size());
  for (const Feature& f : features) {
    if (f.kind == FeatureKind::Wall) {
      reflectors_.push_back({f.a, f.b, f.normal, EchoSource::Wall, static_cast<int>(f.id)});
    } else {
      const int n = static_cast<int>(map.rings()[f.ring].size());
      CornerReflector c;
      c.vertex = f.a;
      c.wedge_from = f.wedge_from;
      c.wedge_to = f.wedge_to;
      c.source = EchoSource::Corner;
      c.feature_id = static_cast<int>(f.id);
      c.edge_a = ring_offset[f.ring] + f.index;
      c.edge_b = ring_offset[f.ring] + (f.index + n - 1) % n;
      corners_.push_back(c);
    }
  }
  for (const UnknownObstacle& u : world.unknown_obstacles) {
    if (u.shape == UnknownObstacle::Shape::Circle) {
      rounds_.push_back({u.center, u.radius_m});
      continue;
    }
    Ring ring = u.polygon;  // free space outside: make it clockwise
    if (signed_area(ring) > 0.0) std::reverse(ring.begin(), ring.end());
    add_ring(ring, EchoSource::UnknownObstacle, EchoSource::UnknownObstacle, reflectors_, corners_);
  }
  build_grid();
  for (const Mover& m : world.movers) {
    MoverOutline o;
    if (m.shape == UnknownObstacle::Shape::Circle) {
      o.round = static_cast<int>(rounds_.size());
      rounds_.push_back({m.position_at(0.0), m.radius_m});
    } else {
      Ring ring = m.polygon;
      if (signed_area(ring) > 0.0) std::reverse(ring.begin(), ring.end());
      std::vector<CornerReflector> no_corners;  // a mover's corners are not simulated
      o.first = moving_local_.size();
      add_ring(ring, EchoSource::UnknownObstacle, EchoSource::UnknownObstacle, moving_local_,
               no_corners);
      o.count = moving_local_.size() - o.first;
    }
    movers_.push_back(o);
  }
  moving_ = moving_local_;
  for (std::size_t i = 0; i < movers_.size(); ++i) place_mover(i, world.movers[i].position_at(0.0));
}

void SonarScene::place_mover(std::size_t i, Vec2 center) {
  const MoverOutline& o = movers_.at(i);
  if (o.round >= 0) {
    rounds_[static_cast<std::size_t>(o.round)].center = center;
    return;
  }
  for (std::size_t k = o.first; k < o.first + o.count; ++k) {
    moving_[k].a = moving_local_[k].a + center;
    moving_[k].b = moving_local_[k].b + center;
  }
}

void SonarScene::build_grid() {
  Box2 box;
  for (const Reflector& r : reflectors_) {
    box.expand(r.a);
    box.expand(r.b);
  }
  if (reflectors_.empty()) box = {{0, 0}, {1, 1}};
  const double w = box.max.x - box.min.x, h = box.max.y - box.min.y;
  // About four reflectors per occupied cell on room-like maps.
  cell_m_ = std::max(
      {0.25, std::sqrt(std::max(w * h, 1e-6) * 4.0 /
                       static_cast<double>(std::max<std::size_t>(reflectors_.size(), 1)))});
  grid_origin_ = box.min - Vec2{1e-6, 1e-6};
  nx_ = std::max(1, static_cast<int>(std::ceil((w + 2e-6) / cell_m_)));
  ny_ = std::max(1, static_cast<int>(std::ceil((h + 2e-6) / cell_m_)));
  std::vector<std::vector<int>> cells(static_cast<std::size_t>(nx_ * ny_));
  for (int k = 0; k < static_cast<int>(reflectors_.size()); ++k) {
    // Cells along the segment, by walking it like a ray.
    const Reflector& r = reflectors_[k];
    const double len = norm(r.b - r.a);
    walk(r.a, (r.b - r.a) * (1.0 / len), len, [&](int cell, double) {
      auto& c = cells[static_cast<std::size_t>(cell)];
      if (c.empty() || c.back() != k) c.push_back(k);
      return false;
    });
  }
  cell_start_.assign(1, 0);
  cell_items_.clear();
  for (const auto& c : cells) {
    cell_items_.insert(cell_items_.end(), c.begin(), c.end());
    cell_start_.push_back(static_cast<int>(cell_items_.size()));
  }
  stamp_.assign(reflectors_.size(), 0);
}

// Visits the grid cells met by the ray, in order, with the distance at which
// the ray leaves each; stops when `visit` returns true.
template <class Visit>
void SonarScene::walk(Vec2 o, Vec2 d, double max_distance, Visit&& visit) const {
  const Vec2 p = o - grid_origin_;
  int ix = static_cast<int>(std::floor(p.x / cell_m_));
  int iy = static_cast<int>(std::floor(p.y / cell_m_));
  const int step_x = d.x > 0 ? 1 : -1, step_y = d.y > 0 ? 1 : -1;
  const double inf = 1e300;
  const double dtx = d.x != 0.0 ? cell_m_ / std::abs(d.x) : inf;
  const double dty = d.y != 0.0 ? cell_m_ / std::abs(d.y) : inf;
  double tx = d.x != 0.0 ? ((ix + (step_x > 0 ? 1 : 0)) * cell_m_ - p.x) / d.x : inf;
  double ty = d.y != 0.0 ? ((iy + (step_y > 0 ? 1 : 0)) * cell_m_ - p.y) / d.y : inf;
  double t = 0.0;
  while (t <= max_distance) {
    const double exit = std::min(tx, ty);
    if (ix >= 0 && iy >= 0 && ix < nx_ && iy < ny_) {
      if (visit(iy * nx_ + ix, exit)) return;
    } else if ((ix < 0 && step_x < 0) || (ix >= nx_ && step_x > 0) || (iy < 0 && step_y < 0) ||
               (iy >= ny_ && step_y > 0)) {
      return;  // left the grid for good
    }
    t = exit;
    if (tx < ty) {
      ix += step_x;
      tx += dtx;
    } else {
      iy += step_y;
      ty += dty;
    }
  }
}

std::optional<RayHit> SonarScene::cast(Vec2 o, Vec2 d, double max_distance, int skip) const {
  std::optional<RayHit> best;
  double best_t = max_distance;
  ++query_;
  if (query_ == 0) {  // wrapped: reset the stamps
    std::fill(stamp_.begin(), stamp_.end(), 0u);
    query_ = 1;
  }
  // Reflector k against the ray: kept when it is the nearest hit so far.
  auto test = [&](const Reflector& r, int k) {
    const auto hit = ray_segment(o, d, r.a, r.b);
    if (!hit || hit->t <= kEps || hit->t > best_t || hit->u < 0.0 || hit->u > 1.0) return;
    const double t = hit->t;
    best_t = t;
    RayHit h;
    h.distance_m = t;
    h.point = o + d * t;
    h.normal = dot(r.normal, d) > 0.0 ? -r.normal : r.normal;
    h.reflector = k;
    h.source = r.source;
    h.feature_id = r.feature_id;
    best = h;
  };
  walk(o, d, max_distance, [&](int cell, double exit) {
    for (int i = cell_start_[cell]; i < cell_start_[cell + 1]; ++i) {
      const int k = cell_items_[i];
      if (k == skip || stamp_[k] == query_) continue;
      stamp_[k] = query_;
      test(reflectors_[k], k);
    }
    return best && best_t <= exit;  // nothing in a later cell can be nearer
  });
  const int moving_base = static_cast<int>(reflectors_.size());
  for (int j = 0; j < static_cast<int>(moving_.size()); ++j) {
    const int k = moving_base + j;
    if (k != skip) test(moving_[static_cast<std::size_t>(j)], k);
  }
  for (const RoundReflector& c : rounds_) {
    const Vec2 oc = o - c.center;
    const double b = dot(oc, d), cc = dot(oc, oc) - c.radius_m * c.radius_m;
    const double disc = b * b - cc;
    if (disc < 0.0) continue;
    const double t = -b - std::sqrt(disc);
    if (t <= kEps || t > best_t) continue;
    best_t = t;
    RayHit h;
    h.distance_m = t;
    h.point = o + d * t;
    h.normal = normalized(h.point - c.center);
    h.reflector = -1;
    h.source = EchoSource::UnknownObstacle;
    best = h;
  }
  return best;
}

bool SonarScene::clear(Vec2 from, Vec2 to, int skip_a, int skip_b) const {
  const double len = norm(to - from);
  if (len <= kEps) return true;
  const Vec2 d = (to - from) * (1.0 / len);
  const double limit = len * (1.0 - 1e-9);
  Vec2 o = from;
  double travelled = 0.0;
  int skip = skip_a;
  // A hit on the second skipped edge is stepped over and the cast resumed.
  while (true) {
    const auto hit = cast(o, d, limit - travelled, skip);
    if (!hit) return true;
    if (hit->reflector != skip_b || skip_b < 0) return false;
    travelled += hit->distance_m;
    o = hit->point;
    skip = skip_b;
  }
}

Echo AcousticSonar::ideal(const SonarScene& scene, Vec2 origin, double axis_rad) const {
  ++counters_.firings;
  if (def_.model == SonarDef::Model::Ray) {
    // One ray along the axis; the nearest surface echoes whatever the angle.
    ++counters_.rays;
    ++counters_.casts;
    Echo e;
    const auto hit = scene.cast(origin, {std::cos(axis_rad), std::sin(axis_rad)}, def_.max_range_m);
    if (hit && hit->distance_m >= def_.min_range_m) {
      e.range_m = hit->distance_m;
      e.truth = {hit->source, hit->feature_id};
    }
    return e;
  }
  Echo best;
  double best_range = 1e300;
  const int n = std::max(1, def_.fan_rays);
  const double cos_inc = std::cos(def_.max_incidence_rad);
  for (int i = 0; i < n; ++i) {
    const double off =
        n == 1 ? 0.0 : def_.beam_half_angle_rad * (-1.0 + 2.0 * i / static_cast<double>(n - 1));
    Vec2 o = origin;
    Vec2 d{std::cos(axis_rad + off), std::sin(axis_rad + off)};
    double path = 0.0;
    int skip = -1;
    ++counters_.rays;
    for (int bounce = 0; bounce <= def_.max_bounces; ++bounce) {
      ++counters_.casts;
      const auto hit = scene.cast(o, d, std::min(def_.max_range_m, best_range) - path, skip);
      if (!hit) break;
      path += hit->distance_m;
      const double c = -dot(d, hit->normal);  // cosine of the incidence angle
      if (c >= cos_inc) {
        if (path >= def_.min_range_m && path < best_range) {
          best_range = path;
          best.range_m = path;
          best.truth = bounce == 0 ? EchoTruth{hit->source, hit->feature_id}
                                   : EchoTruth{EchoSource::Ghost, -1};
        }
        break;
      }
      d = d + hit->normal * (2.0 * c);  // specular reflection
      o = hit->point;
      skip = hit->reflector;
    }
  }
  // Corners: a retroreflector returns the strongest echo, so one that arrives
  // within the range resolution of the first echo names the reading.
  const Vec2 axis{std::cos(axis_rad), std::sin(axis_rad)};
  const double cos_half = std::cos(def_.beam_half_angle_rad);
  const double first = best_range;
  double best_corner = 1e300;
  for (const CornerReflector& c : scene.corners()) {
    const Vec2 to = c.vertex - origin;
    const double r = norm(to);
    if (r < def_.min_range_m || r > def_.max_range_m || r >= best_corner) continue;
    if (r > first + def_.echo_resolution_m) continue;
    if (dot(to, axis) < cos_half * r) continue;  // outside the beam
    if (!in_wedge(c, -to)) continue;
    ++counters_.casts;
    if (!scene.clear(origin, c.vertex, c.edge_a, c.edge_b)) continue;
    best_corner = r;
    best.range_m = std::min(r, first);
    best.truth = {c.source, c.feature_id};
  }
  if (!best.range_m) best.truth = {EchoSource::None, -1};
  return best;
}

Echo AcousticSonar::fire(const SonarScene& scene, Vec2 origin, double axis_rad, Rng& rng,
                         bool noiseless) const {
  // The same two draws on every firing, so that the stream does not depend on
  // what was heard.
  const double u = rng.uniform();
  const double z = rng.normal();
  Echo e = ideal(scene, origin, axis_rad);
  if (noiseless || !e.range_m) return e;
  if (u < def_.dropout_probability) return Echo{std::nullopt, {EchoSource::None, -1}};
  const double sigma = def_.range_noise_m + def_.range_noise_fraction * *e.range_m;
  e.range_m = std::max(0.0, *e.range_m + sigma * z);
  return e;
}

}  // namespace sectornav::sim
