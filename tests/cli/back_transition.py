"""Issue 16 item 3 through the CLI: transition.phase validation (exit 2 naming the field and its
choices), `h2vtol simulate` of studies/back_transition.toml (JSON: hover and a touchdown within
the limits), and `h2vtol run` of it writing the landing outputs and margins.
Usage: /usr/bin/python3 back_transition.py H2VTOL SOURCE_DIR SCRATCH_DIR"""
import json
import os
import shutil
import subprocess
import sys

import h5py

exe, src, scratch = sys.argv[1], sys.argv[2], sys.argv[3]
study = os.path.join(src, "studies", "back_transition.toml")
shutil.rmtree(scratch, ignore_errors=True)
os.makedirs(scratch)


def run(*args):
    return subprocess.run([exe, *args], capture_output=True, text=True)


# A bad phase: InputError (exit 2), naming the field and the allowed values; nothing written.
out = os.path.join(scratch, "bad.h5")
p = run("run", study, "--samples", "4", "--set", "transition.phase=sideways", "--out", out)
assert p.returncode == 2, (p.returncode, p.stderr)
for word in ("transition.phase", "forward", "back", "both"):
    assert word in p.stderr, (word, p.stderr)
assert not os.path.exists(out) and not os.path.exists(out + ".partial")

# The nominal flight: hover within max_time_to_hover_s (20 s), a touchdown at the commanded
# final descent rate 0.5 m/s (below the 7 ft/s = 2.1336 m/s limit), success (exit 0).
p = run("simulate", study, "--json")
assert p.returncode == 0, (p.returncode, p.stdout, p.stderr)
j = json.loads(p.stdout)
assert j["phase"] == "back" and j["success"] is True, j
landing = j["landing"]
assert landing["reached_hover"] and landing["touched_down"], landing
assert 8.0 <= landing["time_to_hover_s"] <= 20.0, landing
assert abs(landing["touchdown_sink_rate_m_s"] - 0.5) < 1e-2, landing
assert landing["touchdown_ground_speed_m_s"] < 1.5, landing

# A short run: the landing outputs and margins are in the file, the bit names list bits 22-25.
out = os.path.join(scratch, "back.h5")
p = run("run", study, "--samples", "6", "--threads", "2", "--out", out)
assert p.returncode in (0, 1), (p.returncode, p.stderr)
with h5py.File(out, "r") as f:
    for name in ("time_to_hover_s", "touchdown_sink_rate_m_s", "touchdown_ground_speed_m_s",
                 "landing_altitude_loss_m", "landing_energy_Wh", "landing_max_pitch_deg",
                 "landing_max_bank_deg", "landing_max_track_deviation_m", "margin_landing_hover_time",
                 "margin_landing_touchdown_sink_rate", "margin_landing_touchdown_ground_speed"):
        assert name in f["outputs"], name
    names = [n.decode() if isinstance(n, bytes) else n for n in f["failure_modes"].attrs["bit_names"]]
    assert names[22:26] == ["transition_hover_not_reached", "transition_no_touchdown",
                            "transition_touchdown_sink_rate", "transition_touchdown_ground_speed"], names
    # Each column holds its own quantity (a merge once wrote the margins over the outputs):
    # the time to hover is at least the tilt-back's duration (8 s) in every flown sample, and it
    # is not the hover-time margin (a relative margin, below 1).
    hover = f["outputs/time_to_hover_s"][:]
    margin = f["outputs/margin_landing_hover_time"][:]
    flown = [k for k, st in enumerate(f["status"][:]) if st in (0, 1)]
    assert flown and all(hover[k] >= 8.0 and hover[k] != margin[k] for k in flown), (hover, margin)
    sink = f["outputs/touchdown_sink_rate_m_s"][:]
    status = f["status"][:]
    # Every sample that flew and touched down did so at a positive sink rate.
    assert all(s > 0 for s, st in zip(sink, status) if st in (0, 1) and s != 0.0), sink
print("back_transition: ok")
