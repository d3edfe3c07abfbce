#!/usr/bin/python3
"""Side-by-side speed of h2vtol, its numpy port (tests/bench/numpy_port.py) and OpenTURNS on
studies/baseline.toml and studies/design_space.toml.

  side_by_side.py H2VTOL [--rounds 5] [--samples-baseline N] [--samples-design-space N]
                  [--studies baseline,design_space] [--json FILE] [--no-openturns]

Each round (interleaved, so that a change of the machine's load hits every method alike) runs,
per study:
  h2vtol run --threads 1 --no-write          h2vtol run --threads 2 --no-write
  h2vtol run --threads 1 --out TMP --force   h2vtol run --threads 2 --out TMP --force
  the numpy port, one core (OMP/OPENBLAS/MKL_NUM_THREADS=1; its element-wise numpy is single
    threaded anyway), in a child process
  OpenTURNS (if `import openturns` works): the same marginals as an ot.ComposedDistribution
    (independent copula), ot.PythonFunction(8 or 10 -> 13, func_sample=the port's vectorised
    evaluation), sample + evaluate in blocks; one thread (OMP_NUM_THREADS=1 and, where the
    OpenTURNS build has it, TBB's thread count set to 1), in a child process.
The load average (os.getloadavg) is recorded before each round.

Rates are samples per second:
  h2vtol "reported": the samples over the seconds `h2vtol run` prints on stderr ("h2vtol run:
    N samples in X s (R samples/s, T threads)"): the sampling loop with its block writes, from
    the first block to the last; the study's parsing, the nominal sizing and the file's
    summary, flush and close are outside it.
  h2vtol "wall": the samples over (the process's wall time minus the wall time of the same
    command with --samples 16 --no-write, measured in the same round): everything but startup.
  numpy / OpenTURNS: the samples over the seconds of drawing + evaluating + reducing the blocks
    (Python's perf_counter in the child; interpreter start and imports excluded).
Medians over the rounds with min and max; a Markdown table on stdout, everything in --json.
"""
import argparse
import json
import os
import re
import statistics
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)

ONE_CORE_ENV = {"OMP_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1", "MKL_NUM_THREADS": "1",
                "NUMEXPR_NUM_THREADS": "1", "TBB_NUM_THREADS": "1"}
# The seconds are printed to 0.01 s, the rate to 3 significant digits: the rate is used (a
# 0.25 s run's seconds alone would be 4 % coarse).
REPORTED = re.compile(r"h2vtol run: (\d+) samples in ([0-9.eE+-]+) s \(([0-9.eE+-]+) samples/s")


# ---------------------------------------------------------------------------------------------
# Child processes: the numpy port and OpenTURNS, timed inside.
def worker_numpy(study, samples, block):
    import numpy_port
    res = numpy_port.run_port(study, samples, 1 if study == "baseline" else 2, block)
    return dict(seconds=res["seconds"], p_success=res["p_success"])


def ot_model(study):
    import numpy as np
    import openturns as ot
    import numpy_port as npt
    c = npt.fixed_config(study)
    if study == "baseline":
        names = list(npt.BASELINE_NOMINAL)
        marginals = [ot.Normal(5.15, 0.15), ot.Triangular(1.8, 2.0, 2.4),
                     ot.TruncatedNormal(0.55, 0.02, 0.48, 0.60), ot.Triangular(0.036, 0.04, 0.043),
                     ot.TruncatedNormal(0.74, 0.02, 0.66, 0.80), ot.TruncatedNormal(0.85, 0.015, 0.80, 0.90),
                     ot.LogNormal(-3.6888794541139363, 0.08, 0.0), ot.WeibullMin(4.0, 2.0, 0.0)]
        nominal = npt.baseline_nominal(c)
    else:
        names = ["airframe.mass_kg", "payload.mass_kg", "fuel_cell.efficiency",
                 "storage.gravimetric_density", "rotor.radius_m", "rotor.figure_of_merit",
                 "rotor.motor_efficiency", "wing.area_m2", "wing.zero_lift_drag_coefficient",
                 "mission.cruise_speed_m_s"]
        marginals = [ot.Uniform(4.5, 6.0),
                     ot.UserDefined(ot.Sample([[1.0], [2.0], [3.0]]), [0.25, 0.5, 0.25]),
                     ot.Uniform(0.50, 0.60), ot.Uniform(0.03, 0.06), ot.Uniform(0.20, 0.32),
                     ot.Triangular(0.65, 0.75, 0.80), ot.Uniform(0.80, 0.90), ot.Uniform(0.6, 1.2),
                     ot.Uniform(0.020, 0.035), ot.Uniform(15.0, 28.0)]
        nominal = None
    dist = ot.ComposedDistribution(marginals)   # independent copula

    def func_sample(X):
        a = np.asarray(X)
        x = {nm: np.ascontiguousarray(a[:, k]) for k, nm in enumerate(names)}
        if study == "baseline":
            status, _, out = npt.evaluate_baseline(x, c, nominal)
        else:
            status, _, out, _ = npt.evaluate_design_space(x, c)
        y = np.empty((a.shape[0], 1 + len(npt.OUTPUTS)))
        y[:, 0] = status
        for k, nm in enumerate(npt.OUTPUTS):
            y[:, k + 1] = out[nm]
        return y

    def func(x):
        return func_sample([x])[0]

    f = ot.PythonFunction(len(names), 1 + len(npt.OUTPUTS), func, func_sample=func_sample)
    return dist, f


