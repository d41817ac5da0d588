"""The navigator unchanged on the ARCOS backend: `sectornav run --backend
arcos` against `sectornav serve-arcos` over TCP, in real time, reaches the
goal of a short trip and writes a video of the belief (no truth on hardware)."""
import json
import signal
import subprocess
import sys
import tempfile

exe, scenario = sys.argv[1], sys.argv[2]
server = subprocess.Popen([exe, "serve-arcos", scenario, "--tcp", "127.0.0.1:0"],
                          stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
line = server.stdout.readline().strip()
assert line.startswith("listening on 127.0.0.1:"), line
endpoint = "tcp:" + line.split()[-1]
out = tempfile.mktemp(suffix=".json")
try:
    r = subprocess.run([exe, "run", scenario, "--backend", "arcos", "--connect", endpoint, "--json", out],
                       capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, (r.returncode, r.stdout, r.stderr)
    assert "reached: goal reached" in r.stdout, r.stdout
    rec = json.load(open(out))
    assert rec["reached"] and rec["final_true"] is None, "hardware has no true pose"
    assert rec["collisions_known"] is None
    assert rec["localizations"]["precise"] >= 1
    assert all(t["true"] is None for t in rec["trail"])
finally:
    server.send_signal(signal.SIGTERM)
    assert server.wait(timeout=5) == 0
print("run over ARCOS ok")
