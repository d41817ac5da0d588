"""Checks a `sectornav scan --json` file against the documented schema and
its feature ids against the `sectornav sectors --geojson` of the same map."""
import json
import math
import sys

scan = json.load(open(sys.argv[1]))
geo = json.load(open(sys.argv[2]))
kind_of = {f["properties"]["id"]: f["properties"]["kind"] for f in geo["features"]
           if f["properties"]["kind"] in ("wall", "corner")}
assert len(scan["pose"]) == 3 and all(isinstance(v, float) for v in scan["pose"])
readings = scan["readings"]
assert readings, "no readings"
kinds = {}
for r in readings:
    assert set(r) == {"sonar", "bearing", "range", "source"}, r
    assert isinstance(r["sonar"], int) and 0 <= r["sonar"] < 8
    assert -math.pi <= r["bearing"] <= math.pi
    s = r["source"]
    assert set(s) == {"kind", "id"}
    assert s["kind"] in ("wall", "corner", "unknown_obstacle", "ghost", "none"), s
    kinds[s["kind"]] = kinds.get(s["kind"], 0) + 1
    if s["kind"] in ("wall", "corner"):
        assert kind_of.get(s["id"]) == s["kind"], "id %s is not a %s" % (s["id"], s["kind"])
    else:
        assert s["id"] is None
    if s["kind"] == "none":
        assert r["range"] is None
    else:
        assert isinstance(r["range"], float) and r["range"] > 0
assert kinds.get("wall", 0) > 0 and kinds.get("corner", 0) > 0, kinds
print("ok", len(readings), kinds)
