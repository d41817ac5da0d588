"""Parameter studies (batch --set): every combination of the values is its
own group, in task order; each run is the run of a scenario file written
with those values by hand (records equal but for the wall time, the file and
the task); records, summary.csv and aggregate.csv carry the values; shards
merge into the study at once; study.json says how the study was made; the
report has the values' column and plot; a bad key or value is the loader's
message naming the --set, exit 2, before any run starts; shards and
studies of another version are neither merged nor resumed.
Usage: check_batch_set.py SECTORNAV SCENARIO WORKDIR"""
import csv
import json
import os
import re
import shutil
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from batch_records import records  # noqa: E402

exe, scenario, work = sys.argv[1:4]
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
d = lambda name: os.path.join(work, name)


def run(*args, code=0):
    r = subprocess.run([exe, *args], capture_output=True, text=True)
    assert r.returncode == code, (args, r.returncode, r.stdout, r.stderr)
    return r


frictions, incidences = ["0.3", "0.8"], ["10", "20"]
sets = ["--set", "slip.friction=" + ",".join(frictions),
        "--set", "sonar.max_incidence=" + ",".join(incidences)]
run("batch", scenario, "--seeds", "2", *sets, "--jobs", "2", "--out", d("study"))
recs = records(d("study/runs.jsonl"))
combos = [(f, i) for f in frictions for i in incidences]  # the first --set varies slowest
assert len(recs) == 8, len(recs)
for n, r in enumerate(recs):
    f, i = combos[n // 2]
    assert r["task"] == n and r["seed"] == 1 + n % 2, r
    assert r["set"] == {"slip.friction": float(f), "sonar.max_incidence": float(i)}, r["set"]

# Each group is the scenario file with its values written in by hand.
text = open(scenario).read()
assert not re.search(r"^slip:", text, re.M) and re.search(r"^  max_incidence: 15$", text, re.M)
for n, (f, i) in enumerate(combos):
    edited = d("edited_%d.yaml" % n)
    open(edited, "w").write(re.sub(r"^  max_incidence: 15$", "  max_incidence: " + i, text,
                                   flags=re.M) + "slip:\n  friction: %s\n" % f)
    run("batch", edited, "--seeds", "2", "--out", d("edited_%d" % n))
    by_hand = records(d("edited_%d/runs.jsonl" % n))
    strip = lambda r: {k: v for k, v in r.items() if k not in ("file", "task", "set", "video")}
    assert [strip(r) for r in recs[2 * n:2 * n + 2]] == [strip(r) for r in by_hand], (f, i)
# The values change the runs: not every group is the same.
assert len({json.dumps({k: v for k, v in r.items() if k not in ("set", "task")}, sort_keys=True)
            for r in recs}) > 2

rows = list(csv.DictReader(open(d("study/summary.csv"))))
assert [(row["slip.friction"], row["sonar.max_incidence"]) for row in rows] == \
    [(f, i) for f, i in combos for _ in range(2)], rows[0]
agg = list(csv.DictReader(open(d("study/aggregate.csv"))))
assert [(row["slip.friction"], row["sonar.max_incidence"], row["runs"]) for row in agg] == \
    [(f, i, "2") for f, i in combos], agg
for row, (f, i) in zip(agg, combos):
    group = [r for r in recs if r["set"] == {"slip.friction": float(f), "sonar.max_incidence": float(i)}]
    assert int(row["reached"]) == sum(r["reached"] for r in group), (row, group)

study = json.load(open(d("study/study.json")))
assert study["set"] == ["slip.friction=0.3,0.8", "sonar.max_incidence=10,20"], study
assert study["command"][1:3] == ["batch", scenario] and "--set" in study["command"], study
version = run("--version").stdout.strip()
assert version == "sectornav " + study["version"] and re.match(r"sectornav \d+\.\d+\.\d+ \(", version), version

# Shards of a parameter study merge into it.
for k in (1, 2, 3):
    run("batch", scenario, "--seeds", "2", *sets, "--shard", "%d/3" % k, "--out", d("s%d" % k))
run("merge", d("s1"), d("s2"), d("s3"), "--out", d("merged"))
assert records(d("merged/runs.jsonl")) == recs
assert open(d("merged/aggregate.csv")).read() == open(d("study/aggregate.csv")).read()
# A lost run is named with its values.
lines = open(d("s2/runs.jsonl")).read().splitlines(True)
open(d("s2/runs.jsonl"), "w").write("".join(lines[:-1]))
r = run("merge", d("s1"), d("s2"), d("s3"), "--out", d("x"), code=2)
lost = json.loads(lines[-1])
assert "task %d: %s slip.friction=0.8 sonar.max_incidence=20 seed %d" % (
    lost["task"], scenario, lost["seed"]) in r.stderr, r.stderr

# Another version's shard or study is not mixed with this one's.
shutil.copytree(d("s3"), d("old"))
old = json.load(open(d("old/study.json")))
old["version"] = "0.0.1 (0123456789ab)"
json.dump(old, open(d("old/study.json"), "w"))
r = run("merge", d("s1"), d("s2"), d("old"), "--out", d("x"), code=2)
assert "shards made by different versions" in r.stderr and "0.0.1 (0123456789ab)" in r.stderr, r.stderr
r = run("batch", "--resume", d("old"), code=2)
assert "was made by sectornav 0.0.1 (0123456789ab), this is " + study["version"] in r.stderr, r.stderr

# The report: the values' column, the plot, how the study was made.
run("report", d("study"), "--out", d("report.html"))
html = open(d("report.html")).read()
assert "values (--set)" in html and "slip.friction=0.8 sonar.max_incidence=20" in html
assert "Success against the values" in html and "How the study was made" in html
assert study["version"] in html

# Bad keys and values: the loader's message, exit 2, nothing run.
for given, words in [("slip.fricton=0.3", "--set slip.fricton=0.3: unknown key 'fricton' in slip"),
                     ("sonar.max_incidence=15,95",
                      "--set sonar.max_incidence=95: sonar.max_incidence must lie strictly between 0 and 90"),
                     ("slip.friction=0.3,abc", "--set slip.friction=abc: slip.friction must be a number"),
                     ("sonar.max_range.x=1", "--set sonar.max_range.x=1: sonar.max_range is a value"),
                     ("slip.friction", "--set must be KEY=V1,V2,..."),
                     ("slip.friction=0.3,", "an empty value")]:
    r = run("batch", scenario, "--seeds", "2", "--set", given, "--out", d("never"), code=2)
    assert words in r.stderr, (given, r.stderr)
    if "=" in given and not given.endswith(","):
        assert r.stderr.startswith(scenario + ": --set "), r.stderr
    assert not os.path.exists(d("never")), given
r = run("batch", scenario, "--set", "slip.friction=0.3", "--set", "slip.friction=0.4", "--out",
        d("never"), code=2)
assert "--set slip.friction is given twice" in r.stderr, r.stderr
print("batch --set: 8 runs in 4 groups, each the hand-edited scenario; merged, reported, refused")
