#!/usr/bin/python3
"""How `h2vtol run` stores its rows (issue 13): --no-inputs with `h2vtol inputs`, --float32,
constant columns stored as their HDF5 fill value, resume with both options, and the refusals of
`h2vtol inputs`. Everything is read with h5py, numpy, pandas and h5dump only (no h2vtol code).

Usage: /usr/bin/python3 tests/cli/storage_options.py BUILD/engine/h2vtol
"""
import io
import os
import signal
import subprocess
import sys
import tempfile
import time

import h5py
import numpy as np
import pandas as pd

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.path.join(ROOT, "tests", "tools"))
from bit_identity import compare_h5  # noqa: E402
from partial_file import progress_of  # noqa: E402

EXE = os.path.abspath(sys.argv[1])
failures = []

# Every kind that has inputs, with few samples (nested and transition are slow per sample).
KINDS = [("reliability", "studies/baseline.toml", 3000, []),
         ("design_space", "studies/design_space.toml", 3000, []),
         ("nested", "studies/nested.toml", 8, ["--set", "study.inner_samples=200"]),
         ("transition", "studies/transition.toml", 4, [])]


def run(args, **kw):
    return subprocess.run([EXE] + args, cwd=ROOT, capture_output=True, text=True, timeout=600, **kw)


def check(cond, what):
    print(("ok   " if cond else "FAIL ") + what, flush=True)
    if not cond:
        failures.append(what)


def same_bits(a, b):
    a, b = np.asarray(a), np.asarray(b)
    return a.dtype == b.dtype and a.shape == b.shape and a.tobytes() == b.tobytes()


def rows_of(path):
    """{dataset path: values} of every row dataset (inputs, outputs, status, failure_modes)."""
    with h5py.File(path, "r") as f:
        out = {f"inputs/{k}": f["inputs"][k][:] for k in f["inputs"]}
        out.update({f"outputs/{k}": f["outputs"][k][:] for k in f["outputs"]})
        out["status"] = f["status"][:]
        out["failure_modes"] = f["failure_modes"][:]
        return out


def summary_of(path):
    with h5py.File(path, "r") as f:
        out = {}
        f["summary"].visititems(lambda k, d: out.__setitem__(k, d[()]) if isinstance(d, h5py.Dataset) else None)
        return out


