// Map simplification: Douglas–Peucker on closed rings against its own
// guarantee checked by brute force and the analytic vertex count of a
// circle, and the recovery of filleted room corners.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "sectornav/core/map.hpp"
#include "sectornav/core/simplify.hpp"

namespace sectornav {
namespace {

// The largest distance from a vertex of `raw` to the ring `s`.
double worst_deviation(const Ring& raw, const Ring& s) {
  double worst = 0.0;
  for (const Vec2 p : raw) worst = std::max(worst, distance_to_ring(s, p));
  return worst;
}

TEST(Simplify, ANoisyStraightWallIsOneWall) {
  // A 6 m x 0.5 m rectangle traced every 2 cm with +-1 cm of noise.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> noise(-0.01, 0.01);
  const Vec2 c[4] = {{0, 0}, {6, 0}, {6, 0.5}, {0, 0.5}};
  Ring raw;
  for (int k = 0; k < 4; ++k) {
    const Vec2 a = c[k], b = c[(k + 1) % 4];
    const int n = static_cast<int>(norm(b - a) / 0.02);
    for (int i = 0; i < n; ++i) {
      const Vec2 p = a + (b - a) * (static_cast<double>(i) / n);
      raw.push_back(i == 0 ? p : p + Vec2{noise(rng), noise(rng)});
    }
  }
  // Douglas–Peucker alone keeps every vertex within its tolerance, but takes
  // noisy points near the corners for corners.
  const Ring dp = simplify_ring(raw, 0.03);
  EXPECT_LE(worst_deviation(raw, dp), 0.03);
  // As walls: four, meeting at the corners (the fitted lines are off by the
  // noise's mean, a few millimetres).
  const Ring s = vectorize_ring(raw, 0.03, 0.2, 0.3);
  ASSERT_EQ(s.size(), 4u);
  for (int k = 0; k < 4; ++k) {
    double nearest = 1e9;
    for (const Vec2 v : s) nearest = std::min(nearest, norm(v - c[k]));
    EXPECT_LT(nearest, 0.015) << k;  // 1.5 times the noise's amplitude
  }
  EXPECT_FALSE(check_ring(s, 1e-9));
}

TEST(Simplify, ACircleNeedsTheVerticesItsChordErrorAllows) {
  // A chord of angle t deviates r (1 - cos(t/2)) from the circle: at most
  // `tol` needs t <= 2 acos(1 - tol / r), so at least 2 pi / t vertices.
  const double r = 1.0, tol = 0.01;
  Ring raw;
  for (int i = 0; i < 2000; ++i) {
    const double a = 2 * std::numbers::pi * i / 2000;
    raw.push_back({r * std::cos(a), r * std::sin(a)});
  }
  const Ring s = simplify_ring(raw, tol);
  const double least = 2 * std::numbers::pi / (2 * std::acos(1 - tol / r));
  EXPECT_GE(static_cast<double>(s.size()), std::floor(least));
  EXPECT_LE(static_cast<double>(s.size()), 2 * std::ceil(least));
  EXPECT_LE(worst_deviation(raw, s), tol + 1e-12);
}

TEST(Simplify, CollinearAndRepeatedVerticesGoAtAnyTolerance) {
  const Ring raw{{0, 0}, {1, 0}, {1, 0}, {2, 0}, {2, 1}, {1, 1}, {0, 1}, {0, 0.5}};
  const Ring s = simplify_ring(raw, 0.0);
  EXPECT_EQ(s.size(), 4u);
  EXPECT_FALSE(check_ring(s, 1e-9));
}

TEST(Simplify, FilletedRoomCornersAreRestored) {
  // A 5 m x 3 m room whose corners a gap-closing filter rounded to 0.2 m
  // radius, traced every 2.5 cm.
  const double w = 5, h = 3, f = 0.2;
  Ring raw;
  const Vec2 centre[4] = {{w - f, f}, {w - f, h - f}, {f, h - f}, {f, f}};
  for (int k = 0; k < 4; ++k) {
    const double a0 = (k - 1) * std::numbers::pi / 2;  // arc from a0 to a0 + 90 deg
    for (int i = 0; i <= 12; ++i) {
      const double a = a0 + (std::numbers::pi / 2) * i / 12;
      raw.push_back(centre[k] + Vec2{f * std::cos(a), f * std::sin(a)});
    }
    // Then the straight wall to the next arc.
    const Vec2 from = raw.back(),
               to = centre[(k + 1) % 4] + rotated(Vec2{f, 0}, a0 + std::numbers::pi / 2);
    const int n = static_cast<int>(norm(to - from) / 0.025);
    for (int i = 1; i < n; ++i) raw.push_back(from + (to - from) * (static_cast<double>(i) / n));
  }
  const Ring dp = simplify_ring(raw, 0.02);
  EXPECT_GT(dp.size(), 4u);  // the fillets leave chamfers
  const Ring s = restore_corners(dp, 0.4, 0.4);
  ASSERT_EQ(s.size(), 4u);
  const Vec2 corners[4] = {{0, 0}, {w, 0}, {w, h}, {0, h}};
  for (const Vec2 c : corners) {
    double nearest = 1e9;
    for (const Vec2 v : s) nearest = std::min(nearest, norm(v - c));
    EXPECT_LT(nearest, 0.01);
  }
  // A notch between two collinear walls is no corner to restore.
  const Ring notch{{0, 0}, {2, 0}, {2, 0.2}, {2.2, 0.2}, {2.2, 0}, {5, 0}, {5, 3}, {0, 3}};
  EXPECT_EQ(restore_corners(notch, 0.4, 0.4).size(), notch.size());
}

// A wall traced from scan points as facets that turn by a few degrees each
// way (a 4 m wall in 0.3 m pieces, its vertices up to 4 cm off the line):
// the facets merge into the wall, the room's right angles and a 0.1 m door
// jamb stay, and every vertex dropped lies within the tolerance of the
// result (checked against the input vertex by vertex).
TEST(Simplify, AJaggedWallsFacetsMergeIntoOneWallAndCornersStay) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> off(-0.04, 0.04);
  Ring ring{{0, 0}};
  for (int k = 1; k < 13; ++k) ring.push_back({0.3 * k, off(rng)});  // the jagged south wall
  // The room's east side with a jamb: 0.1 m in and out at right angles.
  for (const Vec2 v :
       std::vector<Vec2>{{4, 0}, {4, 1}, {3.9, 1}, {3.9, 1.9}, {4, 1.9}, {4, 3}, {0, 3}})
    ring.push_back(v);
  const double turn = 30.0 * std::numbers::pi / 180.0, tol = 0.15;
  const Ring s = merge_shallow_turns(ring, turn, tol, 0.05);
  EXPECT_FALSE(check_ring(s, 1e-9));
  // The south wall is one edge from (0, 0) to (4, 0); then the jamb's four
  // vertices and the room's other three corners: eight in all.
  ASSERT_EQ(s.size(), 8u);
  EXPECT_EQ(s[0], (Vec2{0, 0}));
  EXPECT_EQ(s[1], (Vec2{4, 0}));
  for (const Vec2 v : ring) EXPECT_LE(distance_to_ring(s, v), tol + 1e-12);
  // Turns sharper than the limit stay at any tolerance.
  const Ring zig{{0, 0}, {1, 0}, {1.05, 0.05}, {1.1, 0}, {3, 0}, {3, 2}, {0, 2}};
  EXPECT_EQ(merge_shallow_turns(zig, turn, 1.0, 1.0).size(), zig.size());
  // A round pillar drawn as a 16-gon (0.3 m radius: turns of 22.5 degrees;
  // dropping a vertex moves the outline 2.3 cm) turns one way only: it is
  // held to the one-way tolerance, not the zigzags' 0.15 m.
  Ring pillar;
  for (int k = 0; k < 16; ++k) {
    const double a = k * std::numbers::pi / 8.0;
    pillar.push_back({2.0 + 0.3 * std::cos(a), 1.5 + 0.3 * std::sin(a)});
  }
  EXPECT_EQ(merge_shallow_turns(pillar, turn, tol, 0.01).size(), pillar.size());
  const Ring coarser = merge_shallow_turns(pillar, turn, tol, 0.05);
  EXPECT_LT(coarser.size(), pillar.size());
  for (const Vec2 v : pillar) EXPECT_LE(distance_to_ring(coarser, v), 0.05 + 1e-12);
  // A tolerance of nothing drops only vertices on the line.
  const Ring flat{{0, 0}, {1, 0}, {2, 0}, {2, 0.01}, {3, 0}, {3, 2}, {0, 2}};
  const Ring kept = merge_shallow_turns(flat, turn, 0.0, 0.0);
  EXPECT_EQ(kept.size(), flat.size() - 1);

