"""`batch --slurm` and `batch --parallel` write job scripts that run the
study as shards: the Slurm script's directives come from the options and its
shard arithmetic maps array task K to --shard K/M; run as the array tasks
would (SLURM_ARRAY_TASK_ID=1..M, here one after the other) and merged, the
shards give the study run at once. The GNU parallel list the same (through
`parallel` where installed). Where `sbatch` exists the script is also
submitted to the cluster; otherwise that part is skipped, saying so.
Usage: check_job_scripts.py SECTORNAV SCENARIO WORKDIR"""
import json
import os
import shutil
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from batch_records import records  # noqa: E402

exe, scenario, work = sys.argv[1], os.path.abspath(sys.argv[2]), sys.argv[3]
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
study = ["--seeds", "3", "--strategies", "sectors,dead-reckoning"]
d = lambda *p: os.path.join(work, *p)


def run(*args, code=0, env=None):
    r = subprocess.run(list(args), capture_output=True, text=True, env=env)
    assert r.returncode == code, (args, r.returncode, r.stdout, r.stderr)
    return r




run(exe, "batch", scenario, *study, "--out", d("once"))
once = records(d("once", "runs.jsonl"))

# Slurm: the directives and the shard arithmetic.
run(exe, "batch", scenario, *study, "--slurm", "--shards", "3", "--time", "00:20:00", "--mem", "1G",
    "--cpus-per-task", "1", "--out", d("slurm"))
script = open(d("slurm", "batch.sbatch")).read()
for directive in ("#SBATCH --array=1-3\n", "#SBATCH --time=00:20:00\n", "#SBATCH --mem=1G\n",
                  "#SBATCH --cpus-per-task=1\n"):
    assert directive in script, (directive, script)
assert '--shard "$((K))/3"' in script and "shard-" in script, script
# Not as an array task: refused.
env = {k: v for k, v in os.environ.items() if not k.startswith("SLURM_")}
run("bash", d("slurm", "batch.sbatch"), code=1, env=env)
for k in (1, 2, 3):
    run("bash", d("slurm", "batch.sbatch"), env=dict(env, SLURM_ARRAY_TASK_ID=str(k), SLURM_CPUS_PER_TASK="1"))
shards = sorted(d("slurm", n) for n in os.listdir(d("slurm")) if n.startswith("shard-"))
assert len(shards) == 3, shards
run(exe, "merge", *shards, "--out", d("slurm", "study"))
assert records(d("slurm", "study", "runs.jsonl")) == once

# GNU parallel: one line per shard.
run(exe, "batch", scenario, *study, "--parallel", "--shards", "2", "--cpus-per-task", "1",
    "--out", d("par"))
lines = open(d("par", "batch.parallel")).read().splitlines()
assert len(lines) == 2 and "--shard 1/2" in lines[0] and "--shard 2/2" in lines[1], lines
if shutil.which("parallel"):
    with open(d("par", "batch.parallel")) as f:
        r = subprocess.run(["parallel"], stdin=f, capture_output=True, text=True)
    assert r.returncode == 0, (r.returncode, r.stderr)
else:
    print("GNU parallel not installed: the two lines run one after the other")
    for line in lines:
        run("bash", "-c", line)
run(exe, "merge", d("par", "shard-1"), d("par", "shard-2"), "--out", d("par", "study"))
assert records(d("par", "study", "runs.jsonl")) == once

# Bad options: exit 2, before anything is written.
r = run(exe, "batch", scenario, *study, "--slurm", "--shards", "3", "--time", "soon", "--out", d("bad"), code=2)
assert "--time" in r.stderr, r.stderr
r = run(exe, "batch", scenario, *study, "--slurm", "--out", d("bad"), code=2)
assert "--shards" in r.stderr, r.stderr

def slurm_cluster():
    """Why the cluster cannot take the array ("" when it can): sbatch must
    exist, the controller must answer, and a node must be up."""
    if not shutil.which("sbatch"):
        return "sbatch not found (no Slurm here)"
    try:
        r = subprocess.run(["sinfo", "-h", "-o", "%T"], capture_output=True, text=True, timeout=30)
    except (OSError, subprocess.TimeoutExpired) as e:
        return "sinfo did not answer (%s)" % e
    if r.returncode != 0:
        return "the Slurm controller does not answer (%s)" % r.stderr.strip()
    usable = ("idle", "mixed", "allocated", "completing")
    if not any(s.strip().rstrip("*~#").startswith(usable) for s in r.stdout.split()):
        return "no Slurm node is up (sinfo: %s)" % " ".join(r.stdout.split())
    return ""


why_not = slurm_cluster()
if not why_not:
    run(exe, "batch", scenario, *study, "--slurm", "--submit", "--shards", "2", "--cpus-per-task", "1",
        "--time", "00:10:00", "--out", d("cluster"))
    deadline = time.time() + 600
    while time.time() < deadline:
        done = [n for n in ("shard-1", "shard-2") if os.path.exists(d("cluster", n, "aggregate.csv"))]
        if len(done) == 2:
            break
        time.sleep(2)
    assert len(done) == 2, ("the array tasks did not finish in 10 min", os.listdir(d("cluster")))
    run(exe, "merge", d("cluster", "shard-1"), d("cluster", "shard-2"), "--out", d("cluster", "study"))
    assert records(d("cluster", "study", "runs.jsonl")) == once
    print("submitted to Slurm: 2 array tasks, merged = the study at once")
else:
    print(why_not + ": the end-to-end cluster test is skipped")
    if shutil.which("sbatch"):
        # The submission fails: an I/O error (exit 3) that says so; the script stays.
        r = run(exe, "batch", scenario, *study, "--slurm", "--submit", "--shards", "2",
                "--out", d("cluster"), code=3)
        assert "not submitted" in r.stderr and "sbatch exited with status" in r.stderr, r.stderr
        assert os.path.exists(d("cluster", "batch.sbatch"))
print("job scripts: directives and shard arithmetic checked; shards merged = the study at once")
