"""A study run as 3 shards and merged is the study run at once (records but
wall times, summary.csv but its wall-time column, aggregate.csv); merge
refuses, naming the folders or the file and line, a missing or repeated
shard, shards of different studies, a torn last line, and says which runs
are missing. Usage: check_merge.py SECTORNAV SCENARIO WORKDIR"""
import csv
import json
import os
import shutil
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from batch_records import records  # noqa: E402

exe, scenario, work = sys.argv[1:4]
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
study = ["--seeds", "4", "--strategies", "sectors,dead-reckoning"]


def run(*args, code=0):
    r = subprocess.run([exe, *args], capture_output=True, text=True)
    assert r.returncode == code, (args, r.returncode, r.stdout, r.stderr)
    return r


d = lambda name: os.path.join(work, name)
run("batch", scenario, *study, "--out", d("once"))
for k in (1, 2, 3):
    run("batch", scenario, *study, "--shard", "%d/3" % k, "--out", d("s%d" % k))
run("merge", d("s3"), d("s1"), d("s2"), "--out", d("merged"))




assert records(d("once/runs.jsonl")) == records(d("merged/runs.jsonl"))
assert open(d("once/aggregate.csv")).read() == open(d("merged/aggregate.csv")).read()
rows = lambda p: [{k: v for k, v in row.items() if k != "wall_time_s"} for row in csv.DictReader(open(p))]
assert rows(d("once/summary.csv")) == rows(d("merged/summary.csv")) and len(rows(d("merged/summary.csv"))) == 8

r = run("merge", d("s1"), d("s2"), "--out", d("x"), code=2)
assert "missing shard(s) 3/3" in r.stderr, r.stderr
r = run("merge", d("s1"), d("s1"), d("s2"), d("s3"), "--out", d("x"), code=2)
assert "repeated" in r.stderr and d("s1") in r.stderr, r.stderr
run("batch", scenario, "--seeds", "5", "--shard", "3/3", "--out", d("other"))
r = run("merge", d("s1"), d("s2"), d("other"), "--out", d("x"), code=2)
assert "different studies" in r.stderr and d("other") in r.stderr, r.stderr
# A shard whose last record was cut off while being written.
shutil.copytree(d("s3"), d("torn"))
text = open(d("torn/runs.jsonl")).read()
open(d("torn/runs.jsonl"), "w").write(text[:-30])
r = run("merge", d("s1"), d("s2"), d("torn"), "--out", d("x"), code=2)
assert "torn/runs.jsonl:2: torn last line" in r.stderr, r.stderr
# A shard that lost a run (a node died): which run, and where.
shutil.copytree(d("s3"), d("short"))
lines = open(d("short/runs.jsonl")).read().splitlines(True)
open(d("short/runs.jsonl"), "w").write("".join(lines[:-1]))
lost = json.loads(lines[-1])
r = run("merge", d("s1"), d("s2"), d("short"), "--out", d("x"), code=2)
assert "1 of 8 runs are missing" in r.stderr and ("task %d:" % lost["task"]) in r.stderr, r.stderr
assert "seed %d" % lost["seed"] in r.stderr and d("short") in r.stderr, r.stderr
# report takes the shard folders of one study as they are, as merge checks them.
r = run("report", d("s1"), d("s2"), d("s3"), "--out", d("report.html"))
assert ": 8 runs" in r.stdout and os.path.getsize(d("report.html")) > 1000, r.stdout
r = run("report", d("s1"), d("s2"), "--out", d("report2.html"), code=2)
assert "missing shard(s) 3/3" in r.stderr, r.stderr
print("3 shards merged = the study at once; 5 refusals named; report over the shards")
