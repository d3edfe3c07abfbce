"""Issue 16 item 4 through `h2vtol simulate --fail-rotor`: the nominal aircraft of
studies/motor_failure.toml with one motor failing.
- rotor 2 (a rear tilt rotor: a motor-out hover trim exists) 2.5 s into the hover hold: the tilt
  is aborted, the emergency landing is flown from the hover (tilt 0) and touches down at the
  motor-out descent rate (transition.descent_rate_m_s, 1 m/s: no final slow-down) within the
  limits: outcome landed, exit 0; the history file holds the emergency landing (its rows run on
  past the forward flight's end, down to the ground) and the failure attributes;
- rotor 1 (the front rotor: no hover trim) in the same place: lost, exit 4, no emergency landing;
- rotor 4 failing 3 s after the back flight's start with transition.phase = "back": the failure
  is in the back-transition (the 2 s cruise hold, then the tilt);
- bad flags: exit 2 naming the flag and its range, no file written.
Usage: /usr/bin/python3 simulate_failure.py H2VTOL SOURCE_DIR SCRATCH_DIR"""
import json
import os
import re
import shutil
import subprocess
import sys

import h5py

exe, src, scratch = sys.argv[1], sys.argv[2], sys.argv[3]
shutil.rmtree(scratch, ignore_errors=True)
os.makedirs(scratch)
# The study's nominal flight: every distribution replaced by its nominal.
text = open(os.path.join(src, "studies", "motor_failure.toml")).read()
text = re.sub(r"\{[^{}]*dist\s*=[^{}]*nominal\s*=\s*([-0-9.eE+]+)[^{}]*\}", r"\1", text)
study = os.path.join(scratch, "nominal.toml")
open(study, "w").write(text)


def run(*args):
    return subprocess.run([exe, "simulate", study, *args], capture_output=True, text=True)


out = os.path.join(scratch, "rotor2.h5")
p = run("--fail-rotor", "2", "--fail-time", "2.5", "--json", "--out", out, "--every", "50")
assert p.returncode == 0, (p.returncode, p.stdout, p.stderr)
j = json.loads(p.stdout)
assert j["outcome"] == "landed", j
assert j["failure"]["rotor"] == 2 and j["failure"]["happened"] and j["failure"]["phase"] == "hover", j
assert abs(j["failure"]["time_s"] - 2.5) < 0.01 and j["failure"]["hover_trim"] is True, j
e = j["emergency_landing"]
assert e["touched_down"] and e["reached_hover"], e
assert abs(e["touchdown_sink_rate_m_s"] - 1.0) < 0.05, e  # descent_rate_m_s, no slow-down
assert e["touchdown_ground_speed_m_s"] < 1.5, e
assert j["forward"]["status"] == "not_reached", j  # the aborted tilt
with h5py.File(out, "r") as f:
    a = f.attrs
    assert a["failure_outcome"] in ("landed", b"landed"), dict(a)
    assert a["failure_rotor"] == 2 and a["emergency_landing"] == 1 and a["failure_hover_trim"] == 1
    t = f["time_s"][:]
    h = -f["state/z_N"][:]
    start = a["emergency_start_s"]
    assert t[-1] > start + 20.0, (t[-1], start)  # 30 m at 1 m/s after the hover
    assert h[-1] < 0.1, h[-1]                   # down to the ground

p = run("--fail-rotor", "1", "--fail-time", "2.5", "--json")
assert p.returncode == 4, (p.returncode, p.stderr)
j = json.loads(p.stdout)
assert j["outcome"] == "lost" and j["failure"]["hover_trim"] is False, j
assert "emergency_landing" not in j, j

p = run("--fail-rotor", "4", "--fail-time", "3", "--set", 'transition.phase="back"', "--json")
assert p.returncode in (0, 4), (p.returncode, p.stderr)
j = json.loads(p.stdout)
assert j["failure"]["phase"] == "back_transition", j
assert j["landing"]["touched_down"], j

for args, word in ((["--fail-rotor", "6"], "--fail-rotor"),
                   (["--fail-rotor", "2", "--fail-time", "-1"], "--fail-time"),
                   (["--fail-rotor", "2", "--fail-time", "nan"], "--fail-time"),
                   (["--fail-rotor", "2", "--detection-delay", "11"], "--detection-delay"),
                   (["--fail-rotor", "2", "--fail-from", "back"], "--fail-from"),
                   (["--fail-rotor", "2", "--fail-from", "sideways"], "--fail-from")):
    bad = os.path.join(scratch, "bad.h5")
    p = run(*args, "--out", bad)
    assert p.returncode == 2, (args, p.returncode, p.stderr)
    assert word in p.stderr, (args, p.stderr)
    assert not os.path.exists(bad) and not os.path.exists(bad + ".partial"), args
print("simulate_failure: ok")
