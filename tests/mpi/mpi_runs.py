#!/usr/bin/python3
"""`h2vtol run` over MPI ranks (issue 17; a build with -DH2VTOL_MPI=ON).

  /usr/bin/python3 tests/mpi/mpi_runs.py BUILD/engine/h2vtol SCRATCH_DIR CASE

CASE: reliability | design_space | transition | nested | adaptive | killed | stopped | refusals
A run case runs the study in one process (2 threads), then under `mpirun --oversubscribe -np 2`
and `-np 3` (1 thread per rank, loopback), and requires each file to equal the single process's
dataset by dataset and attribute by attribute (created_utc and seconds aside:
bit_identity.compare_h5), /summary and /convergence included.
killed: a worker rank is killed (SIGKILL) mid-run: mpirun must end within a bounded time with a
non-zero exit and FILE.partial, which `run --resume` at another rank count finishes into the
single process's file. stopped: a worker rank is stopped (SIGSTOP: alive, silent): rank 0 must
give up after --mpi-timeout with exit 8, naming the rank, leaving FILE.partial resumable.
refusals: bad input under mpirun is one error (rank 0's), exit 2, no file; a sensitivity study
runs on rank 0 alone with a warning.
"""
import os
import signal
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.path.join(ROOT, "tests", "tools"))
from bit_identity import compare_h5  # noqa: E402
from partial_file import progress_of  # noqa: E402

EXE = os.path.abspath(sys.argv[1])
TMP = os.path.abspath(sys.argv[2])
CASE = sys.argv[3]
os.makedirs(TMP, exist_ok=True)
failures = []
# Loopback only, as root, more ranks than cores; no single-copy shared memory (containers may
# refuse process_vm_readv).
MPIRUN = ["mpirun", "--oversubscribe", "--allow-run-as-root", "--mca", "btl", "self,vader,tcp",
          "--mca", "btl_vader_single_copy_mechanism", "none", "--mca", "btl_tcp_if_include", "lo"]


def check(cond, what):
    print(("ok   " if cond else "FAIL ") + what, flush=True)
    if not cond:
        failures.append(what)


def path(name):
    return os.path.join(TMP, f"{CASE}_{name}.h5")


def h2vtol(args, ranks=0, timeout=600):
    cmd = ([*MPIRUN, "-np", str(ranks), EXE] if ranks else [EXE]) + args
    return subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, timeout=timeout)


def same_file(ref, out, what):
    diffs = []
    if os.path.exists(out):
        compare_h5(ref, out, diffs)
    for d in diffs[:10]:
        print("     " + d)
    check(os.path.exists(out) and not diffs, f"{what}: the file equals one process's ({len(diffs)} differences)")


def run_case(study, samples, extra):
    ref = path("one")
    r = h2vtol(["run", study, "--samples", str(samples), "--threads", "2", "--out", ref, "--force"] + extra)
    check(r.returncode in (0, 5), f"one process: exit {r.returncode} {r.stderr[-300:]}")
    code = r.returncode
    # The summary, its first line (time, threads) and the file's name aside.
    summary = [l for l in r.stdout.splitlines()[1:] if not l.startswith("wrote ")]
    for ranks in (2, 3):
        out = path(f"np{ranks}")
        r = h2vtol(["run", study, "--samples", str(samples), "--threads", "1", "--out", out, "--force"] + extra,
                   ranks)
        check(r.returncode == code, f"-np {ranks}: exit {r.returncode} (one process: {code}) {r.stderr[-400:]}")
        check(f"{ranks} MPI ranks x 1 threads" in r.stderr and f"on {ranks} MPI ranks x 1 thread " in r.stdout,
              f"-np {ranks}: says it ran on {ranks} ranks")
        lines = [l for l in r.stdout.splitlines()[1:] if not l.startswith("wrote ")]
        check(lines == summary, f"-np {ranks}: the one process's summary, once (rank 0's) on stdout")
        same_file(ref, out, f"-np {ranks}")
    return ref


def parent_of(pid):
    try:
        with open(f"/proc/{pid}/stat") as f:
            return int(f.read().rsplit(")", 1)[1].split()[1])
    except (OSError, ValueError, IndexError):
        return 0


def rank_pids(rank, launcher):
    """The pids of the h2vtol processes that the mpirun `launcher` (a pid) started as `rank`:
    its descendants only (another job may be running beside this one)."""
    pids = []
    for d in os.listdir("/proc"):
        if not d.isdigit():
            continue
        try:
            with open(f"/proc/{d}/cmdline", "rb") as f:
                cmd = f.read().split(b"\0")
            with open(f"/proc/{d}/environ", "rb") as f:
                env = f.read().split(b"\0")
        except OSError:
            continue
        if not (cmd and os.path.basename(cmd[0].decode(errors="replace")) == "h2vtol" and
                f"OMPI_COMM_WORLD_RANK={rank}".encode() in env):
            continue
        p, hops = int(d), 0
        while p > 1 and p != launcher and hops < 8:
            p, hops = parent_of(p), hops + 1
        if p == launcher:
            pids.append(int(d))
    return pids


def running(pid):
    """Whether pid runs (a zombie does not)."""
    try:
        with open(f"/proc/{pid}/stat") as f:
            return f.read().rsplit(")", 1)[1].split()[0] != "Z"
    except (OSError, IndexError):
        return False


