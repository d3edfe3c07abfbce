#!/usr/bin/python3
"""Reads an h2vtol results file with h5py, pandas and h5dump only (no h2vtol code) and checks
the layout documented in results/README.md. Usage: read_results.py FILE.h5"""
import subprocess
import sys

import h5py
import numpy as np
import pandas as pd

path = sys.argv[1]
f = h5py.File(path, "r")
for attr in ["h2vtol_version", "format_version", "study_toml", "study_kind", "seed", "sampler",
             "samples", "created_utc"]:
    assert attr in f.attrs, f"root attribute {attr} missing"
n = int(f.attrs["samples"])
assert isinstance(f.attrs["study_toml"], str) and "[study]" in f.attrs["study_toml"]

required = ["takeoff_mass_kg", "hydrogen_loaded_kg", "hydrogen_used_kg", "hydrogen_margin_kg",
            "mission_energy_Wh", "hover_power_W", "cruise_power_W", "battery_energy_used_Wh",
            "thrust_to_weight"]
# Format 1.3: /outputs attribute float32 (run --float32), /inputs attribute stored (0: run
# --no-inputs, the columns described by attributes, `h2vtol inputs FILE` draws them again).
float_type = np.float32 if int(f["outputs"].attrs.get("float32", 0)) else np.float64
for name in required:
    d = f["outputs"][name]
    assert d.shape == (n,) and d.dtype == float_type, name
    assert "units" in d.attrs, name
    assert np.all(np.isfinite(d[:])), f"{name} has non-finite values"
    # A constant column is stored as its fill value alone; h5py reads it whole.
    if int(d.attrs.get("constant", 0)):
        assert d.id.get_storage_size() == 0 and np.all(d[:] == d.fillvalue), name
if int(f["inputs"].attrs.get("stored", 1)):
    assert len(f["inputs"]) > 0
    for name, d in f["inputs"].items():
        assert d.shape == (n,) and d.dtype == np.float64 and "units" in d.attrs, name
else:
    g = f["inputs"]
    assert len(g) == 0 and len(g.attrs["fields"]) == len(g.attrs["units"]) == len(g.attrs["distributions"]) > 0

status = f["status"][:]
modes = f["failure_modes"][:]
assert status.dtype == np.uint8 and modes.dtype == np.uint32
names = [s.decode() if isinstance(s, bytes) else s for s in f["status"].attrs["code_names"]]
assert names[0] == "success"
bits = [s.decode() if isinstance(s, bytes) else s for s in f["failure_modes"].attrs["bit_names"]]
assert "hydrogen" in bits and "wind" in bits

p = float(f["summary/p_success"][()])
lo, hi = f["summary/p_success_ci95"][:]
assert abs(p - np.mean(status == 0)) < 1e-12, (p, np.mean(status == 0))
assert lo <= p <= hi
q = f["summary/outputs/takeoff_mass_kg/quantiles"]
assert list(q.attrs["probabilities"]) == [0.05, 0.5, 0.95, 0.99]
counts = f["summary/failure_mode_counts"][:]
for b, name in enumerate(bits):
    assert counts[b] == np.count_nonzero(modes & (1 << b)), name

# pandas: one DataFrame of inputs, outputs and status.
df = pd.DataFrame({**{k: v[:] for k, v in f["inputs"].items()},
                   **{k: v[:] for k, v in f["outputs"].items()},
                   "status": status, "failure_modes": modes})
assert len(df) == n
# The summary's moments are over the samples that flew (status 0 or 1).
flown = df[df["status"] <= 1]
mean = float(f["summary/outputs/takeoff_mass_kg/mean"][()])
tol = 1e-6 if float_type == np.float32 else 1e-9  # the summary is of the doubles
assert abs(flown["takeoff_mass_kg"].astype(np.float64).mean() - mean) <= tol * abs(mean), (flown["takeoff_mass_kg"].mean(), mean)

# h5dump reads the header.
out = subprocess.run(["h5dump", "-H", path], capture_output=True, text=True, check=True).stdout
assert "/outputs" in out or "GROUP \"outputs\"" in out
print(f"read {path}: {n} samples, p_success {p:.5f} [{lo:.5f}, {hi:.5f}], {len(df.columns)} columns")
