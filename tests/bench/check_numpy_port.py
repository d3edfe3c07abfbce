#!/usr/bin/python3
"""Statistical agreement of h2vtol with its numpy port (tests/bench/numpy_port.py).

  check_numpy_port.py H2VTOL [--samples 200000] [--study baseline] [--study design_space]

Runs `H2VTOL run studies/<study>.toml --samples N` into a temporary file, runs the port with N
samples of its own (numpy's generator, fixed seed), and asserts that P(success), every failure
mode's share and every output's mean (over the samples that flew) agree within 4.5 combined
standard errors; a column constant in both must agree to 1e-12 relative. The port is also run
on the file's own sampled inputs (/inputs/*): every sample's status and failure bits must be
equal and every output equal to 1e-12 relative. For the baseline the
nominal design's loaded hydrogen is also compared with `H2VTOL size --json` (1e-9 relative:
the JSON prints 10 digits; the results file's constant column hydrogen_loaded_kg holds it in
full and is held to 1e-12).
design_space.toml runs a Latin hypercube in h2vtol and plain Monte Carlo in the port: the
standard errors are the iid ones, which only overstates h2vtol's.
Exit 0 when everything agrees, 1 otherwise (ctest: tests/bench/CMakeLists.txt).
"""
import argparse
import os
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import numpy_port  # noqa: E402

# Per-sample agreement of the replay: the port follows the C++'s order of operations, so the
# outputs agree to a few ulps (libm's pow/sqrt/log may differ in the last bit).
REPLAY_REL = 1e-12
PORT_SEEDS = {"baseline": 12345, "design_space": 54321}


def check(h2vtol, study, samples, tol_z):
    with tempfile.TemporaryDirectory(prefix="h2vtol_port_") as tmp:
        out = os.path.join(tmp, study + ".h5")
        cmd = [h2vtol, "run", numpy_port.study_path(study), "--samples", str(samples),
               "--out", out, "--force"]
        r = subprocess.run(cmd, capture_output=True, text=True)
        # `run` exits 3 or so when the study's [expect] is not demonstrated: the file is still
        # complete; only a missing file is an error here.
        if not os.path.exists(out):
            print(r.stdout, r.stderr, file=sys.stderr)
            raise SystemExit(f"{' '.join(cmd)} wrote no file (exit {r.returncode})")
        ref = numpy_port.read_h5(out)
        rp = numpy_port.replay(out, study)
    port = numpy_port.run_port(study, samples, PORT_SEEDS[study], h2vtol=h2vtol if study == "baseline" else None)
    rows, ok = numpy_port.compare(port, ref, tol_z)
    print(f"== {study}: {samples} samples each (h2vtol {ref['sampler']}, numpy Monte Carlo)")
    if "nominal" in port:
        n = port["nominal"]
        print(f"nominal hydrogen loaded: numpy {n['hydrogen_loaded_kg']!r} kg, h2vtol size "
              f"{n['h2vtol_hydrogen_loaded_kg']!r} kg (rel. diff. {n['relative_difference']:.2g})")
    numpy_port.print_rows(rows)
    # The file's own inputs through the port: statuses and bits equal, outputs to rounding.
    rp_ok = (rp["status_mismatches"] == 0 and rp["failure_mismatches"] == 0
             and max(rp["max_rel_diff"].values()) <= REPLAY_REL)
    print(f"replay of h2vtol's {rp['samples']} sampled inputs through the port: "
          f"{rp['status_mismatches']} status, {rp['failure_mismatches']} failure-mode mismatches, "
          f"largest relative output difference {max(rp['max_rel_diff'].values()):.3g} "
          f"(limit {REPLAY_REL:g}): " + ("OK" if rp_ok else "FAILED"))
    ok = ok and rp_ok
    worst = max((abs(r[3]) for r in rows if not r[0].endswith("(constant, rel. diff.)")), default=0.0)
    print(f"largest |z| = {worst:.3g} (limit {tol_z}); " + ("OK" if ok else "FAILED"))
    return ok


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("h2vtol", help="path of the h2vtol binary")
    ap.add_argument("--samples", type=int, default=200_000)
    ap.add_argument("--study", action="append", choices=["baseline", "design_space"])
    ap.add_argument("--tol-z", type=float, default=4.5)
    args = ap.parse_args()
    ok = True
    for study in args.study or ["baseline"]:
        ok = check(os.path.abspath(args.h2vtol), study, args.samples, args.tol_z) and ok
    print("numpy port agrees with h2vtol" if ok else "numpy port DISAGREES with h2vtol")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
