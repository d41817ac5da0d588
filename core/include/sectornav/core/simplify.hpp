#pragma once
/// \file
/// Polygon simplification for maps traced from rasters (map import): the
/// Douglas–Peucker algorithm on closed rings, and the recovery of corners
/// that a gap-closing filter rounded off.

#include "sectornav/core/geometry.hpp"

namespace sectornav {

/// Douglas–Peucker on a closed ring: the fewest of its vertices (in order)
/// such that every dropped vertex lies within `tolerance_m` of the kept
/// ring's edge that replaces it. Exactly collinear and repeated vertices are
/// dropped whatever the tolerance. The ring is split at its vertex farthest
/// from the first and at the vertex farthest from that one, which are kept.
Ring simplify_ring(const Ring& ring, double tolerance_m);

/// Straight walls that meet again: wherever a run of at most three edges,
/// each shorter than `max_chamfer_m`, lies between two edges at least
/// `min_wall_m` long whose lines cross at more than 20 degrees, the run is
/// replaced by the crossing point of those lines, provided that point lies
/// within `max_chamfer_m` of the run. Undoes the fillet that a morphological
/// closing cuts into a room's corner.
Ring restore_corners(const Ring& ring, double max_chamfer_m, double min_wall_m);

/// A traced outline as walls: Douglas–Peucker at `tolerance_m`, then every
/// edge at least `min_wall_m` long replaced by the line fitted (total least
/// squares) to the traced points along it, away from its ends by up to
/// `max_chamfer_m` / 2; vertices between two such walls become the crossing
/// of their lines, other vertices next to a wall move onto its line; then
/// restore_corners(). The outline of a rasterized, gap-closed map becomes
/// straight walls meeting at their corners.
Ring vectorize_ring(const Ring& traced, double tolerance_m, double max_chamfer_m,
                    double min_wall_m);

/// Drops vertices where the ring turns by at most `max_turn_rad`, the least
/// deviation first, while every vertex a merged edge replaces lies within
/// `tolerance_m` of it where the turn is a zigzag (next to a turn the other
/// way, or under 3 degrees), within `one_way_tolerance_m` where the outline
/// keeps turning one way (a round pillar drawn as a polygon, a curved wall):
/// the facets of a jagged traced wall become one wall; corners that turn
/// more stay, however short their edges.
Ring merge_shallow_turns(const Ring& ring, double max_turn_rad, double tolerance_m,
                         double one_way_tolerance_m);

/// The ring without the small loops that moving vertices ties into it:
/// where an edge crosses one of the next seven, the vertices between become
/// the crossing point (a flipped short edge, a bow-tie), until none is left.
Ring untangle_ring(const Ring& ring);

/// Every edge of `ring` moved by `d_m` to its right, vertices at the
/// crossings of adjacent moved edges (moved along the normal where the edges
/// are about parallel). For a map ring with free space on its left (the
/// boundary counter-clockwise, an obstacle clockwise) a positive `d_m` grows
/// the free space: a traced outline at cell centres moves back onto its walls.
Ring offset_ring(const Ring& ring, double d_m);

}  // namespace sectornav
