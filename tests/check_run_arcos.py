"""The navigator unchanged on the ARCOS backend: `sectornav run --backend
arcos` against `sectornav serve-arcos` over TCP with a real robot's timing
(100 ms SIPs, commands acting 100 +- 50 ms after they arrive, 3 % of the
packets lost each way), in real time. serve-arcos is a simulator: the client
asks for SIMSTAT, so the record carries the true pose, and --place-robot puts
the robot at the start first. The run reaches the goal within 3 in of the
truth, and the same server then serves a second client (a scan)."""
import json
import os
import signal
import subprocess
import sys
import tempfile

exe, scenario = sys.argv[1], sys.argv[2]
server = subprocess.Popen([exe, "serve-arcos", scenario, "--tcp", "127.0.0.1:0",
                           "--sip-ms", "100", "--latency-ms", "100", "--jitter-ms", "50",
                           "--drop", "0.03"],
                          stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
line = server.stdout.readline().strip()
assert line.startswith("listening on 127.0.0.1:"), line
endpoint = "tcp:" + line.split()[-1]
out = tempfile.mktemp(suffix=".json")
video = tempfile.mktemp(suffix=".mp4")
try:
    r = subprocess.run([exe, "run", scenario, "--backend", "arcos", "--connect", endpoint,
                        "--place-robot", "--json", out, "--video", video],
                       capture_output=True, text=True, timeout=400)
    assert r.returncode == 0, (r.returncode, r.stdout, r.stderr)
    assert "reached: goal reached" in r.stdout, r.stdout
    assert "is a simulator" in r.stderr, r.stderr
    assert "scan: stop" in r.stderr, r.stderr  # progress lines while scanning
    rec = json.load(open(out))
    assert rec["reached"], rec
    assert rec["final_true"] is not None, "SIMSTAT gives the true pose"
    err = rec["final_true_error_m"]
    assert err <= 0.0762, f"true final error {err:.4f} m > 3 in"
    assert rec["localizations"]["precise"] + rec["localizations"]["relaxed"] >= 2, rec["localizations"]
    assert any(t["true"] is not None for t in rec["trail"])
    assert os.path.getsize(video) > 10000, "a video of the run"
    # The same server serves the next client.
    s = subprocess.run([exe, "scan", scenario, "--backend", "arcos", "--connect", endpoint,
                        "--steps", "12"], capture_output=True, text=True, timeout=120)
    assert s.returncode == 0, (s.returncode, s.stdout, s.stderr)
    assert "readings" in s.stdout
finally:
    server.send_signal(signal.SIGTERM)
    assert server.wait(timeout=5) == 0
print(f"run over ARCOS ok: true final error {err * 1000:.1f} mm")
