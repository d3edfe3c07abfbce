"""h2vtol.evaluate (the Python module) on the points of a finished run reproduces its rows bit for
bit (issue 15, item 4).

usage: PYTHONPATH=<module folder> /usr/bin/python3 check_evaluate.py H2VTOL STUDY RESULTS.h5 WORKDIR [--set F=V ...]

1. fields(study) is the header of `h2vtol eval STUDY --fields`;
2. evaluate(file's /inputs as an n x d array, first_index=0): every output of /outputs, /status
   and /failure_modes, bit for bit (the doubles compared as their 64-bit patterns), in the dtypes
   of the file (float64, uint8, uint32);
3. the same points as a dict in reversed order on 1 thread, and the second half alone with
   first_index = n/2 (a transition's per-sample turbulence is that sample's): the same rows;
4. NaN and +inf in a point: the status, failure bits and outputs that `h2vtol eval` gives for the
   same file with those values written into its /inputs.
"""
import csv
import os
import shutil
import subprocess
import sys

import h5py
import numpy as np

import h2vtol


def same_bits(a, b):
    a = np.asarray(a)
    b = np.asarray(b)
    if a.dtype != b.dtype or a.shape != b.shape:
        return False
    if a.dtype == np.float64:
        return np.array_equal(a.view(np.uint64), b.view(np.uint64))
    return np.array_equal(a, b)


def check_rows(r, outputs, status, failures, rows, what):
    assert set(r) == set(outputs) | {"status", "failure_modes"}, (what, sorted(r), sorted(outputs))
    for name, stored in outputs.items():
        assert same_bits(r[name], stored[rows]), (what, name, np.flatnonzero(r[name] != stored[rows])[:5])
    assert r["status"].dtype == np.uint8 and r["failure_modes"].dtype == np.uint32, what
    assert same_bits(r["status"], status[rows]), (what, "status")
    assert same_bits(r["failure_modes"], failures[rows]), (what, "failure_modes")


def main():
    exe, study, results, work = sys.argv[1:5]
    cli_sets = sys.argv[5:]
    sets = [s for s in cli_sets if s != "--set"]
    stem = os.path.splitext(os.path.basename(results))[0]  # scratch names: one per test (ctest -j)

    header = subprocess.run([exe, "eval", study, "--fields"] + cli_sets, capture_output=True,
                            text=True, check=True).stdout.strip().split(",")
    fields = h2vtol.fields(study, set=sets)
    assert fields == header, (fields, header)

    with h5py.File(results, "r") as h5:
        inputs = {f: h5["inputs"][f][()] for f in fields}
        outputs = {k: h5["outputs"][k][()] for k in h5["outputs"]}
        status = h5["status"][()]
        failures = h5["failure_modes"][()]
    n = len(status)
    x = np.column_stack([inputs[f] for f in fields])
    everything = slice(0, n)

    r = h2vtol.evaluate(study, x, set=sets, threads=2)
    check_rows(r, outputs, status, failures, everything, "array")
    r = h2vtol.evaluate(study, {f: inputs[f] for f in reversed(fields)}, threads=1, set=sets)
    check_rows(r, outputs, status, failures, everything, "dict, 1 thread")
    half = n // 2
    r = h2vtol.evaluate(study, x[half:], first_index=half, set=sets)
    check_rows(r, outputs, status, failures, slice(half, n), "first_index")

    # NaN and +inf: what the CLI gives for the same values in a results file's /inputs.
    bad = os.path.join(work, stem + "_python_nan.h5")
    shutil.copyfile(results, bad)
    with h5py.File(bad, "r+") as h5:
        h5["inputs"][fields[0]][0] = np.nan
        h5["inputs"][fields[-1]][1 % n] = np.inf
    cli_csv = os.path.join(work, stem + "_python_nan.csv")
    subprocess.run([exe, "eval", study, "--points", bad, "--out", cli_csv, "--force"] + cli_sets,
                   check=True, capture_output=True)
    with open(cli_csv) as f:
        rows = list(csv.DictReader(f))
    x_bad = x.copy()
    x_bad[0, 0] = np.nan
    x_bad[1 % n, -1] = np.inf
    r = h2vtol.evaluate(study, x_bad, set=sets)
    for j in sorted({0, 1 % n}):
        assert h2vtol.status_names[r["status"][j]] == rows[j]["status"], (j, r["status"][j], rows[j])
        bits = "|".join(h2vtol.failure_mode_names[b] for b in range(len(h2vtol.failure_mode_names))
                        if int(r["failure_modes"][j]) >> b & 1)
        assert bits == rows[j]["failure_modes"], (j, bits, rows[j]["failure_modes"])
        for name in outputs:
            assert same_bits(r[name][j:j + 1], np.array([float(rows[j][name])])), (j, name)
    print(f"h2vtol.evaluate reproduces {n} rows of {results} bit for bit; NaN/inf points: "
          f"{[h2vtol.status_names[s] for s in r['status'][:2]]} as h2vtol eval")


if __name__ == "__main__":
    main()
