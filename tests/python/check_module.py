"""The Python module's size, analyze, fields and its errors against the h2vtol tool (issue 15).

usage: PYTHONPATH=<module folder> /usr/bin/python3 check_module.py H2VTOL STUDIES_DIR

1. size() and analyze() are the objects `h2vtol size --json` / `h2vtol analyze --json` print
   (with and without --set; a study given as TOML text sizes as its file);
2. every InputError is a ValueError (h2vtol.InputError) whose message is the tool's "error: ..."
   line: a missing file, a field out of range (file and --set), a bad --set, a study kind eval
   cannot evaluate;
3. a wrong shape, column count, dtype, a missing or unknown dict column are ValueErrors naming
   the expected columns; no point at all gives empty columns.
"""
import json
import os
import subprocess
import sys

import numpy as np

import h2vtol

exe, studies = sys.argv[1:3]
baseline = os.path.join(studies, "baseline.toml")
aircraft = os.path.join(studies, "aircraft", "doosan_ds30.toml")


def cli(*args):
    return subprocess.run([exe, *args], capture_output=True, text=True)


def cli_json(*args):
    p = cli(*args)
    assert p.returncode in (0, 3, 4), (args, p.returncode, p.stderr)  # 3/4: design not sized / a check fails
    return json.loads(p.stdout)


def cli_error(*args):
    p = cli(*args)
    assert p.returncode == 2 and p.stderr.startswith("error: "), (args, p.returncode, p.stderr)
    return p.stderr[len("error: "):].rstrip("\n")


def raises(f, *args, **kwargs):
    try:
        f(*args, **kwargs)
    except ValueError as e:
        assert isinstance(e, h2vtol.InputError) or type(e) is ValueError, type(e)
        return str(e)
    raise AssertionError(f"{f.__name__}{args} did not raise ValueError")


# 1. size / analyze are the tool's JSON objects.
assert h2vtol.size(baseline) == cli_json("size", baseline, "--json")
wind = ["wind.speed_m_s=6", "payload.mass_kg=2.2"]
assert h2vtol.size(baseline, set=wind) == cli_json("size", baseline, "--json", "--set", wind[0], "--set", wind[1])
with open(baseline) as f:
    assert h2vtol.size(f.read()) == h2vtol.size(baseline)
assert h2vtol.analyze(aircraft) == cli_json("analyze", aircraft, "--json")
assert h2vtol.analyze(aircraft, set=["mission.cruise_speed_m_s=18"]) == \
    cli_json("analyze", aircraft, "--json", "--set", "mission.cruise_speed_m_s=18")
assert issubclass(h2vtol.InputError, ValueError)

# 2. InputError: ValueError with the tool's message.
missing = os.path.join(studies, "no_such_study.toml")
assert raises(h2vtol.size, missing) == cli_error("size", missing)
for s in ("rotor.radius_m=-1", "no.such_field=1", "rotor.radius_m"):
    msg = raises(h2vtol.size, baseline, set=[s])
    assert msg == cli_error("size", baseline, "--set", s), (s, msg)
    assert raises(h2vtol.evaluate, baseline, np.zeros((1, 8)), set=[s]) == msg
assert "rotor.radius_m" in raises(h2vtol.size, baseline, set=["rotor.radius_m=-1"])
sizing = os.path.join(studies, "seed_example.toml")
msg = raises(h2vtol.fields, sizing)
assert msg == cli_error("eval", sizing, "--fields") and "study.kind" in msg, msg
assert raises(h2vtol.evaluate, baseline, np.zeros((1, 8)), first_index=-1).startswith("first_index")
assert "field=value" in raises(h2vtol.size, baseline, set=[3])

# 3. The points: shape, columns, dtype.
fields = h2vtol.fields(baseline)
assert fields == cli("eval", baseline, "--fields").stdout.strip().split(","), fields
names = ", ".join(fields)
for bad in (np.zeros((3, len(fields) - 1)), np.zeros(len(fields)), np.zeros((2, len(fields), 1)),
            np.array([["a"] * len(fields)]), np.zeros((1, len(fields)), dtype=complex),
            {f: np.zeros(2) for f in fields[1:]}, {**{f: np.zeros(2) for f in fields}, "x.y": np.zeros(2)},
            {**{f: np.zeros(2) for f in fields}, fields[0]: np.zeros(3)},
            {**{f: np.zeros(2) for f in fields}, fields[0]: np.zeros((2, 1))}):
    msg = raises(h2vtol.evaluate, baseline, bad)
    assert names in msg, msg
assert fields[0] in raises(h2vtol.evaluate, baseline, {f: np.zeros(2) for f in fields[1:]})
r = h2vtol.evaluate(baseline, np.zeros((0, len(fields))))
assert r["status"].shape == (0,) and r["limit_state"].shape == (0,), r
# Integers are read as float64: the same columns as the same values in float64.
x = np.array([[5, 1, 2, 1, 1, 0, 0, 0], [5, 0, 2, 0, 0, 0, 3, 0]])
a, b = h2vtol.evaluate(baseline, x), h2vtol.evaluate(baseline, x.astype(np.float64))
assert a.keys() == b.keys() and all(np.array_equal(a[k], b[k]) for k in a), (a, b)
# A Model is the functions' study loaded once: the same fields and rows (the two --set fields
# are no longer sampled, so not columns).
typical = {"airframe.mass_kg": 5.15, "fuel_cell.efficiency": 0.55, "payload.mass_kg": 2.0,
           "rotor.figure_of_merit": 0.74, "rotor.motor_efficiency": 0.85,
           "storage.gravimetric_density": 0.04, "wind.speed_m_s": 4.0,
           "wing.zero_lift_drag_coefficient": 0.025}
assert sorted(fields) == sorted(typical), fields
m = h2vtol.Model(baseline, set=wind)
assert m.fields == h2vtol.fields(baseline, set=wind) == [f for f in fields if f not in ("wind.speed_m_s", "payload.mass_kg")]
pts = np.array([[typical[f] for f in m.fields]] * 3)
a, b = m.evaluate(pts, threads=1), h2vtol.evaluate(baseline, pts, set=wind)
assert all(np.array_equal(a[k], b[k]) for k in a) and list(a["status"]) == [0, 0, 0], (a, b)
print(f"h2vtol module: size/analyze equal the tool's JSON; errors carry its messages ({len(fields)} fields)")
