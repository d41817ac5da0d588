#include "formats/geojson.hpp"

#include <algorithm>

namespace sectornav::tools {

namespace {

using nlohmann::json;

// RFC 7946: closed rings, exterior counter-clockwise, holes clockwise.
json ring_json(Ring r, bool outer) {
  if ((signed_area(r) > 0.0) != outer) std::reverse(r.begin(), r.end());
  json a = json::array();
  for (Vec2 p : r) a.push_back({p.x, p.y});
  if (!r.empty()) a.push_back({r.front().x, r.front().y});
  return a;
}

json polygon_coords(const PolygonWithHoles& p) {
  if (p.outer.size() < 3) return json::array();  // a degenerate sliver: empty geometry
  json rings = json::array({ring_json(p.outer, true)});
  for (const Ring& h : p.holes) rings.push_back(ring_json(h, false));
  return rings;
}

json feature(json geometry, json properties) {
  return {{"type", "Feature"},
          {"geometry", std::move(geometry)},
          {"properties", std::move(properties)}};
}

}  // namespace

json sectors_geojson(const sectors::SectorMap& sm) {
  json features = json::array();
  for (const sectors::Feature& f : sm.features()) {
    if (f.kind == sectors::FeatureKind::Wall)
      features.push_back(
          feature({{"type", "LineString"}, {"coordinates", {{f.a.x, f.a.y}, {f.b.x, f.b.y}}}},
                  {{"kind", "wall"}, {"id", f.id}, {"normal", {f.normal.x, f.normal.y}}}));
    else
      features.push_back(feature({{"type", "Point"}, {"coordinates", {f.a.x, f.a.y}}},
                                 {{"kind", "corner"}, {"id", f.id}}));
  }
  for (const sectors::VisibilityRegion& v : sm.visibility()) {
    json geometry;
    if (v.components.size() == 1) {
      geometry = {{"type", "Polygon"}, {"coordinates", polygon_coords(v.components.front())}};
    } else {
      json polys = json::array();
      for (const PolygonWithHoles& p : v.components) polys.push_back(polygon_coords(p));
      geometry = {{"type", "MultiPolygon"}, {"coordinates", polys}};
    }
    features.push_back(feature(
        geometry, {{"kind", "visibility"}, {"feature", v.feature}, {"area_m2", v.area_m2}}));
  }
  for (const sectors::Sector& s : sm.sectors())
    features.push_back(feature({{"type", "Polygon"}, {"coordinates", polygon_coords(s.polygon)}},
                               {{"kind", "sector"},
                                {"id", s.id},
                                {"features", s.features},
                                {"visibility_number", s.visibility_number()},
                                {"area_m2", s.area_m2}}));
  return {{"type", "FeatureCollection"}, {"features", features}};
}

}  // namespace sectornav::tools
