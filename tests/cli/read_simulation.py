#!/usr/bin/python3
"""Reads an `h2vtol simulate --out` time history with h5py, numpy and h5dump alone (no h2vtol
code): the layout of results/README.md, "Transition time history"."""
import subprocess
import sys

import h5py
import numpy as np

path = sys.argv[1]
with h5py.File(path, "r") as f:
    assert f.attrs["format"] == "h2vtol-transition", f.attrs["format"]
    t = f["time_s"][:]
    n = t.shape[0]
    assert n > 10 and np.all(np.diff(t) > 0), "time_s increases"
    for name in ["u", "v", "w", "p", "q", "r", "phi", "theta", "psi", "x_N", "y_N", "z_N"]:
        d = f["state/" + name]
        assert d.shape == (n,), name
        assert "units" in d.attrs, name
        assert np.all(np.isfinite(d[:])), name
    assert f["thrust_N"].shape == (n, 5)
    assert f["command_N"].shape == (n, 5)
    assert f["tilt_rad"].shape == (n, 3)
    assert f["tilt_rad"].attrs["units"] == "rad"
    tilt = f["tilt_rad"][:, 0]
    assert abs(tilt[0]) < 1e-12 and abs(tilt[-1] - np.pi / 2) < 1e-9, "eq. (39): 0 -> 90 deg"
    thrust = f["thrust_N"][:]
    assert np.all(thrust >= 0.0)
    # Altitude: -z_N stays within the loss limit of the start.
    h = -f["state/z_N"][:]
    assert h.min() > h[0] - 5.0
    status = f.attrs["status"]
    status = status.decode() if isinstance(status, bytes) else status
    assert status == "reached_cruise", status
header = subprocess.run(["h5dump", "-H", path], check=True, capture_output=True, text=True).stdout
assert 'DATASET "thrust_N"' in header and "( " + str(n) + ", 5 )" in header, header[:2000]
print("ok:", n, "rows")
