"""What the batch test scripts compare: a study's records without the wall
times (the one field that differs between two runs of the same task)."""
import json


def records(path):
    out = []
    for line in open(path):
        r = json.loads(line)
        r.pop("wall_time_s")
        out.append(r)
    return out
