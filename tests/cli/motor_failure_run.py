#!/usr/bin/python3
"""The motor-failure Monte Carlo (issue 16 item 4) through `h2vtol run`: the failure columns and
the summary of studies/motor_failure.toml are the same at 1 and 2 threads and per sample index
(an 8-sample run is the first 8 rows of a 16-sample run), the cell counts are the columns'
counts and add up to the flown samples, each case's shares and Wilson intervals follow from its
counts, `run --json` carries the file's cases, the transition study without [failure] stores
no failure column, and bad [failure] values are refused with exit 2 naming the field.

  motor_failure_run.py H2VTOL STUDY.toml TRANSITION.toml SCRATCH_DIR
"""
import json
import math
import os
import subprocess
import sys

import h5py
import numpy as np

exe, study, transition, scratch = sys.argv[1:5]
os.makedirs(scratch, exist_ok=True)
COLUMNS = ["failed_rotor", "failure_time_s", "failure_phase", "failure_outcome"]


def run(name, samples, threads, extra=()):
    out = os.path.join(scratch, name + ".h5")
    p = subprocess.run([exe, "run", study, "--samples", str(samples), "--threads", str(threads),
                        "--out", out, "--force", "--json", *extra], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    return out, json.loads(p.stdout)


def wilson(k, n, z=1.959963984540054):
    # Wilson score interval: (p + z^2/2n -+ z sqrt(p(1-p)/n + z^2/4n^2)) / (1 + z^2/n).
    if n == 0:
        return (0.0, 1.0)
    p = k / n
    d = 1 + z * z / n
    c = (p + z * z / (2 * n)) / d
    h = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / d
    return (max(0.0, c - h), min(1.0, c + h))


a_path, a_json = run("a", 16, 1)
b_path, _ = run("b", 16, 2)
c_path, _ = run("c", 8, 2)
with h5py.File(a_path) as a, h5py.File(b_path) as b, h5py.File(c_path) as c:
    for name in a["outputs"]:
        assert np.array_equal(a["outputs"][name][...], b["outputs"][name][...]), name
        assert np.array_equal(a["outputs"][name][:8], c["outputs"][name][...]), name
    assert np.array_equal(a["status"][...], b["status"][...])
    cols = {k: a["outputs"][k][...] for k in COLUMNS}
    status = a["status"][...]
    flown = (status == 0) | (status == 1)
    # Every sample of the study fails a motor (probability 1 over the exposed time).
    assert np.all(cols["failed_rotor"][flown] >= 1) and np.all(cols["failed_rotor"] <= 5)
    assert np.all(cols["failure_phase"][flown] >= 1) and np.all(cols["failure_phase"] <= 3)
    # continued (0) exactly when the flight met every criterion (status 0).
    assert np.array_equal(cols["failure_outcome"][flown] == 0, status[flown] == 0)
    g = a["summary"]["motor_failure"]
    counts = g["cell_counts"][...]
    assert counts.shape == (6 * 6 * 3,)
    expect = np.zeros(6 * 6 * 3, dtype=np.uint64)
    for r, ph, o in zip(cols["failed_rotor"][flown], cols["failure_phase"][flown],
                        cols["failure_outcome"][flown]):
        expect[(int(r) * 6 + int(ph)) * 3 + int(o)] += 1
    assert np.array_equal(counts, expect), (counts, expect)
    assert counts.sum() == flown.sum()
    assert np.array_equal(counts, b["summary"]["motor_failure"]["cell_counts"][...])
    rotor, phase = g["rotor"][...], g["phase"][...]
    fl, co, la, lo = (g[k][...] for k in ("flights", "continued", "landed", "lost"))
    assert np.array_equal(fl, co + la + lo)
    cases = rotor >= 0
    assert fl[cases].sum() == flown.sum()
    assert rotor[-1] == -2 and fl[-1] == flown.sum()  # every flight
    assert rotor[-2] == -1 and fl[-2] == flown.sum()  # every failure (all fail here)
    for i in range(len(rotor)):
        for share, k in (("p_loss", lo[i]), ("p_continued", co[i]), ("p_landed", la[i])):
            assert g[share][i] == k / fl[i], (share, i)
            assert np.allclose(g[share + "_ci95"][i], wilson(int(k), int(fl[i])), atol=1e-9), (share, i)
    js = a_json["motor_failure"]
    assert len(js) == len(rotor)
    for i, e in enumerate(js):
        assert e["rotor"] == rotor[i] and e["flights"] == fl[i] and e["lost"] == lo[i]
        assert e["landed"] == la[i] and e["continued"] == co[i]
        assert ["none", "hover", "transition", "cruise"].index(e["phase"]) == phase[i]
        assert abs(e["p_loss"] - g["p_loss"][i]) <= 1e-9 * max(1.0, g["p_loss"][i])

# The transition study without [failure]: no failure column, no motor-failure summary.
t_out = os.path.join(scratch, "t.h5")
p = subprocess.run([exe, "run", transition, "--samples", "4", "--out", t_out, "--force"],
                   capture_output=True, text=True)
assert p.returncode in (0, 5), p.stderr  # 5: its [expect] is not demonstrated by 4 samples
with h5py.File(t_out) as t:
    assert "failure_outcome" not in t["outputs"] and "motor_failure" not in t["summary"]

# Bad [failure] values: exit 2, the field and its range named, no file.
for sets, field, words in (
        (["failure.probability=2"], "failure.probability", "[0, 1]"),
        (["failure.phase=\"hover\"", "transition.hover_hold_s=0"], "failure.phase", "hover_hold_s"),
        (["failure.detection_delay_s=11"], "failure.detection_delay_s", "[0, 10]"),
        (["failure.timing=\"fixed\"", "failure.phase=\"transition\"", "failure.fixed_time_s=8"],
         "failure.fixed_time_s", "8)")):
    bad = os.path.join(scratch, "bad.h5")
    args = [exe, "run", study, "--samples", "2", "--out", bad, "--force"]
    for s in sets:
        args += ["--set", s]
    p = subprocess.run(args, capture_output=True, text=True)
    assert p.returncode == 2, (sets, p.returncode, p.stderr)
    assert field in p.stderr and words in p.stderr, (sets, p.stderr)
    assert not os.path.exists(bad), sets
print("motor failure run: ok")