def kinds(tmp):
    for kind, study, n, extra in KINDS:
        base = ["run", study, "--samples", str(n)] + extra
        full, ni, f32 = (os.path.join(tmp, f"{kind}_{s}.h5") for s in ("full", "noinputs", "f32"))
        for out, flags in ((full, []), (ni, ["--no-inputs"]), (f32, ["--float32"])):
            r = run(base + flags + ["--out", out])
            check(r.returncode in (0, 5), f"{kind}: run {' '.join(flags)} (exit {r.returncode}) {r.stderr[-200:]}")
        a, b, c = rows_of(full), rows_of(ni), rows_of(f32)
        inputs = [k for k in a if k.startswith("inputs/")]
        check(len(inputs) > 0, f"{kind}: the normal run stores {len(inputs)} input columns")
        with h5py.File(ni, "r") as f:
            g = f["inputs"]
            check(len(g) == 0 and int(g.attrs["stored"]) == 0,
                  f"{kind}: --no-inputs stores no input dataset, /inputs stored = 0")
            check([s for s in g.attrs["fields"]] == [k[len("inputs/"):] for k in inputs] or
                  sorted(g.attrs["fields"]) == sorted(k[len("inputs/"):] for k in inputs),
                  f"{kind}: /inputs fields names the columns")
        with h5py.File(full, "r") as f:
            check(int(f["inputs"].attrs["stored"]) == 1, f"{kind}: a normal run has stored = 1")
        # The other columns and the summary are the normal run's.
        check(all(same_bits(a[k], b[k]) for k in b), f"{kind}: --no-inputs rows equal the normal run's")
        check(all(same_bits(v, summary_of(full)[k]) for k, v in summary_of(ni).items()),
              f"{kind}: --no-inputs summary equals the normal run's")
        # h2vtol inputs: the inputs again, bit for bit.
        re_h5 = os.path.join(tmp, f"{kind}_inputs.h5")
        r = run(["inputs", ni, "--out", re_h5])
        check(r.returncode == 0, f"{kind}: h2vtol inputs --out (exit {r.returncode}) {r.stderr[-200:]}")
        with h5py.File(re_h5, "r") as f:
            check(all(same_bits(f[k][:], a[k]) for k in inputs) and len(f["inputs"]) == len(inputs),
                  f"{kind}: h2vtol inputs re-materialises every input bit for bit")
            check(same_bits(f["index"][:], np.arange(n, dtype=np.uint64)), f"{kind}: /index is 0..N-1")
            for k in inputs:
                with h5py.File(full, "r") as g:
                    if dict(f[k].attrs) != dict(g[k].attrs):
                        check(False, f"{kind}: {k} attributes {dict(f[k].attrs)} != {dict(g[k].attrs)}")
        lo, hi = n // 3, n // 3 + max(2, n // 4)
        r = run(["inputs", ni, "--range", f"{lo}:{hi}", "--csv"])
        df = pd.read_csv(io.StringIO(r.stdout), float_precision="round_trip")  # (exact)
        check(r.returncode == 0 and list(df["index"]) == list(range(lo, hi)) and
              all(same_bits(df[k[len("inputs/"):]].to_numpy(np.float64), a[k][lo:hi]) for k in inputs),
              f"{kind}: h2vtol inputs --range {lo}:{hi} --csv gives rows {lo}..{hi - 1} exactly")
        # --float32: the double run's values rounded to float; inputs stay float64; summary of the doubles.
        check(all(c[k].dtype == np.float32 and same_bits(c[k], a[k].astype(np.float32))
                  for k in c if k.startswith("outputs/")),
              f"{kind}: --float32 outputs are the double run's rounded to float32")
        check(all(same_bits(c[k], a[k]) for k in c if not k.startswith("outputs/")),
              f"{kind}: --float32 inputs (float64), status, failure modes equal the double run's")
        check(all(same_bits(v, summary_of(full)[k]) for k, v in summary_of(f32).items()),
              f"{kind}: --float32 summary equals the double run's (computed before rounding)")
        with h5py.File(f32, "r") as f:
            check(int(f["outputs"].attrs["float32"]) == 1, f"{kind}: /outputs float32 = 1")
        # Both options together.
        both = os.path.join(tmp, f"{kind}_both.h5")
        r = run(base + ["--no-inputs", "--float32", "--out", both])
        d = rows_of(both)
        check(r.returncode in (0, 5) and all(same_bits(d[k], c[k]) for k in d) and
              not any(k.startswith("inputs/") for k in d), f"{kind}: --no-inputs --float32")


