"""Checks a `sectornav run --json` record: its schema and its consistency
(the summary agrees with the iterations and the trail)."""
import json
import math
import sys

r = json.load(open(sys.argv[1]))
for key in ("scenario", "seed", "strategy", "reached", "reason", "goal", "final_belief",
            "final_true", "final_true_error_m", "path_length_m", "localizations", "sim_time_s",
            "roadmap", "iterations", "trail", "blocked", "collisions_known", "wall_time_s"):
    assert key in r, key
assert r["reached"] is True and r["reason"] == "goal reached", r["reason"]
its = r["iterations"]
assert its, "no iterations"
kinds = {"precise": 0, "relaxed": 0, "failed": 0}
for i, it in enumerate(its):
    assert it["index"] == i
    assert it["t_end_s"] >= it["t_start_s"]
    assert len(it["belief_after"]["cov"]) == 9
    assert it["subgoal"]["reason"] in ("goal", "precise", "relaxed", "ellipse-limit", "interval")
    if it["scanned"]:
        kinds[it["localization"]["kind"]] += 1
        assert len(it["readings"]) > 100
        for rd in it["readings"]:
            assert rd["source"]["kind"] in ("wall", "corner", "unknown_obstacle", "ghost", "none")
# One localization per scanning iteration at least (a rescan adds a failed one).
loc = r["localizations"]
assert loc["precise"] == kinds["precise"] and loc["relaxed"] == kinds["relaxed"], (loc, kinds)
# The final error is the distance from the final true pose to the goal.
ft, g = r["final_true"], r["goal"]
assert abs(math.hypot(ft[0] - g[0], ft[1] - g[1]) - r["final_true_error_m"]) < 1e-12
assert r["final_true_error_m"] < 3 * 0.0254
# The trail is in time order and ends where the run ended.
ts = [t["t_s"] for t in r["trail"]]
assert ts == sorted(ts) and ts[-1] <= r["sim_time_s"] + 1e-9
assert r["collisions_known"] == 0
print("run record ok:", len(its), "iterations,", len(r["trail"]), "trail points")
