"""`h2vtol eval` on the points of a finished run reproduces its rows exactly (issue 15, item 4).

usage: /usr/bin/python3 check_eval.py H2VTOL STUDY RESULTS.h5 WORKDIR [--set ...]

1. eval --points RESULTS.h5 (the file's /inputs): every output column, the status and the failure
   bits equal the file's, bit for bit;
2. the same points written as CSV (Python's repr: the same doubles), in reversed column order:
   the same rows;
3. a CSV that lacks a field, has an unknown one or a bad number is refused (exit 2) naming it.
"""
import csv
import os
import subprocess
import sys

import h5py
import numpy as np

def text(v):
    return v.decode() if isinstance(v, bytes) else str(v)


def run(args):
    return subprocess.run(args, capture_output=True, text=True)


def compare(csv_path, h5):
    with open(csv_path) as f:
        rows = list(csv.DictReader(f))
    n = len(h5["status"])
    assert len(rows) == n, (len(rows), n)
    names = [text(c) for c in h5["status"].attrs["code_names"]]
    for name in h5["outputs"]:
        stored = h5["outputs"][name][()]
        got = np.array([float(r[name]) for r in rows])
        assert np.array_equal(stored, got), (name, np.flatnonzero(stored != got)[:5])
    bits = h5["failure_modes"][()]
    mode_names = [text(m) for m in h5["failure_modes"].attrs["bit_names"]]
    for j, r in enumerate(rows):
        assert int(r["index"]) == j
        want = "|".join(mode_names[b] for b in range(len(mode_names)) if int(bits[j]) >> b & 1)
        assert r["failure_modes"] == want, (j, r["failure_modes"], want)
        assert r["status"] == names[int(h5["status"][j])], (j, r["status"], names[int(h5["status"][j])])
    return n


def main():
    exe, study, results, work = sys.argv[1:5]
    # Scratch files carry the results file's stem: ctest runs one of these per kind in parallel
    # in the same folder (a shared name raced in CI, stop 26).
    stem = os.path.splitext(os.path.basename(results))[0]
    sets = sys.argv[5:]
    out1 = os.path.join(work, stem + "_from_h5.csv")
    p = run([exe, "eval", study, "--points", results, "--out", out1, "--force"] + sets)
    assert p.returncode == 0, p.stderr
    with h5py.File(results, "r") as h5:
        n = compare(out1, h5)
        fields = [l.strip() for l in run([exe, "eval", study, "--fields"] + sets).stdout.strip().split(",")]
        assert sorted(fields) == sorted(h5["inputs"].keys()), (fields, list(h5["inputs"].keys()))
        points = os.path.join(work, stem + "_points.csv")
        with open(points, "w") as f:
            f.write("# points of " + results + "\n")
            f.write(",".join(reversed(fields)) + "\n")
            cols = [h5["inputs"][k][()] for k in reversed(fields)]
            for j in range(n):
                f.write(",".join(repr(float(c[j])) for c in cols) + "\n")
        out2 = os.path.join(work, stem + "_from_csv.csv")
        p = run([exe, "eval", study, "--points", points, "--out", out2, "--force", "--threads", "1"] + sets)
        assert p.returncode == 0, p.stderr
        compare(out2, h5)
    # Refusals name the problem.
    bad = os.path.join(work, stem + "_bad.csv")
    for header, row, needle in ((",".join(fields[1:]), ",".join(["1"] * (len(fields) - 1)), fields[0]),
                                (",".join(fields + ["no.such_field"]), ",".join(["1"] * (len(fields) + 1)), "no.such_field"),
                                (",".join(fields), ",".join(["1"] * (len(fields) - 1) + ["abc"]), "not a finite number")):
        with open(bad, "w") as f:
            f.write(header + "\n" + row + "\n")
        p = run([exe, "eval", study, "--points", bad] + sets)
        assert p.returncode == 2 and needle in p.stderr and bad in p.stderr, (p.returncode, p.stderr)
    print(f"eval reproduces {n} rows of {results} bit for bit (from the file and from CSV)")


if __name__ == "__main__":
    main()