def constant_columns(tmp):
    """The baseline's hydrogen_loaded_kg (the nominal design's) and battery_energy_used_Wh (0)
    are constant: stored as a fill value, zero bytes, read whole by h5py, pandas and h5dump."""
    path = os.path.join(tmp, "constant.h5")
    n = 70000  # more than one HDF5 chunk (65536 rows)
    r = run(["run", "studies/baseline.toml", "--samples", str(n), "--out", path])
    check(r.returncode in (0, 5), f"constant: run (exit {r.returncode})")
    with h5py.File(path, "r") as f:
        loaded = f["outputs/hydrogen_loaded_kg"]
        v = loaded[:]
        nominal = float(f["summary/outputs/hydrogen_loaded_kg/mean"][()])
        check(v.shape == (n,) and np.all(v == v[0]) and v[0] > 0 and abs(v[0] - nominal) <= 1e-15 * nominal,
              f"constant: h5py reads hydrogen_loaded_kg whole ({n} x {v[0]!r})")
        check(loaded.id.get_storage_size() == 0 and int(loaded.attrs["constant"]) == 1 and
              loaded.fillvalue == v[0], "constant: it takes no bytes, attribute constant = 1, fill value = the value")
        b = f["outputs/battery_energy_used_Wh"]
        check(b.id.get_storage_size() == 0 and np.all(b[:] == 0.0) and b.shape == (n,),
              "constant: battery_energy_used_Wh (0) is stored as a fill value")
        t = f["outputs/takeoff_mass_kg"]
        check(t.id.get_storage_size() >= n * 8 and "constant" not in t.attrs,
              "constant: a varying column is stored whole, no constant attribute")
        df = pd.DataFrame({k: f["outputs"][k][:] for k in f["outputs"]})
        check(len(df) == n and df["hydrogen_loaded_kg"].nunique() == 1, "constant: pandas sees the whole column")
        sl = loaded[65530:65540]
        check(sl.shape == (10,) and np.all(sl == v[0]), "constant: a slice across chunks reads the value")
    out = subprocess.run(["h5dump", "-d", "/outputs/hydrogen_loaded_kg", "-s", "69998", "-c", "2", path],
                         capture_output=True, text=True).stdout
    want = "(69998): %.6g, %.6g" % (v[0], v[0])
    check(want in out, f"constant: h5dump prints the value ({want})")
    # A chunk that differs from the fill value is written, the others not: the same values as a
    # run that stores every chunk (--compress allocates only what it writes too).
    comp = os.path.join(tmp, "constant_compress.h5")
    run(["run", "studies/baseline.toml", "--samples", str(n), "--compress", "--out", comp])
    a, b = rows_of(path), rows_of(comp)
    check(all(same_bits(a[k], b[k]) for k in a), "constant: --compress rows equal the uncompressed file's")


