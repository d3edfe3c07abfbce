"""The HDF5 file of `h2vtol run` with a rare-event estimator read by h5py alone (layout in
results/README.md, "Rare-event results file"): root attributes, the estimate, finite numbers."""
import sys

import h5py
import numpy as np


def main(path, estimator):
    with h5py.File(path, "r") as f:
        a = f.attrs
        assert a["command"] == "run", dict(a)
        assert a["format"] == "h2vtol-rare-event"
        assert a["format_version"] == "1.0"
        assert a["estimator"] == estimator, a["estimator"]
        assert a["kind"] == "reliability"
        assert int(a["complete"]) == 1
        assert "[study]" in a["study_toml"]
        g = f["rare_event"]
        assert g.attrs["status"] == "converged", g.attrs["status"]
        p = float(g["probability"][()])
        ci = g["ci95"][()]
        assert ci.shape == (2,) and ci[0] <= p <= ci[1], (p, ci)
        assert 1e-4 < p < 2e-3, p
        assert int(g["evaluations"][()]) > 0
        names = list(g["inputs"].attrs["names"])
        assert "wind.speed_m_s" in names, names
        d = len(names)
        for name in ("probability", "ci95", "cov", "seconds", "monte_carlo_samples_for_same_cov"):
            assert np.all(np.isfinite(g[name][()])), name
        if estimator in ("form", "importance_sampling"):
            fo = g["form"]
            for name in ("design_point_u", "design_point_x", "alpha", "importance_factors"):
                assert fo[name].shape == (d,), (name, fo[name].shape)
                assert np.all(np.isfinite(fo[name][()])), name
            assert abs(fo["importance_factors"][()].sum() - 1) < 1e-9
            assert fo["curvatures"].shape == (d - 1,)
            assert int(fo["beta"].attrs["beta_infinite"]) == 0
            beta = float(fo["beta"][()])
            assert 2 < beta < 5, beta
        if estimator == "subset":
            s = g["subset"]
            assert s["repetition_estimates"].shape == (10,)
            n = s["level_thresholds"].shape[0]
            assert n >= 2 and s["level_probabilities"].shape == (n,) and s["level_cov"].shape == (n,)
            assert s["level_thresholds"][-1] == 0.0
    print("ok", path, estimator, p)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
