"""`eval-localize --trials-csv` against the same run's summary `--csv`: one
row per trial and method, each trial's truth in a sector of the requested
visibility, and the per-trial kinds and errors add up to the summary."""
import csv
import sys

trials_csv, summary_csv, trials, min_visibility, unit_m = (
    sys.argv[1], sys.argv[2], int(sys.argv[3]), int(sys.argv[4]), float(sys.argv[5]))
rows = list(csv.DictReader(open(trials_csv)))
summary = {r["method"]: r for r in csv.DictReader(open(summary_csv))}
assert set(r["method"] for r in rows) == set(summary), (set(r["method"] for r in rows), summary)
for method, s in summary.items():
    mine = [r for r in rows if r["method"] == method]
    assert len(mine) == trials, (method, len(mine))
    assert sorted(int(r["trial"]) for r in mine) == list(range(trials))
    assert all(int(r["visibility_number"]) >= min_visibility for r in mine)
    for kind in ("precise", "relaxed", "failed"):
        n = sum(r["kind"] == kind for r in mine)
        assert n == int(s[kind]), (method, kind, n, s[kind])
    inside = sum(int(r["inside"]) for r in mine) / trials
    assert abs(inside - float(s["inside_rate"])) < 1e-9, (method, inside, s["inside_rate"])
    errors = sorted(float(r["position_error"]) * unit_m for r in mine)
    median = errors[int(0.5 * (trials - 1) + 0.5)]
    want = float(s["median_position_error_m"])
    assert abs(median - want) <= 1e-4 * max(want, 1e-6), (method, median, want)
    # A precise result of the sector localizer or the EKF names at least two
    # matched features (particle filters and global methods match none).
    for r in mine if method in ("sectors", "ekf") else []:
        if r["kind"] == "precise":
            assert len(r["matched_features"].split()) >= 2, r
# The true pose a trial started from: a tracking trial does not move, nor
# does a global one that decided at its first scan; its sector and
# visibility number are the start's.
for r in rows:
    start = [float(r[k]) for k in ("start_x", "start_y", "start_heading")]
    true = [float(r[k]) for k in ("true_x", "true_y", "true_heading")]
    if not r["method"].startswith("global-") or int(r["scans"]) == 1:
        assert start == true, r
    else:
        assert start != true, r
# The scans a trial took and whether one hypothesis was decided: a tracking
# trial is one scan and decides nothing; a global one takes 1 to 3 (the
# default --scans), the same for every global method (they share the scans
# and moves), and a decided one is precise (GlobalLocalizer::decided asks
# for a precise best hypothesis).
scans_of = {}
for r in rows:
    scans, decided = int(r["scans"]), int(r["decided"])
    if not r["method"].startswith("global-"):
        assert (scans, decided) == (1, 0), r
        continue
    assert 1 <= scans <= 3 and decided in (0, 1), r
    assert scans_of.setdefault(r["trial"], scans) == scans, r
    if decided and r["method"] == "global-sectors":
        assert r["kind"] == "precise", r
print("ok")
