"""`eval-localize --independent-trials`: trials FIRST.. of a run that starts
at --first-trial FIRST are, row for row, those of a run from trial 0 (each
trial's result depends on it alone)."""
import csv
import sys

full_csv, part_csv, first, count = sys.argv[1], sys.argv[2], int(sys.argv[3]), int(sys.argv[4])
full = {(r["trial"], r["method"]): r for r in csv.DictReader(open(full_csv))}
part = list(csv.DictReader(open(part_csv)))
methods = sorted({r["method"] for r in part})
assert sorted(int(r["trial"]) for r in part) == sorted(
    t for t in range(first, first + count) for _ in methods), part
for r in part:
    assert full[(r["trial"], r["method"])] == r, (r, full[(r["trial"], r["method"])])
print("ok")
