#!/usr/bin/python3
"""Shards, merge and output control (issue 15, items 2 and 3).

  /usr/bin/python3 tests/cli/shards_merge.py BUILD/engine/h2vtol SCRATCH_DIR CASE

CASE: reliability | sobol | design_space | nested | transition | no_inputs | refusals |
      range_resume | outputs | failures_only | export
A merge case runs the study whole, then as 2 and as 3 shards (`run --range`, starts on and off
block boundaries), merges them (`h2vtol merge`) and requires the merged file to equal the whole
run's dataset by dataset and attribute by attribute (created_utc aside: bit_identity.compare_h5),
/summary (quantiles, intervals), /convergence and /summary/replicate_* included. Each shard must
say which rows it holds (first_row, end_row) and hold exactly the whole run's rows there.
"""
import csv
import os
import shutil
import signal
import subprocess
import sys
import time

import h5py
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.path.join(ROOT, "tests", "tools"))
from bit_identity import compare_h5  # noqa: E402
from partial_file import progress_of  # noqa: E402

EXE = os.path.abspath(sys.argv[1])
TMP = os.path.abspath(sys.argv[2])
CASE = sys.argv[3]
failures = []


def run(args):
    return subprocess.run([EXE] + args, cwd=ROOT, capture_output=True, text=True, timeout=600)


def check(cond, what):
    print(("ok   " if cond else "FAIL ") + what, flush=True)
    if not cond:
        failures.append(what)


def path(name):
    return os.path.join(TMP, f"{CASE}_{name}.h5")


def full_run(study, samples, extra, name="full"):
    out = path(name)
    r = run(["run", study, "--samples", str(samples), "--out", out, "--force"] + extra)
    check(r.returncode in (0, 5), f"{name}: run (exit {r.returncode}) {r.stderr[-300:]}")
    return out


def shard(study, samples, extra, first, end, tag):
    out = path(f"{tag}_{first}_{end}")
    r = run(["run", study, "--samples", str(samples), "--range", f"{first}:{end}", "--out", out,
             "--force"] + extra)
    check(r.returncode in (0, 5), f"shard {first}:{end}: run (exit {r.returncode}) {r.stderr[-300:]}")
    return out


def check_shard_rows(full, sh):
    with h5py.File(full, "r") as f, h5py.File(sh, "r") as s:
        a, b = int(s.attrs["first_row"]), int(s.attrs["end_row"])
        same = s.attrs["samples"] == f.attrs["samples"] and s["status"].shape[0] == b - a
        for g in ("outputs", "inputs"):
            for k in f[g]:
                same = same and np.array_equal(f[g][k][a:b].view(np.uint64) if f[g][k].dtype == np.float64 else f[g][k][a:b],
                                               s[g][k][()].view(np.uint64) if s[g][k].dtype == np.float64 else s[g][k][()])
        same = same and np.array_equal(f["status"][a:b], s["status"][()])
        same = same and np.array_equal(f["failure_modes"][a:b], s["failure_modes"][()])
        check(same, f"{os.path.basename(sh)}: rows {a}:{b} are the whole run's rows there")
        check(int(s["summary/trials"][0]) == int(np.sum(np.ones(b - a))) or f.attrs["study_kind"] == "nested",
              f"{os.path.basename(sh)}: its summary is of its {b - a} rows")


def merge_equals(full, shards, tag):
    out = path(f"merged_{tag}")
    r = run(["merge", out] + shards + ["--force"])
    check(r.returncode in (0, 5), f"merge {tag} (exit {r.returncode}) {r.stderr[-400:]}")
    diffs = []
    if os.path.exists(out):
        compare_h5(full, out, diffs)
    for d in diffs[:10]:
        print("     " + d)
    check(os.path.exists(out) and not diffs, f"merge of {tag} equals the whole run ({len(diffs)} differences)")
    return out


def merge_case(study, samples, extra, cuts2, cuts3):
    full = full_run(study, samples, extra)
    for cuts in (cuts2, cuts3):
        bounds = [0] + cuts + [samples]
        shards = [shard(study, samples, extra, bounds[i], bounds[i + 1], f"s{len(cuts) + 1}")
                  for i in range(len(bounds) - 1)]
        for s in shards:
            check_shard_rows(full, s)
        # In any order on the command line.
        merge_equals(full, shards[::-1], f"{len(shards)}_shards")
    return full


