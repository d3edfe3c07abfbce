#!/usr/bin/python3
"""Interrupted runs and `h2vtol run --resume` (issue 11): SIGINT, SIGTERM and SIGKILL at a random
block of every study kind, then resume; the finished file must equal an uninterrupted run's,
dataset by dataset and attribute by attribute (created_utc aside). Also the refusals around it.

Usage: /usr/bin/python3 tests/cli/resume_faults.py BUILD/engine/h2vtol [SEED]
The kill point is drawn from SEED (default: from the clock, printed) so a failure can be replayed.
"""
import os
import random
import signal
import subprocess
import sys
import tempfile
import time

import h5py

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.path.join(ROOT, "tests", "tools"))
from bit_identity import compare_h5  # noqa: E402
from partial_file import progress_of  # noqa: E402

EXE = os.path.abspath(sys.argv[1])
SEED = int(sys.argv[2]) if len(sys.argv) > 2 else int(time.time()) % 100000
rng = random.Random(SEED)
failures = []


def run(args, **kw):
    return subprocess.run([EXE] + args, cwd=ROOT, capture_output=True, text=True, timeout=600, **kw)


def check(cond, what):
    print(("ok   " if cond else "FAIL ") + what, flush=True)
    if not cond:
        failures.append(what)


def interrupt(args, partial, rows, sig):
    """Starts `h2vtol run ARGS`, waits until its checkpoint has passed `rows` rows, sends `sig`.
    Returns (exit code, stderr, the checkpoint seen when the signal was sent)."""
    p = subprocess.Popen([EXE] + args, cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                         text=True)
    seen = -1
    deadline = time.time() + 300
    while p.poll() is None and time.time() < deadline:
        seen = progress_of(partial) if os.path.exists(partial) else -1
        if seen >= rows:
            p.send_signal(sig)
            break
        time.sleep(0.005)
    out, err = p.communicate(timeout=300)
    return p.returncode, err, seen


