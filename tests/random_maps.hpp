#pragma once
// Random valid maps for property tests: a star-shaped boundary (with reflex
// vertices) and small convex obstacles placed by rejection.

#include <cmath>
#include <numbers>
#include <random>

#include "sectornav/core/map.hpp"

namespace sectornav::testing {

inline Map random_map(std::uint64_t seed, int boundary_vertices, int obstacles, double size_m) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (;;) {
    Ring boundary;
    const Vec2 c{size_m / 2, size_m / 2};
    for (int i = 0; i < boundary_vertices; ++i) {
      const double a = 2 * std::numbers::pi * (i + 0.2 + 0.6 * u(rng)) / boundary_vertices;
      const double r = size_m * (0.3 + 0.2 * u(rng));
      boundary.push_back({c.x + r * std::cos(a), c.y + r * std::sin(a)});
    }
    if (check_ring(boundary, 1e-9)) continue;
    std::vector<Ring> obs;
    for (int tries = 0; tries < 200 && static_cast<int>(obs.size()) < obstacles; ++tries) {
      const Vec2 p{size_m * (0.2 + 0.6 * u(rng)), size_m * (0.2 + 0.6 * u(rng))};
      const int k = 3 + static_cast<int>(u(rng) * 3);
      const double r = size_m * (0.02 + 0.05 * u(rng));
      Ring o;
      const double phase = u(rng) * 2 * std::numbers::pi;
      for (int i = 0; i < k; ++i) {
        const double a = phase + 2 * std::numbers::pi * i / k;
        o.push_back({p.x + r * std::cos(a), p.y + r * std::sin(a)});
      }
      std::vector<Ring> trial = obs;
      trial.push_back(o);
      if (!check_map(boundary, trial)) obs = std::move(trial);
    }
    return Map(boundary, obs);
  }
}

}  // namespace sectornav::testing