def worker_openturns(study, samples, block):
    import numpy as np
    import openturns as ot
    for setter in ("TBB_SetThreadsNumber",):
        if hasattr(ot, setter):
            getattr(ot, setter)(1)
    if hasattr(ot, "TBB") and hasattr(ot.TBB, "SetThreadsNumber"):
        ot.TBB.SetThreadsNumber(1)
    ot.RandomGenerator.SetSeed(3 if study == "baseline" else 4)
    dist, f = ot_model(study)
    done = 0
    success = 0
    t0 = time.perf_counter()
    while done < samples:
        n = min(block, samples - done)
        X = dist.getSample(n)
        Y = np.asarray(f(X))
        success += int(np.count_nonzero(Y[:, 0] == 0))
        _ = Y[:, 1:][Y[:, 0] <= 1].mean(axis=0)       # the output means, as the port reduces
        done += n
    seconds = time.perf_counter() - t0
    return dict(seconds=seconds, p_success=success / samples)


def run_child(kind, study, samples, block):
    env = dict(os.environ, **ONE_CORE_ENV)
    cmd = [sys.executable, os.path.abspath(__file__), "--worker", kind, "--worker-study", study,
           "--worker-samples", str(samples), "--worker-block", str(block)]
    r = subprocess.run(cmd, capture_output=True, text=True, env=env)
    if r.returncode != 0:
        raise RuntimeError(f"{kind} worker failed:\n{r.stderr}")
    return json.loads(r.stdout.strip().splitlines()[-1])


# ---------------------------------------------------------------------------------------------
def h2vtol_run(h2vtol, study_toml, samples, threads, out):
    cmd = [h2vtol, "run", study_toml, "--samples", str(samples), "--threads", str(threads)]
    cmd += ["--no-write"] if out is None else ["--out", out, "--force"]
    t0 = time.perf_counter()
    r = subprocess.run(cmd, capture_output=True, text=True)
    wall = time.perf_counter() - t0
    m = REPORTED.search(r.stderr)
    if m is None:
        raise RuntimeError(f"{' '.join(cmd)}: no timing line (exit {r.returncode}):\n{r.stderr}")
    samples = int(m.group(1))
    rate = float(m.group(3))
    return dict(wall=wall, samples=samples, seconds=samples / rate if rate > 0 else float(m.group(2)))