def refused(args, words, what):
    r = run(args)
    ok = r.returncode == 2 and all(w in r.stderr for w in words)
    check(ok, f"{what}: exit 2 naming {words} (exit {r.returncode}: {r.stderr.strip()[:300]})")


def refusals():
    st, n = "studies/baseline.toml", 4000
    a = shard(st, n, [], 0, 2000, "a")
    b = shard(st, n, [], 2000, 4000, "b")
    full = full_run(st, n, [])
    out = path("out")
    refused(["merge", out, a, shard("studies/design_space.toml", n, [], 2000, 4000, "ds")],
            [a, "study_toml"], "a shard of another study")
    refused(["merge", out, a, shard(st, n, ["--seed", "7"], 2000, 4000, "seed7")], [a, "seed"], "another seed")
    refused(["merge", out, a, shard(st, 5000, [], 2000, 5000, "n5000")], [a, "samples"], "other samples")
    refused(["merge", out, a, shard(st, n, ["--set", "study.sampler=sobol"], 2000, 4000, "sobol")],
            [a, "differs"], "another sampler")
    refused(["merge", out, a, shard(st, n, ["--chunk", "1000"], 2000, 4000, "chunk")], [a, "chunk"], "another chunk")
    refused(["merge", out, a, shard(st, n, ["--no-inputs"], 2000, 4000, "noin")], [a, "row layout"],
            "another row layout")
    refused(["merge", out, a, shard(st, n, [], 1500, 4000, "overlap")], ["overlaps", a], "overlapping ranges")
    refused(["merge", out, a, shard(st, n, [], 2500, 4000, "gap")], ["2000:2500", "missing"], "a gap")
    refused(["merge", out, a], ["2000:4000", "missing"], "the last rows missing")
    refused(["merge", out, a, full], [full, "not a shard"], "a whole run's file mixed in")
    inc = path("incomplete")
    shutil.copy(b, inc)
    with h5py.File(inc, "r+") as f:
        f.attrs["complete"] = np.uint64(0)
    refused(["merge", out, a, inc], [inc, "incomplete"], "an incomplete shard")
    refused(["merge", out, a, shard(st, n, ["--outputs", "takeoff_mass_kg"], 2000, 4000, "outs")],
            ["--outputs"], "a shard written with --outputs")
    refused(["merge", out, a, shard(st, n, ["--failures-only"], 2000, 4000, "fonly")], ["--failures-only"],
            "a shard written with --failures-only")
    refused(["merge", out, a, shard(st, n, ["--float32"], 2000, 4000, "f32")], ["--float32"],
            "a shard written with --float32")
    refused(["merge", a, a, b, "--force"], ["also one of the shards"], "the output among the shards")
    refused(["run", st, "--samples", str(n), "--range", "3000:2000", "--out", out, "--force"], ["--range"],
            "--range START above END")
    refused(["run", st, "--samples", str(n), "--range", "0:5000", "--out", out, "--force"], ["--range", "4000"],
            "--range past the samples")
    refused(["run", st, "--samples", str(n), "--range", "0:1000", "--set", "study.stop.p_success_half_width=0.01",
             "--out", out, "--force"], ["--range", "study.stop"], "--range of an adaptive study")
    check(not os.path.exists(out), "no output written by any refusal")


