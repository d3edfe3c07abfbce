#!/usr/bin/python3
"""Strong scaling of `h2vtol run` over MPI ranks (issue 17): the same study and samples on one
process and on R ranks, interleaved rounds, the median wall time of each configuration.

  /usr/bin/python3 tests/bench/mpi_scaling.py BUILD/engine/h2vtol STUDY SAMPLES [--rounds K]
        [--config PROCESSESxTHREADS ...] [--chunk N]

Default configurations: 1x2 (one process, 2 threads), 2x1, 4x1 (4 ranks oversubscribed on a
2-core machine); every run writes its file (--out in a scratch folder), as a study would. Prints
one row per configuration: median seconds, samples/s, speed-up against the first configuration,
and the parallel efficiency against its cores (min(ranks x threads, cores)). The load average
before the rounds is printed with them.
"""
import argparse
import os
import statistics
import subprocess
import tempfile
import time

MPIRUN = ["mpirun", "--oversubscribe", "--allow-run-as-root", "--mca", "btl", "self,vader,tcp",
          "--mca", "btl_vader_single_copy_mechanism", "none", "--mca", "btl_tcp_if_include", "lo"]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("exe")
    ap.add_argument("study")
    ap.add_argument("samples", type=int)
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--chunk", type=int, default=0)
    ap.add_argument("--config", action="append", default=[])
    a = ap.parse_args()
    configs = [tuple(int(x) for x in c.split("x")) for c in (a.config or ["1x2", "2x1", "4x1"])]
    cores = os.cpu_count()
    print(f"load average before: {os.getloadavg()}  cores: {cores}")
    times = {c: [] for c in configs}
    with tempfile.TemporaryDirectory() as tmp:
        for k in range(a.rounds):
            for ranks, threads in configs:
                out = os.path.join(tmp, f"r{ranks}_t{threads}.h5")
                args = [os.path.abspath(a.exe), "run", a.study, "--samples", str(a.samples),
                        "--threads", str(threads), "--out", out, "--force", "--progress", "never"]
                if a.chunk:
                    args += ["--chunk", str(a.chunk)]
                cmd = args if ranks == 1 else [*MPIRUN, "-np", str(ranks)] + args
                t0 = time.perf_counter()
                r = subprocess.run(cmd, capture_output=True, text=True)
                dt = time.perf_counter() - t0
                if r.returncode not in (0, 5):
                    raise SystemExit(f"{cmd}: exit {r.returncode}\n{r.stderr[-800:]}")
                times[(ranks, threads)].append(dt)
                print(f"round {k + 1}: {ranks} x {threads}: {dt:.2f} s", flush=True)
    base = statistics.median(times[configs[0]])
    base_cores = min(configs[0][0] * configs[0][1], cores)
    print(f"\n{'ranks x threads':>16} {'median s':>9} {'samples/s':>10} {'speed-up':>9} {'efficiency':>10}")
    for c in configs:
        m = statistics.median(times[c])
        used = min(c[0] * c[1], cores)
        print(f"{c[0]:>9} x {c[1]:<4} {m:>9.2f} {a.samples / m:>10.4g} {base / m:>9.2f} "
              f"{(base / m) * base_cores / used:>10.2f}")
    print(f"load average after: {os.getloadavg()}")


if __name__ == "__main__":
    main()