def summarise(values):
    if not values:
        return None
    return dict(median=statistics.median(values), min=min(values), max=max(values), n=len(values))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("h2vtol", nargs="?")
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--samples-baseline", type=int, default=2_000_000)
    ap.add_argument("--samples-design-space", type=int, default=500_000)
    ap.add_argument("--studies", default="baseline,design_space")
    ap.add_argument("--block", type=int, default=65536, help="numpy/OpenTURNS block size")
    ap.add_argument("--no-openturns", action="store_true")
    ap.add_argument("--json", metavar="FILE")
    ap.add_argument("--worker", choices=["numpy", "openturns"], help=argparse.SUPPRESS)
    ap.add_argument("--worker-study", help=argparse.SUPPRESS)
    ap.add_argument("--worker-samples", type=int, help=argparse.SUPPRESS)
    ap.add_argument("--worker-block", type=int, help=argparse.SUPPRESS)
    args = ap.parse_args()

    if args.worker:
        fn = worker_numpy if args.worker == "numpy" else worker_openturns
        print(json.dumps(fn(args.worker_study, args.worker_samples, args.worker_block)))
        return 0
    if not args.h2vtol:
        ap.error("give the h2vtol binary")
    h2vtol = os.path.abspath(args.h2vtol)
    studies = [s for s in args.studies.split(",") if s]
    samples = {"baseline": args.samples_baseline, "design_space": args.samples_design_space}
    have_ot = False
    if not args.no_openturns:
        have_ot = subprocess.run([sys.executable, "-c", "import openturns"],
                                 capture_output=True).returncode == 0
    methods = ["h2vtol 1 thread, no file", "h2vtol 2 threads, no file",
               "h2vtol 1 thread, file", "h2vtol 2 threads, file", "numpy port, 1 core"]
    if have_ot:
        methods.append("OpenTURNS + numpy port model, 1 core")
    rates = {s: {m: {"reported": [], "wall": []} for m in methods} for s in studies}
    rounds = []
    tmpdir = tempfile.mkdtemp(prefix="h2vtol_sbs_")
    try:
        for r in range(args.rounds):
            load = os.getloadavg()
            rounds.append(dict(round=r + 1, loadavg=load))
            print(f"round {r + 1}/{args.rounds}: load average {load[0]:.2f} {load[1]:.2f} {load[2]:.2f}",
                  file=sys.stderr, flush=True)
            for s in studies:
                toml = os.path.join(HERE, "..", "..", "studies", s + ".toml")
                n = samples[s]
                # 16 samples: a Latin hypercube study needs a multiple of its 8 replicates, 2 points each.
                startup = {t: h2vtol_run(h2vtol, toml, 16, t, None)["wall"] for t in (1, 2)}
                for name, threads, write in ((methods[0], 1, False), (methods[1], 2, False),
                                             (methods[2], 1, True), (methods[3], 2, True)):
                    out = os.path.join(tmpdir, s + ".h5") if write else None
                    res = h2vtol_run(h2vtol, toml, n, threads, out)
                    rates[s][name]["reported"].append(res["samples"] / res["seconds"])
                    rates[s][name]["wall"].append(res["samples"] / max(res["wall"] - startup[threads], 1e-9))
                res = run_child("numpy", s, n, args.block)
                rates[s][methods[4]]["reported"].append(n / res["seconds"])
                if have_ot:
                    n_ot = min(n, 1_000_000)
                    res = run_child("openturns", s, n_ot, args.block)
                    rates[s][methods[5]]["reported"].append(n_ot / res["seconds"])
    finally:
        for f in os.listdir(tmpdir):
            os.remove(os.path.join(tmpdir, f))
        os.rmdir(tmpdir)

    result = dict(h2vtol=h2vtol, rounds=rounds, samples=samples, block=args.block,
                  cpu_count=os.cpu_count(), openturns=have_ot, studies={})
    print(f"\n{args.rounds} interleaved rounds; load average (1 min) before each: "
          + ", ".join(f"{x['loadavg'][0]:.2f}" for x in rounds))
    print("\n| study | method | samples | median samples/s | min | max | wall-based median (h2vtol) |")
    print("|---|---|---:|---:|---:|---:|---:|")
    for s in studies:
        result["studies"][s] = {}
        for m in methods:
            rep = summarise(rates[s][m]["reported"])
            wall = summarise(rates[s][m]["wall"])
            result["studies"][s][m] = dict(reported=rep, wall=wall, raw=rates[s][m])
            if rep is None:
                continue
            n = samples[s] if not m.startswith("OpenTURNS") else min(samples[s], 1_000_000)
            wtxt = f"{wall['median']:.3g}" if wall else "-"
            print(f"| {s} | {m} | {n} | {rep['median']:.3g} | {rep['min']:.3g} | {rep['max']:.3g} | {wtxt} |")
    if args.json:
        with open(args.json, "w") as f:
            json.dump(result, f, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