def range_resume():
    """A shard interrupted (SIGINT) and resumed equals the shard run at once. It starts on a block
    (--chunk 4096) boundary: with --checkpoint 0 the first checkpoint comes after the first block,
    and a first block under 1024 rows would decide the constant columns' storage on fewer rows
    than the uninterrupted shard does (the values are the same; h5file.cpp, create_columns)."""
    st, n = "studies/baseline.toml", 1200000
    whole = shard(st, n, [], 204800, 1200000, "whole")
    cut = path("cut")
    partial = cut + ".partial"
    for p in (cut, partial):
        if os.path.exists(p):
            os.remove(p)
    args = ["run", st, "--samples", str(n), "--range", "204800:1200000", "--out", cut, "--checkpoint", "0"]
    p = subprocess.Popen([EXE] + args, cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.time() + 120
    while p.poll() is None and time.time() < deadline:
        if os.path.exists(partial) and progress_of(partial) >= 100000:
            p.send_signal(signal.SIGINT)
            break
        time.sleep(0.005)
    p.communicate(timeout=120)
    interrupted = os.path.exists(partial) and not os.path.exists(cut)
    check(interrupted, f"the shard was interrupted (exit {p.returncode}), its .partial kept")
    r = run(["run", "--resume", cut])
    check(r.returncode in (0, 5), f"run --resume of the shard (exit {r.returncode}) {r.stderr[-300:]}")
    diffs = []
    if os.path.exists(cut):
        compare_h5(whole, cut, diffs)
    check(os.path.exists(cut) and not diffs, f"the resumed shard equals the shard run at once ({diffs[:3]})")


def same_summary(full, other, what):
    diffs = []
    with h5py.File(full, "r") as f, h5py.File(other, "r") as g:
        for grp in ("summary", "convergence"):
            names = []
            f[grp].visit(names.append)
            for k in names:
                if isinstance(f[grp][k], h5py.Dataset):
                    if k not in g[grp] or f[grp][k][()].tobytes() != g[grp][k][()].tobytes():
                        diffs.append(f"/{grp}/{k}")
    check(not diffs, f"{what}: /summary and /convergence equal the full file's ({diffs[:5]})")


def outputs_case():
    st, n = "studies/baseline.toml", 20000
    full = full_run(st, n, [])
    kept = ["takeoff_mass_kg", "hydrogen_margin_kg", "limit_state"]
    with h5py.File(full, "r") as f:
        names = list(f["outputs"])
    sub = path("sub")
    r = run(["run", st, "--samples", str(n), "--outputs", ",".join(kept), "--out", sub, "--force"])
    check(r.returncode in (0, 5), f"--outputs {','.join(kept)} (exit {r.returncode}) {r.stderr[-300:]}")
    with h5py.File(full, "r") as f, h5py.File(sub, "r") as g:
        check(sorted(g["outputs"]) == sorted(kept), f"only {kept} stored ({sorted(g['outputs'])})")
        check(all(f["outputs"][k][()].tobytes() == g["outputs"][k][()].tobytes() for k in kept),
              "the kept columns equal the full file's")
        check(sorted(g["summary/outputs"]) == sorted(f["summary/outputs"]), "/summary covers every output")
        check(g.attrs["output_columns"] == ",".join(kept), "root attribute output_columns")
        check(g.attrs["format_version"] == "1.5", "format_version 1.5")
    same_summary(full, sub, "--outputs")
    refused(["run", st, "--samples", "100", "--outputs", "takeoff_mass_kg,no_such_output", "--out", path("bad"),
             "--force"], ["no_such_output", "its outputs:", names[0]], "--outputs with an unknown name")


def failures_only_case():
    st, n = "studies/baseline.toml", 20000
    extra = ["--set", "wind.speed_m_s.scale=9"]  # more failures than the baseline's few
    full = full_run(st, n, extra)
    fo = path("fonly")
    r = run(["run", st, "--samples", str(n), "--failures-only", "--out", fo, "--force"] + extra)
    check(r.returncode in (0, 5), f"--failures-only (exit {r.returncode}) {r.stderr[-300:]}")
    with h5py.File(full, "r") as f, h5py.File(fo, "r") as g:
        failed = np.nonzero(f["status"][()] != 0)[0]
        print(f"     {len(failed)} of {n} samples failed")
        check(len(failed) > 0, "the study has failures")
        check(np.array_equal(g["index"][()], failed.astype(np.uint64)) and g["index"].dtype == np.uint64,
              "/index (uint64) is the failed samples' indices")
        ok = all(np.array_equal(f[grp][k][()][failed].view(np.uint8), g[grp][k][()].view(np.uint8))
                 for grp in ("inputs", "outputs") for k in f[grp])
        ok = ok and np.array_equal(f["status"][()][failed], g["status"][()])
        ok = ok and np.array_equal(f["failure_modes"][()][failed], g["failure_modes"][()])
        check(ok, "its rows are the full file's failed rows")
        check(int(g.attrs["failures_only"]) == 1, "root attribute failures_only")
    same_summary(full, fo, "--failures-only")
    # export of it: index column from /index
    r = run(["export", fo, "--csv", "--columns", "index,status"])
    rows = list(csv.reader(r.stdout.splitlines()))
    check(r.returncode == 0 and [int(x[0]) for x in rows[1:]] == list(failed) and
          all(x[1] != "success" for x in rows[1:]), "export of a --failures-only file: its samples' indices")


def export_case():
    st, n = "studies/baseline.toml", 3000
    for tag, extra in (("stored", []), ("noin", ["--no-inputs"]), ("range", ["--range", "1000:3000"])):
        full = full_run(st, n, extra, tag)
        csv_path = os.path.join(TMP, f"{CASE}_{tag}.csv")
        r = run(["export", full, "--csv", "--out", csv_path, "--force"])
        check(r.returncode == 0 and "rows/s" in r.stderr, f"export {tag} (exit {r.returncode}) {r.stderr[-300:]}")
        ref = path("stored")
        with h5py.File(ref, "r") as f, open(csv_path) as c:
            rows = list(csv.reader(c))
            head = rows[0]
            ins, outs = list(f["inputs"]), list(f["outputs"])
            check(head[0] == "index" and head[-2:] == ["status", "failure_modes"] and
                  sorted(head[1:1 + len(ins)]) == sorted(ins) and sorted(head[1 + len(ins):-2]) == sorted(outs),
                  f"{tag}: header index,<inputs>,<outputs>,status,failure_modes")
            first = 1000 if tag == "range" else 0
            idx = np.array([int(x[0]) for x in rows[1:]])
            check(np.array_equal(idx, np.arange(first, n)), f"{tag}: one row per sample, index {first}..{n - 1}")
            sel = idx
            ok = True
            for j, name in enumerate(head[1:-2]):
                grp = "inputs" if name in ins else "outputs"
                vals = np.array([float(x[1 + j]) for x in rows[1:]])
                ok = ok and vals.tobytes() == f[grp][name][()][sel].astype(np.float64).tobytes()
            names = f["status"].attrs.get("names", None)
            check(ok, f"{tag}: every value reads back to the file's double (17 digits; --no-inputs drawn again)")
    r = run(["export", path("stored"), "--csv", "--columns", "index,no_such"])
    check(r.returncode == 2 and "no_such" in r.stderr and "its columns" in r.stderr, "--columns with an unknown name")
    r = run(["export", path("stored"), "--csv", "--columns", "status,index"])
    check(r.returncode == 0 and r.stdout.splitlines()[0] == "status,index", "--columns in the order given")


def main():
    os.makedirs(TMP, exist_ok=True)
    if CASE == "reliability":
        merge_case("studies/baseline.toml", 10000, [], [4096], [3000, 7001])
    elif CASE == "sobol":
        merge_case("studies/baseline.toml", 6000, ["--set", "study.sampler=sobol", "--chunk", "1000"],
                   [2048], [1000, 3333])
    elif CASE == "design_space":
        merge_case("studies/design_space.toml", 6000, [], [3000], [1024, 4097])
    elif CASE == "nested":
        merge_case("studies/nested.toml", 8, ["--set", "study.inner_samples=50"], [4], [3, 5])
    elif CASE == "transition":
        merge_case("studies/transition.toml", 6, ["--set", "transition.step_s=0.005"], [3], [2, 4])
    elif CASE == "no_inputs":
        merge_case("studies/baseline.toml", 5000, ["--no-inputs", "--compress"], [2500], [1000, 3000])
    elif CASE == "refusals":
        refusals()
    elif CASE == "range_resume":
        range_resume()
    elif CASE == "outputs":
        outputs_case()
    elif CASE == "failures_only":
        failures_only_case()
    elif CASE == "export":
        export_case()
    else:
        sys.exit(f"unknown case {CASE}")
    if failures:
        print(f"shards_merge {CASE}: {len(failures)} failures")
        sys.exit(1)
    print(f"shards_merge {CASE}: all passed")


main()