def case(name, study, samples, extra, sig, tmp, rounds=1):
    """An uninterrupted run against one interrupted `rounds` times and resumed each time."""
    full = os.path.join(tmp, name + "_full.h5")
    cut = os.path.join(tmp, name + "_cut.h5")
    base = ["run", study, "--samples", str(samples)] + extra
    r = run(base + ["--out", full])
    check(r.returncode in (0, 5), f"{name}: uninterrupted run (exit {r.returncode})")
    resume_extra = ["--checkpoint", extra[extra.index("--checkpoint") + 1]] if "--checkpoint" in extra else []
    args = base + ["--out", cut]
    # Each round waits for a checkpoint past the previous round's: the signal then reaches a
    # process that is running its loop (at start-up it would meet the default action).
    targets = sorted(rng.sample(range(samples // 10, samples * 7 // 10), rounds))
    done = 0
    for k in range(rounds):
        rows = max(targets[k], done + 1)
        code, err, seen = interrupt(args, cut + ".partial", rows, sig)
        done = progress_of(cut + ".partial")
        expect = {signal.SIGINT: 130, signal.SIGTERM: 143, signal.SIGKILL: -9}[sig]
        check(code == expect, f"{name}: round {k + 1}: {sig.name} after {seen} >= {rows} rows: exit "
              f"{code} (want {expect}) {err.strip()[-300:]}")
        if sig != signal.SIGKILL:
            check("--resume" in err and "interrupted after" in err,
                  f"{name}: the message says how to continue: {err.strip()[-200:]}")
        check(os.path.exists(cut + ".partial") and not os.path.exists(cut),
              f"{name}: only the .partial is left")
        if sig == signal.SIGKILL:
            check(os.path.exists(cut + ".lock"), f"{name}: the killed run's lock is left (stale)")
        args = ["run", "--resume", cut] + resume_extra
    r = run(args)
    check(r.returncode in (0, 5), f"{name}: resume (exit {r.returncode}) {r.stderr.strip()[-300:]}")
    start = [l for l in r.stderr.splitlines() if l.startswith("h2vtol run: resuming")]
    check(len(start) == 1 and " of %d" % samples in start[0], f"{name}: {start}")
    at = int(start[0].split(" at sample ")[1].split()[0]) if start else -1
    check(0 < at < samples if sig != signal.SIGKILL else 0 <= at < samples,
          f"{name}: resumed inside the run (at sample {at} of {samples})")
    check(not os.path.exists(cut + ".partial") and not os.path.exists(cut + ".lock"),
          f"{name}: no .partial or .lock left")
    diffs = []
    if os.path.exists(cut):
        compare_h5(full, cut, diffs)
    else:
        diffs.append("no file")
    check(not diffs, f"{name}: resumed file identical to the uninterrupted run " + "; ".join(diffs[:5]))
    with h5py.File(cut, "r") as f:
        check(int(f.attrs["complete"]) == 1 and int(f["progress/completed_rows"][()]) == samples,
              f"{name}: complete = 1, completed_rows = samples")


def refusals(tmp):
    study = "studies/baseline.toml"
    out = os.path.join(tmp, "refuse.h5")
    r = run(["run", "--resume", out])
    check(r.returncode == 2 and "does not exist" in r.stderr, f"resume of nothing: {r.stderr.strip()}")
    r = run(["run", "--resume", out, "--samples", "10"])
    check(r.returncode == 2 and "excludes" in r.stderr, f"--resume with --samples: {r.stderr.strip()}")
    r = run(["run", study, "--resume", out])
    check(r.returncode == 2 and "give no study file" in r.stderr, f"--resume with a study: {r.stderr.strip()}")
    r = run(["run"])
    check(r.returncode == 2 and "needs a study file" in r.stderr, f"run alone: {r.stderr.strip()}")
    code, err, _ = interrupt(["run", study, "--samples", "1500000", "--out", out], out + ".partial",
                             300000, signal.SIGINT)
    check(code == 130, f"refusals: interrupted (exit {code})")
    r = run(["run", study, "--samples", "1000", "--out", out])
    check(r.returncode == 2 and "interrupted run" in r.stderr and "--resume" in r.stderr,
          f"a new run onto an interrupted one is refused: {r.stderr.strip()}")
    with open(out, "w") as f:
        f.write("a file in the way\n")
    r = run(["run", "--resume", out])
    check(r.returncode == 2 and "exists" in r.stderr, f"resume onto an existing file: {r.stderr.strip()}")
    os.remove(out)
    # Another seed written into the interrupted run: its stored rows are not what it computes.
    with h5py.File(out + ".partial", "r+") as f:
        f.attrs.modify("seed", f.attrs["seed"] + 1)
    r = run(["run", "--resume", out])
    check(r.returncode == 2 and "not what this build computes" in r.stderr,
          f"a tampered run is not resumed: {r.stderr.strip()}")
    check(os.path.exists(out + ".partial"), "the refused run's .partial is kept")
    # A status code out of range in a stored row (not the last one, which is checked by
    # evaluation): refused by name, never counted past the status table.
    with h5py.File(out + ".partial", "r+") as f:
        f.attrs.modify("seed", f.attrs["seed"] - 1)
        f["status"][5] = 200
    r = run(["run", "--resume", out])
    check(r.returncode == 2 and "has status 200" in r.stderr,
          f"a damaged status is refused: {r.stderr.strip()}")
    with open(out + ".partial", "w") as f:
        f.write("not HDF5\n")
    r = run(["run", "--resume", out])
    check(r.returncode == 2 and "not an interrupted run" in r.stderr, f"junk .partial: {r.stderr.strip()}")
    r = run(["run", study, "--samples", "1000", "--out", out])
    check(r.returncode in (0, 5) and os.path.exists(out), "junk .partial is no obstacle to a new run")
    os.remove(out)
    code, err, _ = interrupt(["run", study, "--samples", "1500000", "--out", out], out + ".partial",
                             300000, signal.SIGTERM)
    r = run(["run", study, "--samples", "1000", "--out", out, "--force"])
    check(r.returncode in (0, 5) and os.path.exists(out) and not os.path.exists(out + ".partial"),
          f"--force starts an interrupted run again: {r.stderr.strip()[-200:]}")


def main():
    print(f"resume_faults: seed {SEED}", flush=True)
    with tempfile.TemporaryDirectory() as tmp:
        refusals(tmp)
        case("reliability_int", "studies/baseline.toml", 1500000, [], signal.SIGINT, tmp)
        case("reliability_kill", "studies/baseline.toml", 1500000, [], signal.SIGKILL, tmp, rounds=2)
        case("compressed_term", "studies/baseline.toml", 600000, ["--compress"], signal.SIGTERM, tmp)
        case("design_space_kill", "studies/design_space.toml", 400000,
             ["--chunk", "1000", "--checkpoint", "0"], signal.SIGKILL, tmp)
        case("nested_int", "studies/nested.toml", 300, ["--checkpoint", "0"], signal.SIGINT, tmp, rounds=2)
        case("transition_kill", "studies/transition.toml", 40, ["--checkpoint", "0"], signal.SIGKILL, tmp)
    if failures:
        print(f"resume_faults: {len(failures)} failures (seed {SEED})")
        sys.exit(1)
    print("resume_faults: all passed")


main()
