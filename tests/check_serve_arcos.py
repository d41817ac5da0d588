"""`sectornav serve-arcos` end to end: the simulator served over TCP and over a
pseudo-terminal, driven by `sectornav scan` and `drive` with --backend arcos;
SIGTERM stops the server cleanly."""
import json
import signal
import subprocess
import sys
import tempfile
import time

exe, scenario = sys.argv[1], sys.argv[2]


def start(args):
    p = subprocess.Popen([exe, "serve-arcos", scenario] + args, stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, text=True)
    line = p.stdout.readline().strip()
    assert line, "serve-arcos printed nothing: " + p.stderr.read()
    return p, line


def stop(p):
    p.send_signal(signal.SIGTERM)
    code = p.wait(timeout=5)
    assert code == 0, "serve-arcos exited with %d" % code


def run(args):
    r = subprocess.run([exe] + args, capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, "%s: exit %d\n%s%s" % (args, r.returncode, r.stdout, r.stderr)
    return r


out = tempfile.mktemp(suffix=".json")

# TCP on a free port.
server, line = start(["--tcp", "127.0.0.1:0"])
assert line.startswith("listening on 127.0.0.1:"), line
endpoint = "tcp:" + line.split()[-1]
run(["scan", scenario, "--backend", "arcos", "--connect", endpoint, "--steps", "6", "--json", out])
doc = json.load(open(out))
assert len(doc["readings"]) >= 6 * 8, len(doc["readings"])
assert all(r["source"] is None for r in doc["readings"]), "hardware readings carry no truth"
assert any(r["range"] is not None for r in doc["readings"]), "no echo at all"
r = run(["drive", scenario, "--backend", "arcos", "--connect", endpoint, "--square", "19",
         "--direction", "ccw"])
assert "ccw: odometry ends at" in r.stdout, r.stdout
stop(server)

# A pseudo-terminal, as a serial line.
server, path = start(["--pty"])
assert path.startswith("/dev/pts/"), path
run(["scan", scenario, "--backend", "arcos", "--connect", "serial:" + path, "--steps", "4"])
stop(server)
print("ok")
