#!/usr/bin/python3
"""Reads a sensitivity file of `h2vtol run` (study.kind = "sensitivity") with h5py alone and checks
its layout (results/README.md "Sensitivity files"): root attributes, the input names, and per
output the first-order and total indices with their 95 % intervals, all finite."""
import sys

import h5py
import numpy as np


def main(path):
    with h5py.File(path, "r") as f:
        a = f.attrs
        assert a["study_kind"] == "sensitivity", a["study_kind"]
        assert a["command"] == "run"
        assert a["format_version"] == "1.0"
        assert int(a["complete"]) == 1
        n, evals = int(a["base_samples"]), int(a["evaluations"])
        g = f["sensitivity"]
        inputs = [str(x) for x in g.attrs["inputs"]]
        d = len(inputs)
        assert evals == n * (d + 2), (n, d, evals)
        names = [k for k in g.keys() if isinstance(g[k], h5py.Group)]
        assert "limit_state" in names and "failure" in names, names
        for name in names:
            o = g[name]
            s, st = o["first_order"][()], o["total"][()]
            s_ci, st_ci = o["first_order_ci95"][()], o["total_ci95"][()]
            assert s.shape == (d,) and st.shape == (d,), (name, s.shape)
            assert s_ci.shape == (d, 2) and st_ci.shape == (d, 2), (name, s_ci.shape)
            for arr in (s, st, s_ci, st_ci):
                assert np.all(np.isfinite(arr)), name
            assert np.all(s_ci[:, 0] <= s_ci[:, 1]) and np.all(st_ci[:, 0] <= st_ci[:, 1]), name
            if int(o.attrs["constant"]):
                assert np.all(s == 0) and np.all(st == 0), name
        # The takeoff mass does not depend on the wind: exactly 0.
        w = inputs.index("wind.speed_m_s")
        assert g["takeoff_mass_kg"]["total"][w] == 0.0
        p = g["p_failure_a"][()]
        lo, hi = g["p_failure_a_ci95"][()]
        assert lo <= p <= hi
    print(f"{path}: {len(names)} outputs x {d} inputs, {evals} evaluations: ok")


if __name__ == "__main__":
    main(sys.argv[1])
