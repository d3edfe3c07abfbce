"""Reads an `h2vtol analyze-run` file with h5py alone (no h2vtol code) and checks the layout of
results/README.md ("Sensitivity analysis of a results file"): names, shapes, types, and that
every number is finite. usage: /usr/bin/python3 read_analysis.py FILE.analysis.h5"""
import sys

import h5py
import numpy as np

path = sys.argv[1]
with h5py.File(path, "r") as f:
    a = f.attrs
    assert a["format"] == "h2vtol-run-analysis", a["format"]
    assert a["format_version"] == "1.0", a["format_version"]
    for name in ("h2vtol_version", "source", "source_format_version", "study_name", "study_kind",
                 "created_utc"):
        assert isinstance(a[name], str) and a[name], name
    assert a["source_format_version"] == "1.5"
    samples, flown, failures = int(a["samples"]), int(a["flown"]), int(a["failures"])
    assert 0 < flown <= samples and 0 <= failures <= samples, (samples, flown, failures)
    assert int(a["resamples"]) >= 1 and 0 < float(a["confidence"]) < 1

    g = f["analysis"]
    inputs = [str(s) for s in g.attrs["inputs"]]
    d = len(inputs)
    assert d >= 1 and inputs == sorted(inputs), inputs
    assert len(g.attrs["units"]) == d
    outputs = [s for s in g.attrs["outputs"].split(",") if s]
    assert "limit_state" in outputs and outputs[0] == "limit_state", outputs
    skipped = [s for s in g.attrs["skipped"].split("; ") if s]
    assert all(": constant over" in s or ": only" in s for s in skipped), skipped
    assert sorted(set(g.keys())) == sorted(outputs + ["failure_attribution"]), list(g.keys())

    def finite(ds, shape, dtype):
        assert ds.shape == shape, (ds.name, ds.shape, shape)
        assert ds.dtype == dtype, (ds.name, ds.dtype, dtype)
        v = ds[()]
        assert np.all(np.isfinite(v)), ds.name
        return v

    f64, i32, u8, u64 = np.dtype("<f8"), np.dtype("<i4"), np.dtype("u1"), np.dtype("<u8")
    for name in outputs:
        o = g[name]
        assert [str(s) for s in o.attrs["inputs"]] == inputs, name
        assert o.attrs["rows"] == ("all" if name == "limit_state" else "flown")
        assert int(o.attrs["samples"]) == (samples if name == "limit_state" else flown)
        s = finite(o["first_order"], (d,), f64)
        ci = finite(o["first_order_ci95"], (d, 2), f64)
        assert np.all(ci[:, 0] <= ci[:, 1]) and np.all(s >= -0.2) and np.all(s <= 1.2), name
        rho = finite(o["spearman"], (d,), f64)
        rci = finite(o["spearman_ci95"], (d, 2), f64)
        assert np.all(np.abs(rho) <= 1) and np.all(rci[:, 0] <= rho) and np.all(rho <= rci[:, 1]), name
        finite(o["src"], (d,), f64)
        r2 = finite(o["r_squared"], (), f64)
        assert 0 <= r2 <= 1, (name, r2)
        rank = finite(o["ranking"], (d,), i32)
        assert sorted(rank) == list(range(d)) and np.all(np.diff(s[rank]) <= 0), name
        assert np.all(finite(o["bins"], (d,), i32) >= 2), name
        finite(o["constant_input"], (d,), u8)

    fa = g["failure_attribution"]
    assert [str(s) for s in fa.attrs["inputs"]] == inputs
    assert len(fa.attrs["units"]) == d
    fm = finite(fa["failed_mean"], (d,), f64)
    sm = finite(fa["successful_mean"], (d,), f64)
    diff = finite(fa["standardised_difference"], (d,), f64)
    dci = finite(fa["standardised_difference_ci95"], (d, 2), f64)
    sep = finite(fa["separating"], (d,), u8)
    finite(fa["constant_input"], (d,), u8)
    assert np.all(dci[:, 0] <= diff) and np.all(diff <= dci[:, 1])
    # A separating input is stored as the largest finite double, with its sign and flag.
    assert np.all((np.abs(diff) == np.finfo(np.float64).max) == (sep == 1))
    rank = finite(fa["ranking"], (d,), i32)
    assert sorted(rank) == list(range(d)) and np.all(np.diff(np.abs(diff[rank])) <= 0)
    assert int(finite(fa["failures"], (), u64)) == failures
    assert int(finite(fa["successes"], (), u64)) == samples - failures
    p = finite(fa["p_fail"], (), f64)
    pci = finite(fa["p_fail_ci95"], (2,), f64)
    assert abs(p - failures / samples) < 1e-15 and pci[0] <= p <= pci[1]
    assert fa["p_fail_ci95"].attrs["method"] == "wilson"
    counts = fa["failure_mode_counts"]
    names = [str(s) for s in counts.attrs["names"]]
    c = finite(counts, (len(names),), u64)
    assert names[0] == "hydrogen" and np.all(c <= failures), (names, c)
    if failures:
        assert c.sum() >= failures  # every failure has a mode, some several
    print(f"{path}: {len(outputs)} outputs x {d} inputs, {len(skipped)} skipped, "
          f"{failures} failures; layout as documented, every number finite")
