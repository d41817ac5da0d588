"""An interrupted study loses nothing and counts nothing false: SIGINT to the
batch's main process alone (not its process group) stops its workers too,
exits 130 naming how many runs finished, and leaves records only of runs
that finished; `batch --resume DIR` runs the rest, and the study is then
identical (but for wall times) to the same study run at once. A scenario
changed since is refused; a run that does not reach the goal gives exit 1.
Usage: check_batch_interrupt.py SECTORNAV SCENARIO BLOCKED_SCENARIO WORKDIR"""
import json
import os
import shutil
import signal
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from batch_records import records  # noqa: E402

exe, scenario, blocked, work = sys.argv[1:5]
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
# The study reads its own copy of the scenario, so that the test can change it.
mine = os.path.join(work, "lab.yaml")
shutil.copy(scenario, mine)
study = os.path.join(work, "study")
seeds = 24

p = subprocess.Popen([exe, "batch", mine, "--seeds", str(seeds), "--jobs", "2", "--out", study],
                     stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
runs = os.path.join(study, "runs")
deadline = time.time() + 60
while time.time() < deadline:
    if os.path.isdir(runs) and len([f for f in os.listdir(runs) if f.endswith(".json")]) >= 3:
        break
    time.sleep(0.02)
os.kill(p.pid, signal.SIGINT)  # the main process only
out, err = p.communicate(timeout=60)
assert p.returncode == 130, (p.returncode, out, err)
assert "interrupted after" in err, err
finished = int(err.split("interrupted after ")[1].split(" of ")[0])
assert 3 <= finished < seeds, (finished, err)
# The workers stopped with the main process.
time.sleep(0.5)
left = subprocess.run(["pgrep", "-f", study], capture_output=True, text=True).stdout.split()
assert not left, ("workers still running", left)
lines = open(os.path.join(study, "runs.jsonl")).read().splitlines()
assert len(lines) == finished, (len(lines), finished)
for line in lines:
    r = json.loads(line)
    assert r["reason"] != "interrupted", r
assert len(os.listdir(runs)) == finished, sorted(os.listdir(runs))

# Resume: only the rest runs; then the same as the study at once.
r = subprocess.run([exe, "batch", "--resume", study, "--jobs", "2"], capture_output=True, text=True)
assert r.returncode == 0, (r.returncode, r.stdout, r.stderr)
assert "%d/%d runs done" % (seeds - finished, seeds - finished) in r.stderr, r.stderr
once = os.path.join(work, "once")
r = subprocess.run([exe, "batch", mine, "--seeds", str(seeds), "--jobs", "2", "--out", once],
                   capture_output=True, text=True)
assert r.returncode == 0, (r.returncode, r.stderr)




a, b = records(os.path.join(study, "runs.jsonl")), records(os.path.join(once, "runs.jsonl"))
assert len(a) == seeds and a == b, (len(a), len(b))
assert open(os.path.join(study, "aggregate.csv")).read() == open(os.path.join(once, "aggregate.csv")).read()

# A scenario changed since the study began is refused, naming it.
with open(mine, "a") as f:
    f.write("# changed\n")
r = subprocess.run([exe, "batch", "--resume", study], capture_output=True, text=True)
assert r.returncode == 2 and "changed since the study" in r.stderr and "lab.yaml" in r.stderr, (
    r.returncode, r.stderr)

# A run that does not reach the goal: exit 1, its record kept.
r = subprocess.run([exe, "batch", blocked, "--seeds", "1", "--out", os.path.join(work, "blocked")],
                   capture_output=True, text=True)
assert r.returncode == 1, (r.returncode, r.stderr)
assert len(open(os.path.join(work, "blocked", "runs.jsonl")).read().splitlines()) == 1
print("interrupted after %d of %d runs, resumed, identical to the study at once" % (finished, seeds))
