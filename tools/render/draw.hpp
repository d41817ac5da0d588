#pragma once
// Pictures of a map through the Canvas interface, in the tools' one style
// (style.hpp): the sectors PNG and the plan PNG, and the map layers that the
// run frames share with them.

#include <vector>

#include "render/style.hpp"
#include "scenario/scenario.hpp"
#include "sectornav/core/canvas.hpp"
#include "sectornav/nav/roadmap.hpp"
#include "sectornav/sectors/sector_map.hpp"

namespace sectornav::tools {

/// The map: its obstacles filled, its walls; with `unknown`, the world's
/// objects that the map lacks (the simulator's, never the navigator's).
void draw_map(Canvas& c, const Scenario& sc, bool unknown);

/// Sectors filled by visibility number on the fixed scale (`tint`: mixed
/// with white, for pictures drawn over).
void draw_sectors(Canvas& c, const sectors::SectorMap& sm, bool tint);

/// A round scale bar at screen position (x, y) in the scenario's unit;
/// returns the y below it.
double draw_scale_bar(Canvas& c, const Scenario& sc, double x_px, double y_px,
                      const style::Layout& l);

/// The sectors PNG: sectors by visibility number, the map, wall and corner
/// ids beside their features on a halo, start and goal, a title and a
/// complete legend (every entry drawn in the picture) with the scale bar.
/// Returns the legend's entries.
std::vector<style::LegendEntry> draw_sector_scene(Canvas& c, const Scenario& sc,
                                                  const sectors::SectorMap& sm,
                                                  bool feature_ids = true);

/// The plan PNG: sectors faintly, the roadmap's edges faint, its nodes
/// coloured by visibility number, blocked spots, the path on top, start and
/// goal on top of it, a title and a complete legend. Returns the legend's
/// entries.
std::vector<style::LegendEntry> draw_plan_scene(Canvas& c, const Scenario& sc,
                                                const sectors::SectorMap& sm,
                                                const nav::Roadmap& rm, const nav::Path* path);

/// The legend column's left edge for a picture drawn with `legend_px`
/// pixels on the right.
inline double legend_x(const Canvas& c, double legend_px) {
  return c.width_px() - legend_px + 12;
}

}  // namespace sectornav::tools
