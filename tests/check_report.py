"""A study with failures, as a researcher reads it: `batch --video-failures`
writes a video of every run that did not succeed and of no other; `report`
writes one HTML page whose sections, tables and embedded PNGs are all there
and well formed; the replay command of a failed run, run as it is printed,
gives that run again (the same true final error and path length).
Usage: check_report.py SECTORNAV WORKDIR (from the source folder)"""
import base64
import html.parser
import json
import os
import shlex
import shutil
import struct
import subprocess
import sys

exe, work = sys.argv[1], sys.argv[2]
shutil.rmtree(work, ignore_errors=True)
study = f"{work}/study"
r = subprocess.run([exe, "batch", "scenarios/paper_lab.yaml", "--seeds", "4", "--strategies",
                    "sectors,dead-reckoning", "--set", "slip.slip_noise=0.05", "--video-failures",
                    "--jobs", "2", "--out", study], capture_output=True, text=True)
assert r.returncode in (0, 1), (r.returncode, r.stdout, r.stderr)
assert "(95% Wilson)" in r.stdout and "median_err_inch" in r.stdout, r.stdout
runs = [json.loads(line) for line in open(f"{study}/runs.jsonl")]
assert len(runs) == 8


def succeeded(rec):
    e = rec.get("final_true_error_m")
    return (rec["reached"] and not rec.get("collisions_known") and (rec.get("collisions_unknown") or 0) <= 1
            and (rec.get("contact_unknown_s") or 0) <= 1.0 and e is not None and e <= 3 * 0.0254)


failed = [rec for rec in runs if not succeeded(rec)]
assert failed, "dead reckoning should fail some runs of the lab"
for rec in runs:
    if succeeded(rec):
        assert "video" not in rec, rec
    else:
        path = f"{study}/{rec['video']}"
        assert os.path.getsize(path) > 10000, path
        assert not rec.get("video_differs"), rec
    assert rec["units"] == "inch" and len(rec["track"]) > 10, rec.keys()

out = f"{work}/report.html"
r = subprocess.run([exe, "report", study, "--out", out], capture_output=True, text=True)
assert r.returncode == 0, (r.stdout, r.stderr)


class Page(html.parser.HTMLParser):
    """Ids, headings, images, table rows and code of the page; checks nesting."""

    def __init__(self):
        super().__init__()
        self.ids, self.headings, self.images, self.codes, self.stack = set(), [], [], [], []
        self.rows = 0
        self.text = ""

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if "id" in a:
            self.ids.add(a["id"])
        if tag == "img":
            self.images.append(a)
        elif tag not in ("meta", "br", "link"):
            self.stack.append(tag)
        if tag == "tr":
            self.rows += 1
        self.text = ""

    def handle_endtag(self, tag):
        assert self.stack and self.stack[-1] == tag, f"</{tag}> closes {self.stack[-1:]}"
        self.stack.pop()
        if tag in ("h2", "h3"):
            self.headings.append(self.text.strip())
        if tag == "code":
            self.codes.append(self.text)

    def handle_data(self, data):
        self.text += data


page = Page()
page.feed(open(out).read())
assert not page.stack, page.stack
for section in ("summary", "figures", "paired", "tracks", "videos", "runs", "provenance"):
    assert section in page.ids, (section, page.ids)
for heading in ("Summary", "Paired comparison of strategies", "Trajectories", "Every run",
                "How the study was made", "Success against the values"):
    assert heading in page.headings, (heading, page.headings)
# Plots (success, values, errors, effort) and one trajectory map per group, each a real PNG.
assert len(page.images) == 4 + 2, len(page.images)
for img in page.images:
    src = img["src"]
    assert src.startswith("data:image/png;base64,"), src[:40]
    png = base64.b64decode(src.split(",", 1)[1])
    assert png[:8] == b"\x89PNG\r\n\x1a\n", img["alt"]
    w, h = struct.unpack(">II", png[16:24])
    assert 300 <= w <= 2000 and 150 <= h <= 1500, (img["alt"], w, h)
    assert img.get("alt"), "an image without alt text"
# The per-run tables: a header and one row per run in each group; summary, paired tables too.
replays = [c for c in page.codes if c.startswith("sectornav run ")]
assert len(replays) == len(runs), len(replays)
assert "only A (wins of A)" in open(out).read()

# A failed run's replay command gives the same run again.
rec = failed[0]
cmd = next(c for c in replays if f"--seed {rec['seed']} " in c and f"--strategy {rec['strategy']}" in c)
argv = shlex.split(cmd)
assert "--set" in argv and "slip.slip_noise=0.05" in argv, argv
argv[0] = exe
video = argv.index("--video")
argv[video + 1] = f"{work}/replay.mp4"
r = subprocess.run(argv + ["--json", f"{work}/replay.json"], capture_output=True, text=True)
assert r.returncode in (0, 1), (argv, r.stderr)
again = json.load(open(f"{work}/replay.json"))
assert again["path_length_m"] == rec["path_length_m"], (again["path_length_m"], rec["path_length_m"])
assert again["final_true_error_m"] == rec["final_true_error_m"], (again["final_true_error_m"], rec)
assert os.path.getsize(f"{work}/replay.mp4") > 10000
print(f"report ok: {len(runs)} runs, {len(failed)} failure videos, replayed seed {rec['seed']} "
      f"({rec['strategy']}) to the same path length {rec['path_length_m']:.4f} m")