def interrupt(args, partial, rows, sig):
    p = subprocess.Popen([EXE] + args, cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.time() + 300
    while p.poll() is None and time.time() < deadline:
        if os.path.exists(partial) and progress_of(partial) >= rows:
            p.send_signal(sig)
            break
        time.sleep(0.005)
    p.communicate(timeout=300)
    return p.returncode


def resume(tmp):
    """An interrupted run with --no-inputs and --float32 resumes; the rows equal an uninterrupted
    run's (a float32 run's summary is then of the stored float32 rows before the interruption:
    its counts are exact, its moments equal to float32 precision)."""
    for name, flags, sig, n in (("noinputs_int", ["--no-inputs"], signal.SIGINT, 600000),
                                ("noinputs_float32_kill", ["--no-inputs", "--float32"], signal.SIGKILL, 600000),
                                ("float32_design_space_term", ["--float32", "--chunk", "1000", "--checkpoint", "0"],
                                 signal.SIGTERM, 200000)):
        study = "studies/design_space.toml" if "design_space" in name else "studies/baseline.toml"
        full, cut = os.path.join(tmp, name + "_full.h5"), os.path.join(tmp, name + "_cut.h5")
        base = ["run", study, "--samples", str(n)] + flags
        r = run(base + ["--out", full])
        check(r.returncode in (0, 5), f"{name}: uninterrupted run (exit {r.returncode})")
        code = interrupt(base + ["--out", cut], cut + ".partial", n // 3, sig)
        check(code in (130, 143, -9), f"{name}: interrupted (exit {code})")
        r = run(["run", "--resume", cut])
        check(r.returncode in (0, 5) and "resuming" in r.stderr,
              f"{name}: resumed (exit {r.returncode}) {r.stderr.strip()[-300:]}")
        if "--float32" not in flags:
            diffs = []
            compare_h5(full, cut, diffs)
            check(not diffs, f"{name}: resumed file identical to the uninterrupted run " + "; ".join(diffs[:5]))
        else:
            a, b = rows_of(full), rows_of(cut)
            check(a.keys() == b.keys() and all(same_bits(a[k], b[k]) for k in a),
                  f"{name}: resumed rows identical to the uninterrupted run's")
            sa, sb = summary_of(full), summary_of(cut)
            exact = [k for k in sa if "count" in k or k in ("trials", "successes", "p_success")]
            check(all(same_bits(sa[k], sb[k]) for k in exact), f"{name}: counts and p_success exact")
            # (a quantile comes from a sketch of 0.1 % buckets: a value rounded across a bucket's
            # edge moves it by a bucket)
            close = all(np.allclose(sa[k], sb[k], rtol=2.5e-3 if "quantile" in k else 1e-6, atol=1e-9)
                        for k in sa)
            check(close, f"{name}: the summary equal to float32 precision")
        # The stored last row is what this build computes: a changed seed is refused.
        if "--no-inputs" in flags:
            r = run(["inputs", cut, "--range", f"{n - 3}:"])
            check(r.returncode == 0 and len(r.stdout.splitlines()) == 4, f"{name}: h2vtol inputs of the resumed file")


def refusals(tmp):
    ni = os.path.join(tmp, "reliability_noinputs.h5")

    def refused(args, words, what):
        r = run(args)
        ok = r.returncode == 2 and all(w in r.stderr for w in words) and "internal error" not in r.stderr
        check(ok, f"refused: {what}: exit {r.returncode}: {r.stderr.strip()[-240:]}")

    refused(["inputs", ni, "--range", "0:3001"], ["--range 0:3001", ni, "3000 rows"], "--range past the end")
    refused(["inputs", ni, "--range", "10:5"], ["--range 10:5", ni, "below"], "--range reversed")
    refused(["inputs", ni, "--range", "7:7"], ["--range 7:7", "below"], "--range empty")
    refused(["inputs", ni, "--range", "a:5"], ["--range a:5", "not a row number"], "--range not a number")
    refused(["inputs", ni, "--range", "5"], ["--range 5", "START:END"], "--range without a colon")
    refused(["inputs", os.path.join(tmp, "none.h5")], ["none.h5", "no such file"], "a missing file")
    junk = os.path.join(tmp, "junk.h5")
    with open(junk, "w") as f:
        f.write("not HDF5\n")
    refused(["inputs", junk], [junk, "not an HDF5 file"], "a file that is not HDF5")
    other = os.path.join(tmp, "other.h5")
    with h5py.File(other, "w") as f:
        f["x"] = np.arange(3.0)
    refused(["inputs", other], [other, "not a results file"], "an HDF5 file of someone else")
    nostudy = os.path.join(tmp, "nostudy.h5")
    with h5py.File(ni, "r") as src, h5py.File(nostudy, "w") as f:
        for k, v in src.attrs.items():
            if k != "study_toml":
                f.attrs[k] = v
        src.copy("inputs", f)
    refused(["inputs", nostudy], [nostudy, "study_toml"], "a file without its study")
    tampered = os.path.join(tmp, "tampered.h5")
    subprocess.run(["cp", ni, tampered], check=True)
    with h5py.File(tampered, "r+") as f:
        f.attrs.modify("seed", f.attrs["seed"] + 1)
    refused(["inputs", tampered], [tampered, "does not draw the inputs"], "another seed than the run's")
    refused(["inputs", ni, "--csv", "--out", os.path.join(tmp, "x.h5")], ["excludes"], "--csv with --out")
    refused(["run", "--resume", ni, "--no-inputs"], ["excludes"], "--resume with --no-inputs")
    r = run(["inputs", ni, "--out", os.path.join(tmp, "reliability_inputs.h5")])
    check(r.returncode == 2 and "exists" in r.stderr, f"refused: an existing --out without --force: {r.stderr.strip()}")


def main():
    with tempfile.TemporaryDirectory() as tmp:
        kinds(tmp)
        constant_columns(tmp)
        refusals(tmp)
        resume(tmp)
    if failures:
        print(f"storage_options: {len(failures)} failures")
        sys.exit(1)
    print("storage_options: all passed")


main()
