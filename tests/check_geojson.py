"""Checks a `sectornav sectors --geojson` file against the documented schema."""
import json
import sys

doc = json.load(open(sys.argv[1]))
assert doc["type"] == "FeatureCollection", "not a FeatureCollection"
kinds = {}
ids = set()
for f in doc["features"]:
    p = f["properties"]
    kinds[p["kind"]] = kinds.get(p["kind"], 0) + 1
    g = f["geometry"]
    if p["kind"] == "wall":
        assert g["type"] == "LineString" and len(g["coordinates"]) == 2
        ids.add(p["id"])
    elif p["kind"] == "corner":
        assert g["type"] == "Point"
        ids.add(p["id"])
    elif p["kind"] == "visibility":
        assert g["type"] in ("Polygon", "MultiPolygon")
    elif p["kind"] == "sector":
        assert g["type"] == "Polygon"
        assert p["visibility_number"] == len(p["features"])
        for ring in g["coordinates"]:
            assert ring[0] == ring[-1], "ring not closed"
    else:
        raise AssertionError("unknown kind " + p["kind"])
sector_features = {i for f in doc["features"] if f["properties"]["kind"] == "sector"
                   for i in f["properties"]["features"]}
assert sector_features <= ids, "a sector names a feature that does not exist"
assert len(ids) == kinds["wall"] + kinds["corner"], "wall and corner ids must be distinct"
assert all(k in kinds for k in ("wall", "corner", "visibility", "sector")), kinds
print("ok", kinds)
