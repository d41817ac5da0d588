"""Runs `sectornav batch` twice on the same tasks, with 1 and 2 workers, and
as two shards; checks that the records agree (all but the wall times), that
summary.csv matches runs.jsonl, and that `sectornav report` writes a
self-contained page. Usage: check_batch.py SECTORNAV SCENARIO WORKDIR"""
import csv
import json
import os
import shutil
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from batch_records import records  # noqa: E402

exe, scenario, work = sys.argv[1], sys.argv[2], sys.argv[3]
shutil.rmtree(work, ignore_errors=True)


def batch(out, *extra):
    r = subprocess.run([exe, "batch", scenario, "--seeds", "3", "--strategies", "sectors,dead-reckoning",
                        "--out", out, *extra], capture_output=True, text=True)
    assert r.returncode == 0, (r.returncode, r.stdout, r.stderr)
    return r




r1 = batch(f"{work}/j1", "--jobs", "1")
batch(f"{work}/j2", "--jobs", "2", "--video-every", "3")
a, b = records(f"{work}/j1/runs.jsonl"), records(f"{work}/j2/runs.jsonl")
assert len(a) == 6, len(a)
for x, y in zip(a, b):
    y.pop("video", None)
    assert x == y, (x, y)
assert "batch: 6/6 runs done" in r1.stderr, r1.stderr  # plain progress lines off a terminal
# Shards: the two halves concatenate to the whole, in task order.
batch(f"{work}/s1", "--shard", "1/2")
batch(f"{work}/s2", "--shard", "2/2")
s = records(f"{work}/s1/runs.jsonl") + records(f"{work}/s2/runs.jsonl")
assert sorted(s, key=lambda r: r["task"]) == a
# summary.csv agrees with the records.
rows = list(csv.DictReader(open(f"{work}/j2/summary.csv")))
assert len(rows) == 6
for row, rec in zip(rows, b):
    assert row["scenario"] == rec["scenario"] and int(row["seed"]) == rec["seed"]
    assert abs(float(row["final_true_error_m"]) - rec["final_true_error_m"]) < 1e-6
assert sum(1 for f in os.listdir(f"{work}/j2/videos") if f.endswith(".mp4")) == 2
# The report: one HTML file with the table, embedded plots and video links.
r = subprocess.run([exe, "report", f"{work}/j2", "--out", f"{work}/report.html"], capture_output=True, text=True)
assert r.returncode == 0, (r.stdout, r.stderr)
html = open(f"{work}/report.html").read()
# Three plots and one trajectory map per group (2 strategies).
assert html.count("data:image/png;base64,") == 3 + 2, "plots not embedded"
assert "dead-reckoning" in html and "sectors" in html and "videos/" in html
# A bad record is located by file and line.
with open(f"{work}/j2/runs.jsonl", "a") as f:
    f.write("{not json\n")
r = subprocess.run([exe, "report", f"{work}/j2", "--out", f"{work}/bad.html"], capture_output=True, text=True)
assert r.returncode == 2 and "runs.jsonl:7:" in r.stderr, (r.returncode, r.stderr)
print("batch ok")