def fault_case(sig, extra, expect_code, words):
    study, samples = "studies/transition.toml", 120
    common = ["--samples", str(samples), "--chunk", "4", "--checkpoint", "0"]
    ref = path("one")
    r = h2vtol(["run", study, "--threads", "2", "--out", ref, "--force"] + common)
    check(r.returncode in (0, 5), f"one process: exit {r.returncode} {r.stderr[-300:]}")
    out = path("faulted")
    for f in (out, out + ".partial", out + ".lock"):
        if os.path.exists(f):
            os.remove(f)
    proc = subprocess.Popen([*MPIRUN, "-np", "3", EXE, "run", study, "--threads", "1", "--out", out] + common + extra,
                            cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    # Until some rows are stored, then the fault on rank 1.
    deadline = time.time() + 120
    while time.time() < deadline and progress_of(out + ".partial") < 8 and proc.poll() is None:
        time.sleep(0.2)
    pids = rank_pids(1, proc.pid)
    check(len(pids) == 1 and proc.poll() is None, f"rank 1 found mid-run (pids {pids})")
    t0 = time.time()
    for p in pids:
        os.kill(p, sig)
    try:
        _, err = proc.communicate(timeout=90)
    except subprocess.TimeoutExpired:
        proc.kill()
        for p in pids:
            os.kill(p, signal.SIGKILL)
        _, err = proc.communicate()
        check(False, "the job ended within 90 s of the fault")
        return
    took = time.time() - t0
    for p in pids:  # a stopped rank MPI_Abort could not reach
        try:
            os.kill(p, signal.SIGKILL)
        except OSError:
            pass
    print(f"     the job ended {took:.1f} s after the fault, exit {proc.returncode}")
    print("     " + err.strip().replace("\n", "\n     ")[-1200:])
    check(took < 60, f"the job ended within 60 s of the fault ({took:.1f} s)")
    check(proc.returncode != 0 and (expect_code is None or proc.returncode == expect_code),
          f"exit {proc.returncode} (expected {expect_code or 'non-zero'})")
    check(all(w in err for w in words), f"stderr names {words}")
    check(os.path.exists(out + ".partial") and not os.path.exists(out), "FILE.partial kept, FILE not written")
    done = progress_of(out + ".partial")
    check(done >= 8, f"the rows done before the fault are kept ({done})")
    # mpirun may return before rank 0 has ended: its lock is free once it has.
    deadline = time.time() + 30
    while os.path.exists(out + ".lock") and time.time() < deadline:
        try:
            with open(out + ".lock") as f:
                holder = int(f.read().split()[0])
        except (OSError, ValueError, IndexError):
            break
        if not running(holder):
            break
        time.sleep(0.2)
    # Resumed at another rank count: the uninterrupted file.
    r = h2vtol(["run", "--resume", out, "--threads", "1"], 2)
    check(r.returncode in (0, 5), f"resumed with -np 2: exit {r.returncode} {r.stderr[:600]}")
    same_file(ref, out, "resumed after the fault")


def refusals():
    out = path("bad")
    r = h2vtol(["run", "studies/no_such_study.toml", "--out", out], 2)
    check(r.returncode == 2, f"a missing study: exit {r.returncode}")
    check(r.stderr.count("error:") == 1 and "no_such_study.toml" in r.stderr,
          f"one error, naming the file: {r.stderr.strip()[:300]}")
    r = h2vtol(["run", "studies/baseline.toml", "--set", "mission.cruise_speed_m_s=-3", "--out", out], 3)
    check(r.returncode == 2 and r.stderr.count("error:") == 1 and "cruise_speed" in r.stderr,
          f"a bad --set: exit {r.returncode}, one error naming the field: {r.stderr.strip()[:300]}")
    check(not os.path.exists(out) and not os.path.exists(out + ".partial"), "no file written")
    r = h2vtol(["run", "studies/baseline.toml", "--samples", "100", "--mpi-timeout", "0", "--no-write"], 2)
    check(r.returncode == 2 and "--mpi-timeout" in r.stderr, f"--mpi-timeout 0: exit {r.returncode}")
    r = h2vtol(["size", "studies/baseline.toml"], 2)
    check(r.returncode == 0 and r.stdout.count("takeoff") >= 1, f"size under mpirun: rank 0 alone (exit {r.returncode})")
    sens = path("sens")
    r = h2vtol(["run", "studies/baseline_sensitivity.toml", "--samples", "256", "--threads", "1",
                "--out", sens, "--force"], 2)
    check(r.returncode == 0 and "rank 0 runs it alone" in r.stderr and os.path.exists(sens),
          f"a sensitivity study: rank 0 alone, with a warning (exit {r.returncode}) {r.stderr[-300:]}")
    # Not launched by mpirun, the MPI build calls no MPI: the same as the default build.
    r = h2vtol(["run", "studies/baseline.toml", "--samples", "2000", "--no-write"])
    check(r.returncode == 0 and "MPI" not in r.stderr, f"without mpirun: one process (exit {r.returncode})")


if CASE == "reliability":
    run_case("studies/baseline.toml", 20000, ["--chunk", "1000"])
elif CASE == "design_space":
    run_case("studies/design_space.toml", 12000, ["--chunk", "1000", "--compress"])
elif CASE == "transition":
    run_case("studies/transition.toml", 48, ["--chunk", "4"])
elif CASE == "nested":
    run_case("studies/nested.toml", 12, ["--chunk", "1"])
elif CASE == "adaptive":
    # study.stop decided on rank 0 at the same checkpoint as one process.
    run_case("studies/baseline.toml", 200000,
             ["--chunk", "2048", "--set", "study.stop.p_success_half_width=0.004",
              "--set", "study.stop.every=8192"])
elif CASE == "killed":
    fault_case(signal.SIGKILL, [], None, [])
elif CASE == "stopped":
    fault_case(signal.SIGSTOP, ["--mpi-timeout", "3"], 8, ["rank 1", "--mpi-timeout", "--resume"])
elif CASE == "refusals":
    refusals()
else:
    print(f"unknown case {CASE}")
    sys.exit(2)
print(f"{len(failures)} failures")
sys.exit(1 if failures else 0)