  // Random jagged rooms: whatever is merged, every input vertex stays within
  // the tolerance of the output ring, and the output's vertices are input
  // vertices in order.
  for (int trial = 0; trial < 50; ++trial) {
    std::uniform_real_distribution<double> jitter(-0.03, 0.03);
    Ring room;
    const Vec2 c[4] = {{0, 0}, {5, 0}, {5, 4}, {0, 4}};
    for (int k = 0; k < 4; ++k)
      for (int i = 0; i < 20; ++i) {
        const Vec2 p = c[k] + (c[(k + 1) % 4] - c[k]) * (i / 20.0);
        room.push_back(i == 0 ? p : p + Vec2{jitter(rng), jitter(rng)});
      }
    const Ring m = merge_shallow_turns(room, turn, 0.05, 0.05);
    EXPECT_GE(m.size(), 4u);
    EXPECT_LT(m.size(), room.size());
    for (const Vec2 v : room) EXPECT_LE(distance_to_ring(m, v), 0.05 + 1e-12) << trial;
    std::size_t at = 0;
    for (const Vec2 v : m) {
      while (at < room.size() && !(room[at] == v)) ++at;
      EXPECT_LT(at, room.size()) << "an output vertex not in the input, in order";
    }
    for (const Vec2 corner : c) {
      double nearest = 1e9;
      for (const Vec2 v : m) nearest = std::min(nearest, norm(v - corner));
      EXPECT_LT(nearest, 1e-12) << "a room corner went";
    }
  }
}

}  // namespace
}  // namespace sectornav
