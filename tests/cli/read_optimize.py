"""Reads an `h2vtol optimize` results file with h5py and h5dump alone (no h2vtol code) and
checks the /optimization layout of results/README.md: usage: read_optimize.py FILE.h5"""
import subprocess
import sys

import h5py
import numpy as np

path = sys.argv[1]
with h5py.File(path, "r") as f:
    assert f.attrs["command"] == "optimize", f.attrs["command"]
    o = f["optimization"]
    h = o["history"]
    n = len(h["index"])
    assert n > 0
    for name in ("objective", "total_violation", "feasible", "p_success", "successes", "trials",
                 "limit_state_quantile", "phase", "candidate_status", "seconds"):
        assert h[name].shape == (n,), name
    for group in ("variables", "constraints", "violations"):
        for name, d in h[group].items():
            assert d.shape == (n,), (group, name)
            assert "units" in d.attrs, (group, name)
            assert not np.isnan(d[:]).any(), (group, name)
    assert not np.isnan(h["objective"][:]).any()
    for g in ("best", "check"):
        d = o[g]
        assert d["p_success_ci95"].shape == (2,)
        lo, hi = d["p_success_ci95"][:]
        assert lo <= d["p_success"][()] <= hi
        assert set(d["variables"]) == set(h["variables"])
    assert o["check"].attrs["samples"] == o["check/trials"][()]
    assert o["check"].attrs["seed"] != o.attrs["seed"]
    c = o["check_seeds"]
    s = len(c["seed"])
    assert s >= 1
    for name in ("successes", "trials", "p_success", "p_success_ci95_lo", "p_success_ci95_hi"):
        assert c[name].shape == (s,), name
    assert c["seed"][0] == o["check"].attrs["seed"]
    assert c["pooled_successes"][()] == c["successes"][:].sum()
    assert c["pooled_trials"][()] == c["trials"][:].sum()
    lo, hi = c["pooled_p_success_ci95"][:]
    assert lo <= c["pooled_p_success"][()] <= hi
    assert c.attrs["verdict"] in ("demonstrated", "not demonstrated", "missed", "no target")
    assert o.attrs["chance_bound"] in ("none", "wilson_lower", "order_statistic")
    best = int(o["best"].attrs["evaluation"]) - 1
    assert h["objective"][best] == o["best/objective"][()]
    print(f"{path}: {n} evaluations; best p_success {o['best/p_success'][()]:.5f} in-sample, "
          f"{o['check/p_success'][()]:.5f} out-of-sample {o['check/p_success_ci95'][:]}")
subprocess.run(["h5dump", "-H", path], check=True, stdout=subprocess.DEVNULL)
