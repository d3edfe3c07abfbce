#!/usr/bin/python3
"""Proves that a refactor changed no result: runs every study in studies/ through every command
that produces data (run -> HDF5, optimize -> HDF5, simulate -> HDF5, size/trim/stability/simulate
--json, fields/audit --json) with one binary, then compares two such captures bit for bit.

  /usr/bin/python3 tests/tools/bit_identity.py capture BUILD/engine/h2vtol DIR
  /usr/bin/python3 tests/tools/bit_identity.py compare DIR_BEFORE DIR_AFTER

HDF5 files are compared dataset by dataset (dtype, shape, raw bytes) and attribute by attribute;
only wall-clock values differ between runs and are skipped (created_utc, seconds). Exit 0 when
identical, 1 with a list of differences otherwise. Needs h5py and numpy (Debian's python3).
"""
import glob
import os
import subprocess
import sys

# Wall-clock values: differ between any two runs.
VOLATILE_ATTRS = {"created_utc", "seconds"}
VOLATILE_DATASETS = {"/optimization/history/seconds", "/optimization/check_seeds/seconds"}
# Sample counts small enough for a quick capture, large enough to exercise every path.
RUN_SAMPLES = {"transition": "60", "nested": "20"}


def studies(root):
    return sorted(glob.glob(os.path.join(root, "studies", "*.toml")))


def kind_of(path):
    with open(path) as f:
        for line in f:
            s = line.split("#")[0].strip()
            if s.startswith("kind"):
                return s.split("=")[1].strip().strip('"')
    return "sizing"


def has_optimize(path):
    with open(path) as f:
        return any(line.strip() == "[optimize]" for line in f)


def capture(exe, out):
    root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    os.makedirs(out, exist_ok=True)
    jobs = [("fields.json", ["fields", "--json"]), ("audit.json", ["audit", "--json"]),
            ("fields.txt", ["fields"]), ("audit.txt", ["audit"])]
    for study in studies(root):
        name = os.path.splitext(os.path.basename(study))[0]
        kind = kind_of(study)
        for cmd in ("size", "trim", "stability", "simulate"):
            jobs.append((f"{name}.{cmd}.json", [cmd, study, "--json"]))
            jobs.append((f"{name}.{cmd}.txt", [cmd, study]))
        jobs.append((f"{name}.simulate.h5.log",
                     ["simulate", study, "--set", "transition.step_s=0.005", "--out",
                      os.path.join(out, f"{name}.simulate.h5"), "--force"]))
        if kind != "sizing":
            n = RUN_SAMPLES.get(kind, "20000")
            jobs.append((f"{name}.run.log", ["run", study, "--samples", n, "--threads", "2",
                                             "--out", os.path.join(out, f"{name}.run.h5"),
                                             "--force"]))
        if has_optimize(study):
            jobs.append((f"{name}.optimize.log",
                         ["optimize", study, "--quiet", "--samples", "1000", "--threads", "2",
                          "--max-evaluations", "80", "--check-samples", "5000", "--out",
                          os.path.join(out, f"{name}.optimize.h5"), "--force"]))
    for fname, args in jobs:
        p = subprocess.run([exe] + args, capture_output=True, text=True)
        keep = p.stdout if fname.endswith((".json", ".txt")) else ""
        with open(os.path.join(out, fname), "w") as f:
            f.write(f"exit {p.returncode}\n{keep}")
        print(f"{fname}: exit {p.returncode}", file=sys.stderr)


def compare_h5(a, b, diffs):
    import h5py
    import numpy as np

    def attrs(obj, path):
        for k in sorted(set(obj[0].attrs) | set(obj[1].attrs)):
            if k in VOLATILE_ATTRS:
                continue
            if k not in obj[0].attrs or k not in obj[1].attrs:
                diffs.append(f"{a}:{path}@{k}: present in one file only")
                continue
            x, y = obj[0].attrs[k], obj[1].attrs[k]
            if not np.array_equal(np.asarray(x), np.asarray(y)):
                diffs.append(f"{a}:{path}@{k}: {x!r} != {y!r}"[:400])

    with h5py.File(a, "r") as fa, h5py.File(b, "r") as fb:
        names = [[], []]
        fa.visit(names[0].append)
        fb.visit(names[1].append)
        if sorted(names[0]) != sorted(names[1]):
            diffs.append(f"{a}: objects differ: {sorted(set(names[0]) ^ set(names[1]))}")
        attrs((fa, fb), "/")
        for n in sorted(set(names[0]) & set(names[1])):
            oa, ob = fa[n], fb[n]
            attrs((oa, ob), "/" + n)
            if isinstance(oa, h5py.Dataset):
                if "/" + n in VOLATILE_DATASETS:
                    continue
                if oa.dtype != ob.dtype or oa.shape != ob.shape:
                    diffs.append(f"{a}:/{n}: dtype/shape {oa.dtype}{oa.shape} != {ob.dtype}{ob.shape}")
                elif oa.dtype.kind in "OSU":
                    if list(oa[()].flat if oa.shape else [oa[()]]) != list(ob[()].flat if ob.shape else [ob[()]]):
                        diffs.append(f"{a}:/{n}: strings differ")
                elif np.asarray(oa[()]).tobytes() != np.asarray(ob[()]).tobytes():
                    diffs.append(f"{a}:/{n}: values differ")


def compare(da, db):
    diffs = []
    fa = sorted(os.listdir(da))
    fb = sorted(os.listdir(db))
    if fa != fb:
        diffs.append(f"file lists differ: {sorted(set(fa) ^ set(fb))}")
    for f in sorted(set(fa) & set(fb)):
        pa, pb = os.path.join(da, f), os.path.join(db, f)
        if f.endswith(".h5"):
            compare_h5(pa, pb, diffs)
        else:
            with open(pa, "rb") as x, open(pb, "rb") as y:
                if x.read() != y.read():
                    diffs.append(f"{f}: differs")
    for d in diffs:
        print(d)
    print(f"{len(set(fa) & set(fb))} outputs compared, {len(diffs)} differences")
    return 1 if diffs else 0


if __name__ == "__main__":
    if len(sys.argv) == 4 and sys.argv[1] == "capture":
        capture(sys.argv[2], sys.argv[3])
    elif len(sys.argv) == 4 and sys.argv[1] == "compare":
        sys.exit(compare(sys.argv[2], sys.argv[3]))
    elif len(sys.argv) == 4 and sys.argv[1] == "files":
        # Two HDF5 files: every object, attribute and dataset value (created_utc aside).
        diffs = []
        compare_h5(sys.argv[2], sys.argv[3], diffs)
        for d in diffs:
            print(d)
        print(f"{sys.argv[2]} and {sys.argv[3]}: " + (f"{len(diffs)} differences" if diffs else "identical"))
        sys.exit(1 if diffs else 0)
    else:
        print(__doc__)
        sys.exit(2)
