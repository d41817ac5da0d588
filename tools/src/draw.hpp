#pragma once
// Scene drawing through the Canvas interface: the map, sectors, features.

#include "sectornav/core/canvas.hpp"
#include "sectornav/core/scenario.hpp"
#include "sectornav/sectors/sector_map.hpp"

namespace sectornav::tools {

/// Colour for a visibility number (0: light grey), on a fixed ramp up to `max`.
Rgb visibility_color(std::size_t k, std::size_t max);

/// Sectors filled by visibility number, the map's walls, feature ids, unknown
/// obstacles, start and goal, a legend and a scale bar.
void draw_sector_scene(Canvas& c, const Scenario& sc, const sectors::SectorMap& sm,
                       bool feature_ids = true);

}  // namespace sectornav::tools
