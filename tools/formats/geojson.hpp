#pragma once
// GeoJSON export of features, visibility regions and sectors (metres).

#include <nlohmann/json.hpp>

#include "sectornav/sectors/sector_map.hpp"

namespace sectornav::tools {

/// A FeatureCollection: one Feature per wall (LineString), corner (Point),
/// visibility region (Polygon or MultiPolygon) and sector (Polygon with holes).
nlohmann::json sectors_geojson(const sectors::SectorMap& sm);

}  // namespace sectornav::tools
