#!/usr/bin/env python3
"""Every numeric study field at both ends of its allowed range, through `size --json`,
`trim --json`, `stability --json`, a small `run` (its HDF5 file read back) and `simulate --json`: every number h2vtol prints or writes must
be finite, and every run must end by exit (0, 2 bad input from a cross-field check, 3 not sized,
4 a check failed), never a crash, a hang or an internal error (1).

    sweep_field_ends.py H2VTOL_EXE SOURCE_DIR [--jobs N] [--only SUBSTRING]

Needs /usr/bin/python3 with h5py and numpy (Debian's python3-h5py). Exit 0 when every run holds.
"""
import concurrent.futures
import json
import math
import os
import re
import subprocess
import sys
import tempfile

import h5py
import numpy as np

# A command longer than this is a hang. 60 s; the sanitizer jobs (.ci/sanitizers) give more:
# under ASan a 600 s hover hold takes 28 s alone and took over 60 s beside the other tests.
TIME_LIMIT_S = float(os.environ.get("H2VTOL_SWEEP_TIME_LIMIT_S", "60"))
ALLOWED_EXITS = {0, 2, 3, 4}


def ends(rng):
    m = re.match(r"([\[(])(\S+), (\S+)([\])])$", rng)
    if not m:
        return []
    out = []
    for text, is_open, sign in ((m.group(2), m.group(1) == "(", 1.0), (m.group(3), m.group(4) == ")", -1.0)):
        v = float(text)
        if math.isinf(v):
            continue
        if is_open:  # just inside an open bound, and for a bound of 0 the smallest normal numbers
            if v == 0.0:
                out.append(sign * 1e-300)
            v = v + sign * max(abs(v), 1.0) * 1e-9
        out.append(v)
    return out


def finite_json(text):
    return "null" not in text and not re.search(r"(?i)\bnan\b|\binf\b", text)


def check_h5(path):
    bad = []
    with h5py.File(path, "r") as f:
        def visit(name, obj):
            if isinstance(obj, h5py.Dataset) and obj.dtype.kind == "f":
                a = obj[()]
                if not np.all(np.isfinite(a)):
                    bad.append(name)
        f.visititems(visit)
    return bad


def run(argv, cwd):
    try:
        p = subprocess.run(argv, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, timeout=TIME_LIMIT_S, cwd=cwd)
    except subprocess.TimeoutExpired:
        return None, ""
    return p.returncode, p.stdout.decode("utf-8", errors="replace")


# The fields a validator checks only for the model that uses them, with what reaches it.
REACH = {
    "storage.gravimetric_density": ["storage.preset=custom"],
    "fuel_cell.polarization.": ["fuel_cell.model=polarization", "fuel_cell.polarization.preset=custom"],
    "fuel_cell.cell_": ["fuel_cell.model=polarization"],
    "transition.gust_": ["transition.gust_amplitude_m_s=1"],
}


def one(exe, src, field, value, scratch):
    problems = []
    sets = []
    for prefix, extra in REACH.items():
        if field.startswith(prefix):
            for e in extra:
                if not e.startswith(field + "="):
                    sets += ["--set", e]
    sets += ["--set", f"{field}={value!r}"]
    seed = os.path.join(src, "studies", "seed_example.toml")
    base = os.path.join(src, "studies", "baseline.toml")
    label = f"{field}={value!r}"
    for what, argv in (("size", [exe, "size", seed, "--json"] + sets),
                       ("trim", [exe, "trim", seed, "--json"] + sets),
                       ("stability", [exe, "stability", seed, "--json"] + sets),
                       ("simulate", [exe, "simulate", seed, "--json", "--set", "transition.step_s=0.01"] + sets)):
        code, out = run(argv, scratch)
        if code is None:
            problems.append(f"{what}: a hang")
        elif code not in ALLOWED_EXITS:
            problems.append(f"{what}: exit {code}: {out.strip()[:200]}")
        elif code != 2 and not finite_json(out):
            problems.append(f"{what}: a non-finite number in the JSON")
    h5 = os.path.join(scratch, re.sub(r"[^A-Za-z0-9]", "_", label) + ".h5")
    code, out = run([exe, "run", base, "--samples", "200", "--out", h5, "--force"] + sets, scratch)
    if code is None:
        problems.append("run: a hang")
    elif code not in ALLOWED_EXITS | {5}:
        problems.append(f"run: exit {code}: {out.strip()[:200]}")
    elif re.search(r"(?i)\bnan\b|-?\binf\b", out):
        problems.append("run: a non-finite number in the summary")
    if code == 0 or code == 5:
        bad = check_h5(h5)
        if bad:
            problems.append("run: non-finite values in " + ", ".join(bad[:6]))
    if os.path.exists(h5):
        os.remove(h5)
    return f"{label}: " + "; ".join(problems) if problems else None


def main():
    exe, src = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
    jobs = int(sys.argv[sys.argv.index("--jobs") + 1]) if "--jobs" in sys.argv else 2
    only = sys.argv[sys.argv.index("--only") + 1] if "--only" in sys.argv else ""
    fields = json.loads(subprocess.run([exe, "fields", "--json"], check=True, stdout=subprocess.PIPE).stdout)
    cases = [(f["path"], v) for f in fields if f.get("kind", "field") == "field" and only in f["path"]
             and not f["path"].startswith(("study.", "sizing.max_iterations")) for v in ends(f["range"])]
    with tempfile.TemporaryDirectory(prefix="h2vtol_sweep_") as scratch:
        with concurrent.futures.ThreadPoolExecutor(max_workers=jobs) as pool:
            failures = [r for r in pool.map(lambda c: one(exe, src, c[0], c[1], scratch), cases) if r]
    print(f"{len(cases)} field ends through size, trim, stability, run and simulate: {len(cases) - len(failures)} hold")
    for f in failures:
        print("FAIL " + f)
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
