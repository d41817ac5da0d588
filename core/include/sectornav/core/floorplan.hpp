#pragma once
/// \file
/// Generated office floors: a grid of square rooms joined by doorways, for
/// benchmarks and tests that need maps of a chosen size.

#include "sectornav/core/map.hpp"

namespace sectornav {

/// Shape of a generated floor (metres).
struct FloorDef {
  double room_m = 4.0;  ///< Side of one room, wall centre to wall centre.
  double wall_m = 0.1;  ///< Wall thickness.
  double door_m = 0.9;  ///< Width of each doorway (one in the middle of every inner wall).
  bool desks = true;    ///< One desk per room, placed alternately.
};

/// An R x R floor. Inner walls meet at cross-shaped pillars (obstacles); walls
/// joined to the outer wall are notches of the boundary polygon. About 20
/// features per room.
Map generate_floor(int rooms_per_side, const FloorDef& def = {});

}  // namespace sectornav
